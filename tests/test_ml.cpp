// Segmentation models and training through the plain core/ml API: shapes and parameter counts,
// mask invariance, the loss on a hand-computed case, determinism, resumption, bundles, overfitting.
#include "common/random.h"
#include "ml/modelprobe.h"
#include "ml/segmenter.h"
#include "ml/splitinference.h"
#include "ml/torchmasks.h"
#include "ml/trainer.h"
#include "ml/trainingset.h"
#include "synth/featuregenerator.h"
#include "synth/synthesizer.h"
#include "synth/taskgrammar.h"
#include "testutil.h"

using xtas::test::readFile;

#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace xtas;

namespace {

ModelConfig tiny(const QString &arch = QStringLiteral("mstcnpp"))
{
    ModelConfig c = ModelConfig::defaults(arch);
    c.stages = arch == QLatin1String("tcn") || arch == QLatin1String("bilstm") ? 1 : 2;
    c.layersPG = 4;
    c.layersR = 3;
    c.featureMaps = 16;
    c.featureDim = 24;
    c.classes = 5;
    c.dropout = 0.3;
    return c;
}

// "name value, name value, ..." for a failure message.
QString differences(std::initializer_list<std::pair<const char *, double>> values)
{
    QStringList parts;
    for (const auto &[name, value] : values)
        parts.append(QStringLiteral("%1 %2").arg(QLatin1String(name)).arg(value));
    return parts.join(QStringLiteral(", "));
}

FloatMatrix randomFeatures(int D, int T, std::uint64_t seed)
{
    Rng rng(seed);
    FloatMatrix m(D, T);
    float *d = m.mutableData();
    for (int i = 0; i < D * T; ++i)
        d[i] = float(rng.normal());
    return m;
}

double maxAbsDiff(const FloatMatrix &a, const FloatMatrix &b)
{
    double m = 0;
    for (int i = 0; i < a.rows() * a.cols(); ++i)
        m = std::max(m, double(std::abs(a.data()[i] - b.data()[i])));
    return m;
}

// A small synthetic training set from the project's generator (features 24-d, 5 classes).
TrainingSet smallSet(int videos, std::uint64_t seed, int classes = 5)
{
    TrainingSet set;
    for (int v = 0; v < videos; ++v) {
        FrameLabels y;
        Rng rng(deriveSeed(seed, std::uint64_t(v)));
        while (y.size() < 160) {
            const int label = rng.below(classes), len = 15 + rng.below(30);
            y.insert(y.end(), std::size_t(len), label);
        }
        FloatMatrix x(24, int(y.size()));
        float *d = x.mutableData();
        for (int t = 0; t < int(y.size()); ++t)
            for (int k = 0; k < 24; ++k)
                d[std::int64_t(k) * x.cols() + t] = float((k % classes == y[std::size_t(t)] ? 1.5 : 0.0) + 0.7 * rng.normal());
        set.names.append(QStringLiteral("v%1").arg(v));
        set.features.push_back(x);
        set.labels.push_back(y);
    }
    return set;
}

bool havePythonTorch()
{
    static const bool have = [] {
        QProcess p;
        p.start(QStringLiteral("/usr/bin/python3"), {QStringLiteral("-c"), QStringLiteral("import torch")});
        return p.waitForFinished(120000) && p.exitStatus() == QProcess::NormalExit && p.exitCode() == 0;
    }();
    return have;
}

Vocabulary fiveClasses() { return Vocabulary({QStringLiteral("a"), QStringLiteral("b"), QStringLiteral("c"), QStringLiteral("d"), QStringLiteral("e")}); }

// The tiny model trained for `epochs` epochs (one of warm-up) from `seed`, into `dir`/`name`.
TrainOptions tinyRun(int epochs, std::uint64_t seed, const QTemporaryDir &dir, const QString &name)
{
    TrainOptions o;
    o.config = tiny();
    o.recipe.epochs = epochs;
    o.recipe.warmupEpochs = 1;
    o.recipe.seed = seed;
    o.outDir = dir.filePath(name);
    return o;
}

} // namespace

class TestMl : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { setTorchThreads(2); }

    void parameterCountsAndShapes_data()
    {
        QTest::addColumn<QString>("arch");
        QTest::newRow("mstcnpp") << QStringLiteral("mstcnpp");
        QTest::newRow("mstcn") << QStringLiteral("mstcn");
        QTest::newRow("tcn") << QStringLiteral("tcn");
        QTest::newRow("asformer") << QStringLiteral("asformer");
        QTest::newRow("bilstm") << QStringLiteral("bilstm");
    }
    void parameterCountsAndShapes()
    {
        QFETCH(QString, arch);
        const ModelConfig paper = ModelConfig::defaults(arch);
        QCOMPARE(probe::instantiatedParameters(paper), paper.parameterCount());
        const ModelConfig c = tiny(arch);
        QCOMPARE(probe::instantiatedParameters(c), c.parameterCount());
        const auto shapes = probe::stageShapes(c, 37);
        QCOMPARE(int(shapes.size()), c.stages);
        for (const auto &[classes, frames] : shapes) {
            QCOMPARE(classes, 5);
            QCOMPARE(frames, 37);
        }
    }

    void paperConfiguration()
    {
        const ModelConfig c = ModelConfig::defaults(QStringLiteral("mstcnpp"));
        QCOMPARE(c.stages, 4);
        QCOMPARE(c.layersPG, 14);
        QCOMPARE(c.featureMaps, 64);
        QCOMPARE(c.dropout, 0.6);
        // conv1x1 in + 14 x (2 dilated conv3 + fusion) + conv1x1 out, then 3 x (in + 14 x (conv3 + conv1x1) + out).
        QCOMPARE(c.parameterCount(), qint64(1177432));
        QVERIFY(!ModelConfig{QStringLiteral("lstm")}.check().isEmpty());
    }

    // Table 1's models at 192-d input and 22 classes, counted from the shapes and instantiated.
    void baselineParameterCounts_data()
    {
        QTest::addColumn<QString>("arch");
        QTest::addColumn<int>("layers");
        QTest::addColumn<int>("featureDim");
        QTest::addColumn<int>("classes");
        QTest::addColumn<qint64>("parameters");
        QTest::newRow("asformer") << QStringLiteral("asformer") << 10 << 192 << 22 << qint64(1017048);
        // The release's own count for its GTEA setting (2048-d I3D features, 11 classes).
        QTest::newRow("asformer gtea") << QStringLiteral("asformer") << 10 << 2048 << 11 << qint64(1130860);
        QTest::newRow("mstcnpp 10") << QStringLiteral("mstcnpp") << 10 << 192 << 22 << qint64(847448);
        QTest::newRow("mstcnpp 12") << QStringLiteral("mstcnpp") << 12 << 192 << 22 << qint64(1012440);
        QTest::newRow("mstcnpp 14") << QStringLiteral("mstcnpp") << 14 << 192 << 22 << qint64(1177432);
        // 2 x 2 directions x (4 x 256 x (in + 256) + 8 x 256) + the 512 -> 22 classifier.
        QTest::newRow("bilstm") << QStringLiteral("bilstm") << 2 << 192 << 22 << qint64(2509846);
    }
    void baselineParameterCounts()
    {
        QFETCH(QString, arch);
        QFETCH(int, layers);
        QFETCH(int, featureDim);
        QFETCH(int, classes);
        QFETCH(qint64, parameters);
        ModelConfig c = ModelConfig::defaults(arch);
        c.layersPG = c.layersR = layers;
        c.featureDim = featureDim;
        c.classes = classes;
        QVERIFY2(c.check().isEmpty(), qPrintable(c.check()));
        QCOMPARE(c.parameterCount(), parameters);
        QCOMPARE(probe::instantiatedParameters(c), parameters);
    }

    void baselineConfigurations()
    {
        const ModelConfig a = ModelConfig::defaults(QStringLiteral("asformer"));
        QCOMPARE(a.stages, 4); // encoder + 3 decoders
        QCOMPARE(a.featureMaps, 64);
        QCOMPARE(a.channelMasking, 0.3);
        QCOMPARE(a.dropout, 0.5);
        const ModelConfig b = ModelConfig::defaults(QStringLiteral("bilstm"));
        QCOMPARE(b.stages, 1);
        QCOMPARE(b.layersPG, 2);
        QCOMPARE(b.featureMaps, 256);
        // Neither can be causal, and a BiLSTM has one stage.
        for (ModelConfig c : {a, b}) {
            c.causal = true;
            QVERIFY2(c.check().contains(QStringLiteral("cannot be causal")), qPrintable(c.check()));
        }
        ModelConfig two = b;
        two.stages = 2;
        QVERIFY(!two.check().isEmpty());
        ModelConfig deep = a;
        deep.layersPG = 13;
        QVERIFY2(deep.check().contains(QStringLiteral("1-12")), qPrintable(deep.check()));
        // The channel masking rate survives model.json; older bundles without it mask nothing.
        auto back = ModelConfig::fromJson(a.toJson(), QStringLiteral("m"));
        QVERIFY(back.ok());
        QCOMPARE(back->channelMasking, 0.3);
        QJsonObject old = ModelConfig::defaults(QStringLiteral("mstcnpp")).toJson();
        old.remove(QStringLiteral("channel_masking"));
        QCOMPARE(ModelConfig::fromJson(old, QStringLiteral("m"))->channelMasking, 0.0);
        old.insert(QStringLiteral("channel_masking"), QStringLiteral("lots"));
        QVERIFY(!ModelConfig::fromJson(old, QStringLiteral("m")).ok());
    }

    // The C++ ASFormer and BiLSTM against independent PyTorch forward passes
    // (tests/reference_baselines.py) with the same weights: the paper's ASFormer on 300 frames
    // (blocks of 1 to 512 frames, the last block partial), a small one, and the BiLSTM.
    void baselinesEqualPyTorch_data()
    {
        QTest::addColumn<QString>("arch");
        QTest::addColumn<bool>("paper");
        QTest::addColumn<int>("frames");
        QTest::newRow("asformer paper") << QStringLiteral("asformer") << true << 300;
        QTest::newRow("asformer tiny") << QStringLiteral("asformer") << false << 45;
        QTest::newRow("bilstm paper") << QStringLiteral("bilstm") << true << 120;
        QTest::newRow("bilstm tiny") << QStringLiteral("bilstm") << false << 45;
    }
    void baselinesEqualPyTorch()
    {
        QFETCH(QString, arch);
        QFETCH(bool, paper);
        QFETCH(int, frames);
        if (!havePythonTorch())
            QSKIP("/usr/bin/python3 has no torch (apt install python3-torch): PyTorch cross-check skipped");
        const ModelConfig c = paper ? ModelConfig::defaults(arch) : tiny(arch);
        QTemporaryDir dir;
        const QString file = dir.filePath(QStringLiteral("case.pt"));
        QVERIFY(probe::saveReferenceCase(c, 5, randomFeatures(c.featureDim, frames, 8), file));
        QProcess py;
        py.start(QStringLiteral("/usr/bin/python3"), {QStringLiteral(XTAS_SOURCE_DIR "/tests/reference_baselines.py"), file, arch});
        QVERIFY(py.waitForFinished(300000));
        const QString out = QString::fromUtf8(py.readAllStandardOutput()).trimmed();
        QVERIFY2(py.exitCode() == 0, qPrintable(out + QString::fromUtf8(py.readAllStandardError())));
        qInfo("%s", qPrintable(out));
        const QStringList words = out.split(QLatin1Char(' '));
        QCOMPARE(words.size(), 4);
        QCOMPARE(words[1].toInt(), c.stages);
        QVERIFY2(words[3].toDouble() < 1e-4, qPrintable(out));
    }

    // The MS-TCN family's dilated convolution as matrix products (ml/gemmconv.h) against torch's
    // conv1d: output and gradients, with a frozen weight and without an input gradient, at the
    // edges (one frame, dilations past both ends), causal, batched and at the paper's size.
    void dilatedConvolutionEqualsTorch_data()
    {
        QTest::addColumn<int>("batch");
        QTest::addColumn<int>("channels");
        QTest::addColumn<int>("outputs");
        QTest::addColumn<int>("frames");
        QTest::addColumn<int>("dilation");
        QTest::addColumn<bool>("causal");
        QTest::newRow("one frame") << 1 << 8 << 8 << 1 << 1 << false;
        QTest::newRow("dilation past both ends") << 1 << 16 << 8 << 50 << 64 << false;
        QTest::newRow("causal, dilation past the start") << 1 << 16 << 8 << 50 << 32 << true;
        QTest::newRow("causal") << 1 << 64 << 64 << 600 << 16 << true;
        QTest::newRow("batch 3, more outputs than inputs") << 3 << 12 << 20 << 100 << 4 << false;
        QTest::newRow("causal batch") << 2 << 32 << 32 << 300 << 2 << true;
        QTest::newRow("paper size") << 1 << 64 << 64 << 2000 << 512 << false;
    }
    void dilatedConvolutionEqualsTorch()
    {
        QFETCH(int, batch);
        QFETCH(int, channels);
        QFETCH(int, outputs);
        QFETCH(int, frames);
        QFETCH(int, dilation);
        QFETCH(bool, causal);
        const probe::ConvolutionCheck c = probe::dilatedConvolutionAgainstTorch(batch, channels, outputs, frames, dilation, causal, 5);
        const QString what = differences({{"output", c.output}, {"input gradient", c.inputGradient},
                                          {"weight gradient", c.weightGradient}, {"bias gradient", c.biasGradient}});
        qInfo("%s", qPrintable(what));
        QVERIFY2(c.output < 1e-5 && c.inputGradient < 1e-5 && c.weightGradient < 1e-5 && c.biasGradient < 1e-5, qPrintable(what));
        QVERIFY(c.partialGradientsAgree);
        QVERIFY(c.biasUnchanged);
    }

    // The pointwise convolution's own autograd Function against the addmm composition it replaced:
    // the same bits forward and backward, on a contiguous and on a transposed (column-major) input,
    // at one frame (no bias reduction) and at the paper's size.
    void pointwiseConvolutionEqualsAddmm_data()
    {
        QTest::addColumn<int>("channels");
        QTest::addColumn<int>("outputs");
        QTest::addColumn<int>("frames");
        QTest::addColumn<bool>("transposed");
        QTest::newRow("paper size") << 64 << 64 << 2000 << false;
        QTest::newRow("192 to 64, transposed") << 192 << 64 << 300 << true;
        QTest::newRow("64 to 22, odd frames") << 64 << 22 << 777 << false;
        QTest::newRow("one frame") << 8 << 5 << 1 << false;
        QTest::newRow("one channel, transposed") << 1 << 4 << 9 << true;
        QTest::newRow("one channel, one output (column-major weight)") << 1 << 1 << 9 << false;
    }
    void pointwiseConvolutionEqualsAddmm()
    {
        QFETCH(int, channels);
        QFETCH(int, outputs);
        QFETCH(int, frames);
        QFETCH(bool, transposed);
        QVERIFY(probe::pointwiseConvolutionEqualsAddmm(channels, outputs, frames, transposed, 9));
    }

    void trainingStepEqualsReferenceConvolution_data()
    {
        QTest::addColumn<QString>("arch");
        QTest::addColumn<bool>("causal");
        QTest::addColumn<bool>("padded");
        for (const char *arch : {"mstcnpp", "mstcn", "tcn"})
            QTest::newRow(arch) << QString::fromLatin1(arch) << false << false;
        QTest::newRow("mstcn causal") << QStringLiteral("mstcn") << true << false;
        QTest::newRow("mstcnpp padded batch") << QStringLiteral("mstcnpp") << false << true;
        QTest::newRow("mstcn causal padded batch") << QStringLiteral("mstcn") << true << true;
    }
    void trainingStepEqualsReferenceConvolution()
    {
        QFETCH(QString, arch);
        QFETCH(bool, causal);
        QFETCH(bool, padded);
        ModelConfig c = tiny(arch);
        c.causal = causal;
        const probe::TrainingStepCheck r = probe::trainingStepAgainstReferenceConvolution(c, 3, 300, padded);
        qInfo("loss %g, parameter gradients %g", r.loss, r.parameterGradient);
        QVERIFY2(r.loss < 1e-5 && r.parameterGradient < 1e-4, qPrintable(QStringLiteral("loss %1, gradients %2").arg(r.loss).arg(r.parameterGradient)));
    }

    // The layers' fused x + dropout(f) (ml/dropoutresidual.h) against the composition of torch's
    // operations, on the same seed: the same output, gradients and generator state to the bit,
    // with torch's masks (its Mersenne Twister draws replayed, starting mid-way through its state)
    // and with the fast ones, at the paper's size, at other rates, batched, on non-contiguous
    // inputs and on one element.
    void fusedDropoutResidualEqualsComposition_data()
    {
        QTest::addColumn<QString>("masks");
        QTest::addColumn<double>("p");
        QTest::addColumn<int>("batch");
        QTest::addColumn<int>("channels");
        QTest::addColumn<int>("frames");
        QTest::addColumn<bool>("transposed");
        for (const char *masks : {"torch", "fast"}) {
            const QString m = QString::fromLatin1(masks);
            QTest::addRow("%s masks, paper size", masks) << m << 0.5 << 1 << 64 << 2000 << false;
            QTest::addRow("%s masks, p 0.3, batch 2, transposed", masks) << m << 0.3 << 2 << 16 << 500 << true;
            QTest::addRow("%s masks, p 0.6", masks) << m << 0.6 << 1 << 8 << 999 << false;
            QTest::addRow("%s masks, one element", masks) << m << 0.5 << 1 << 1 << 1 << false;
        }
    }
    void fusedDropoutResidualEqualsComposition()
    {
        QFETCH(QString, masks);
        QFETCH(double, p);
        QFETCH(int, batch);
        QFETCH(int, channels);
        QFETCH(int, frames);
        QFETCH(bool, transposed);
        const probe::DropoutResidualCheck c = probe::fusedDropoutResidualAgainstComposition(masks, p, batch, channels, frames, transposed, 11);
        // A LibTorch with MKL draws torch's masks another way, and they take the composition.
        QCOMPARE(c.fusedRan, masks == QLatin1String("fast") || probe::replaysTorchMasks());
        QVERIFY(c.referenceRan);
        QVERIFY(c.sameOutput);
        QVERIFY(c.sameInputGradient);
        QVERIFY(c.sameBranchGradient);
        QVERIFY(c.sameNextDraw);
        const double n = double(batch) * channels * frames;
        if (n >= 1000) // five binomial standard deviations
            QVERIFY2(std::abs(c.droppedFraction - p) < 5 * std::sqrt(p * (1 - p) / n), qPrintable(QString::number(c.droppedFraction)));
    }

    // Whole trainings through the fused pass and through the composition: the same losses and
    // the same weights, with both kinds of masks.
    void fusedDropoutTrainsAsTheComposition()
    {
        QTemporaryDir dir;
        const TrainingSet train = smallSet(3, 2);
        const auto restore = qScopeGuard([] { probe::setReferenceDropout(false); });
        for (const char *masks : {"torch", "fast"}) {
            TrainOptions o;
            o.config = tiny();
            o.recipe.epochs = 2;
            o.recipe.warmupEpochs = 1;
            o.dropoutMasks = QString::fromLatin1(masks);
            std::vector<ModelBundle> runs;
            for (bool reference : {false, true}) {
                probe::setReferenceDropout(reference);
                o.outDir = dir.filePath(QStringLiteral("%1-%2").arg(QLatin1String(masks)).arg(reference));
                auto r = trainModel(train, nullptr, fiveClasses(), o);
                QVERIFY2(r.ok(), qPrintable(r.error()));
                runs.push_back(*r);
            }
            probe::setReferenceDropout(false);
            for (int e = 0; e < 2; ++e)
                QCOMPARE(runs[0].history[e].trainLoss, runs[1].history[e].trainLoss);
            auto a = Segmenter::load(dir.filePath(QStringLiteral("%1-0").arg(QLatin1String(masks))));
            auto b = Segmenter::load(dir.filePath(QStringLiteral("%1-1").arg(QLatin1String(masks))));
            QVERIFY(a.ok() && b.ok());
            QCOMPARE(maxAbsDiff(*a->logits(train.features[0]), *b->logits(train.features[0])), 0.0);
        }
    }

    // The BiLSTM's fused recurrence and hand-written backward through time against torch's LSTM:
    // logits and every gradient in training, logits in inference (in chunks of 1024 frames), at
    // batch 1 (training) and more, on 1 frame (no recurrence), a few and many, with 1 and 2
    // layers, with dropout between the layers, and at the paper's size.
    void fusedRecurrenceEqualsTorch_data()
    {
        QTest::addColumn<int>("layers");
        QTest::addColumn<int>("hidden");
        QTest::addColumn<int>("batch");
        QTest::addColumn<int>("frames");
        QTest::addColumn<double>("dropout");
        QTest::newRow("one frame") << 2 << 16 << 1 << 1 << 0.0;
        QTest::newRow("one layer") << 1 << 16 << 1 << 9 << 0.0;
        QTest::newRow("batch of 3") << 2 << 16 << 3 << 40 << 0.0;
        QTest::newRow("long") << 2 << 16 << 1 << 600 << 0.0;
        QTest::newRow("dropout") << 2 << 16 << 1 << 300 << 0.5;
        QTest::newRow("chunked inference") << 2 << 16 << 2 << 2500 << 0.0;
        QTest::newRow("paper size") << 2 << 256 << 1 << 150 << 0.5;
    }
    void fusedRecurrenceEqualsTorch()
    {
        QFETCH(int, layers);
        QFETCH(int, hidden);
        QFETCH(int, batch);
        QFETCH(int, frames);
        QFETCH(double, dropout);
        ModelConfig c = tiny(QStringLiteral("bilstm"));
        c.layersPG = layers;
        c.featureMaps = hidden;
        c.dropout = dropout;
        const probe::RecurrenceCheck r = probe::fusedRecurrenceAgainstTorch(c, 17, batch, frames);
        QVERIFY(r.fusedRan && r.referenceRan);
        const QString what = differences({{"logits", r.logits}, {"input gradient", r.inputGradient},
                                          {"parameter gradients", r.parameterGradient}, {"inference", r.inferenceLogits}});
        qInfo("%s", qPrintable(what));
        QVERIFY2(r.logits < 1e-5 && r.inputGradient < 1e-4 && r.parameterGradient < 1e-4 && r.inferenceLogits < 1e-5, qPrintable(what));
        QVERIFY(r.inputGradientIrrelevant);
        QVERIFY(r.frozenWeightRespected);
    }

    void paddedBatchEqualsOneByOne_data()
    {
        QTest::addColumn<QString>("arch");
        for (const QString &arch : ModelConfig::architectures())
            QTest::newRow(qPrintable(arch)) << arch;
    }
    void paddedBatchEqualsOneByOne()
    {
        QFETCH(QString, arch);
        const ModelConfig c = tiny(arch);
        const std::vector<FloatMatrix> x{randomFeatures(24, 50, 1), randomFeatures(24, 23, 2), randomFeatures(24, 7, 3)};
        const auto single = probe::lastStageLogits(c, 9, x, false);
        const auto batched = probe::lastStageLogits(c, 9, x, true);
        for (std::size_t i = 0; i < x.size(); ++i) {
            QCOMPARE(batched[i].cols(), x[i].cols());
            QVERIFY2(maxAbsDiff(single[i], batched[i]) < 1e-5, qPrintable(QString::number(maxAbsDiff(single[i], batched[i]))));
        }
    }

    void lossByHand()
    {
        // One stage, 2 classes, 3 frames; weights 1 and 3; eps 0.1, lambda 0.15, tau 4.
        FloatMatrix z(2, 3);
        const float values[2][3] = {{0.0f, 2.0f, -3.0f}, {0.0f, 0.0f, 3.0f}};
        for (int c = 0; c < 2; ++c)
            for (int t = 0; t < 3; ++t)
                z.set(c, t, values[c][t]);
        const FrameLabels y{1, 0, 1};
        const std::vector<float> w{1.0f, 3.0f};
        TrainRecipe r;
        // Independent computation of the formula in docs/method.md, Loss and training.
        double ce = 0, weightSum = 0, smooth = 0;
        std::vector<std::array<double, 2>> logp(3);
        for (int t = 0; t < 3; ++t) {
            const double a = values[0][t], b = values[1][t], m = std::max(a, b);
            const double lse = m + std::log(std::exp(a - m) + std::exp(b - m));
            logp[std::size_t(t)] = {a - lse, b - lse};
        }
        for (int t = 0; t < 3; ++t) {
            const int yt = y[std::size_t(t)];
            ce += 0.9 * w[std::size_t(yt)] * -logp[std::size_t(t)][std::size_t(yt)] +
                  0.1 / 2.0 * (w[0] * -logp[std::size_t(t)][0] + w[1] * -logp[std::size_t(t)][1]);
            weightSum += w[std::size_t(yt)];
        }
        for (int t = 1; t < 3; ++t)
            for (int c = 0; c < 2; ++c) {
                const double d = logp[std::size_t(t)][std::size_t(c)] - logp[std::size_t(t - 1)][std::size_t(c)];
                smooth += std::min(d * d, 16.0);
            }
        const double expected = ce / weightSum + 0.15 * smooth / (2.0 * 2.0);
        const double got = probe::loss({{z}}, {y}, w, r);
        QVERIFY2(std::abs(got - expected) < 1e-5, qPrintable(QStringLiteral("%1 vs %2").arg(got).arg(expected)));
        // Two stages: the sum.
        QVERIFY(std::abs(probe::loss({{z, z}}, {y}, w, r) - 2 * expected) < 1e-5);
        // The clamp: a jump of log-probabilities beyond tau is capped at tau^2.
        FloatMatrix jump(2, 2);
        jump.set(0, 0, 30.0f);
        jump.set(1, 1, 30.0f);
        const double capped = probe::loss({{jump}}, {{0, 1}}, {1.0f, 1.0f}, r);
        const double ceJump = (0.9 * 0 + 0.05 * 30) * 2 / 2; // -log p ~ 0 for the true class, ~30 for the other
        QVERIFY2(std::abs(capped - (ceJump + 0.15 * 16.0 * 2 / 2)) < 1e-3, qPrintable(QString::number(capped)));
    }

    void paddedBatchLossIsTheMeanOfVideoLosses()
    {
        const FloatMatrix a = randomFeatures(5, 30, 4), b = randomFeatures(5, 12, 5);
        const FrameLabels ya(30, 2), yb(12, 4);
        const std::vector<float> w{1, 2, 0.5f, 1, 1.5f};
        TrainRecipe r;
        const double la = probe::loss({{a}}, {ya}, w, r), lb = probe::loss({{b}}, {yb}, w, r);
        const double both = probe::loss({{a}, {b}}, {ya, yb}, w, r);
        QVERIFY2(std::abs(both - (la + lb) / 2) < 1e-5, qPrintable(QStringLiteral("%1 vs %2").arg(both).arg((la + lb) / 2)));
    }

    void learningRateSchedule()
    {
        TrainRecipe r;
        QCOMPARE(r.learningRateAt(0), 1e-4);
        QCOMPARE(r.learningRateAt(4), 5e-4);
        QCOMPARE(r.learningRateAt(5), 5e-4);
        QVERIFY(std::abs(r.learningRateAt(52) - 5e-4 * 0.5 * (1 + std::cos(M_PI * 47.0 / 95.0))) < 1e-15);
        QVERIFY(r.learningRateAt(99) < 2e-6);
        QVERIFY(r.learningRateAt(99) > 0);
    }

    void sameSeedSameRunAndResumeIsExact()
    {
        QTemporaryDir dir;
        const TrainingSet train = smallSet(3, 1), val = smallSet(1, 2);
        TrainOptions o = tinyRun(4, 7, dir, QStringLiteral("a"));
        auto a = trainModel(train, &val, fiveClasses(), o);
        QVERIFY2(a.ok(), qPrintable(a.error()));
        o.outDir = dir.filePath(QStringLiteral("b"));
        auto b = trainModel(train, &val, fiveClasses(), o);
        QVERIFY(b.ok());
        for (int e = 0; e < 4; ++e)
            QCOMPARE(a->history[std::size_t(e)].trainLoss, b->history[std::size_t(e)].trainLoss);
        QVERIFY(a->history[0].validation.has_value());
        QCOMPARE(a->state, QStringLiteral("complete"));
        QVERIFY(!QFileInfo::exists(a->optimizerPath()));

        // Interrupt during epoch 3, resume: the same losses and weights as the straight run.
        o.outDir = dir.filePath(QStringLiteral("c"));
        std::atomic<bool> cancel{false};
        auto interrupted = trainModel(train, &val, fiveClasses(), o, [&](const TrainProgress &p) {
            if (p.record && p.epoch == 2)
                cancel = true;
        }, &cancel);
        QVERIFY(!interrupted.ok());
        QVERIFY2(interrupted.error().contains(QStringLiteral("resume with --resume")), qPrintable(interrupted.error()));
        auto partial = ModelBundle::read(o.outDir);
        QVERIFY2(partial.ok(), qPrintable(partial.error()));
        QCOMPARE(partial->state, QStringLiteral("interrupted"));
        QCOMPARE(int(partial->history.size()), 2);
        o.resume = true;
        auto resumed = trainModel(train, &val, fiveClasses(), o);
        QVERIFY2(resumed.ok(), qPrintable(resumed.error()));
        QCOMPARE(int(resumed->history.size()), 4);
        for (int e = 0; e < 4; ++e)
            QCOMPARE(resumed->history[std::size_t(e)].trainLoss, a->history[std::size_t(e)].trainLoss);
        auto sa = Segmenter::load(dir.filePath(QStringLiteral("a")));
        auto sc = Segmenter::load(dir.filePath(QStringLiteral("c")));
        QVERIFY(sa.ok() && sc.ok());
        QCOMPARE(maxAbsDiff(*sa->logits(val.features[0]), *sc->logits(val.features[0])), 0.0);
        // Another seed is another run; an existing bundle is not overwritten.
        o.resume = false;
        o.recipe.seed = 8;
        QVERIFY(!trainModel(train, &val, fiveClasses(), o).ok());
        o.outDir = dir.filePath(QStringLiteral("d"));
        QVERIFY(trainModel(train, &val, fiveClasses(), o)->history[0].trainLoss != a->history[0].trainLoss);
    }

    // --validate-every N: validation records after every Nth epoch and the last only, and the same
    // weights and losses as validating every epoch (validation draws nothing and changes nothing).
    void validateEveryThinsOnlyTheValidationRecords()
    {
        QTemporaryDir dir;
        const TrainingSet train = smallSet(3, 1), val = smallSet(1, 2);
        TrainOptions o = tinyRun(5, 11, dir, QStringLiteral("every"));
        auto every = trainModel(train, &val, fiveClasses(), o);
        QVERIFY2(every.ok(), qPrintable(every.error()));
        o.validateEvery = 2;
        o.outDir = dir.filePath(QStringLiteral("thin"));
        auto thin = trainModel(train, &val, fiveClasses(), o);
        QVERIFY2(thin.ok(), qPrintable(thin.error()));
        QCOMPARE(int(thin->history.size()), 5);
        for (int e = 0; e < 5; ++e) {
            const EpochRecord &a = every->history[std::size_t(e)], &b = thin->history[std::size_t(e)];
            QCOMPARE(b.trainLoss, a.trainLoss);
            QVERIFY(a.validation.has_value());
            // Epochs 2 and 4, and 5 as the last.
            QCOMPARE(b.validation.has_value(), e == 1 || e == 3 || e == 4);
            if (b.validation)
                QCOMPARE(*b.validation, *a.validation);
        }
        QVERIFY(!every->sha256(QStringLiteral("model.pt")).isEmpty());
        QCOMPARE(thin->sha256(QStringLiteral("model.pt")), every->sha256(QStringLiteral("model.pt")));
    }

    // torch's dropout masks drawn by the AVX-512 copy of ml/torchmasks.h: the same bytes and the
    // same engine state as the portable copy, from states part-way through (odd and even word
    // offsets, one word before a regeneration), over lengths around the state's 312 elements.
    void torchMasksAvx512EqualsPortable_data()
    {
        QTest::addColumn<int>("next"); // the engine's next word; left = 625 - next (at::mt19937)
        QTest::addColumn<int>("elements");
        QTest::newRow("just regenerated, one element") << 1 << 1;
        QTest::newRow("odd offset, 311") << 2 << 311;
        QTest::newRow("even offset, 313") << 101 << 313;
        QTest::newRow("one word before regeneration, 312") << 623 << 312;
        QTest::newRow("regenerates first, the paper's layer") << 624 << 64 * 2000;
        QTest::newRow("chunk boundary") << 8 << 2049;
    }
    void torchMasksAvx512EqualsPortable()
    {
#if defined(__x86_64__) && defined(__GNUC__)
        // The build must not lose the AVX-512 copy unnoticed on a CPU that has it.
        QCOMPARE(ml::torchmasks::hasAvx512(), __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw")
                                                  && __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq"));
#endif
        if (!ml::torchmasks::hasAvx512())
            QSKIP("this CPU has no AVX-512: only the portable copy runs here");
        QFETCH(int, next);
        QFETCH(int, elements);
        // A state as seeding leaves it (std::mt19937's initialisation), part-way through its words.
        ml::torchmasks::TwisterState a;
        a.words[0] = 20261221u;
        for (int j = 1; j < ml::torchmasks::kStateWords; ++j)
            a.words[j] = 1812433253u * (a.words[j - 1] ^ (a.words[j - 1] >> 30)) + std::uint32_t(j);
        a.next = std::uint32_t(next);
        a.left = ml::torchmasks::kStateWords + 1 - next;
        ml::torchmasks::TwisterState b = a;
        for (const double q : {0.5, 0.4}) { // twice: the second from the state the first left
            const auto below = std::uint64_t(std::ceil(q * double(std::uint64_t(1) << 53)));
            const auto n = std::size_t(elements);
            std::vector<std::uint8_t> portable(n), avx(n);
            ml::torchmasks::keepBytesPortable(a, below, portable.data(), elements);
            ml::torchmasks::keepBytesAvx512(b, below, avx.data(), elements);
            QVERIFY(portable == avx);
            QCOMPARE(b.left, a.left);
            QCOMPARE(b.next, a.next);
            QVERIFY(std::equal(a.words, a.words + ml::torchmasks::kStateWords, b.words));
            const auto kept = std::count(portable.begin(), portable.end(), std::uint8_t(1));
            QVERIFY(elements < 1000 || std::abs(double(kept) / elements - q) < 0.01);
        }
    }

    // The fast dropout masks drop at the configured rate (to 1/65536), scale what they keep, are
    // reproducible from the seed, and differ from torch's own masks (another random stream).
    void fastDropoutMasksHaveTheRate()
    {
        const int n = 1 << 20;
        for (double p : {0.5, 0.6}) {
            const std::vector<float> fast = probe::trainingDropout(QStringLiteral("fast"), p, n, 3);
            QCOMPARE(int(fast.size()), n);
            int dropped = 0;
            for (float v : fast) {
                QVERIFY(v == 0.0f || std::abs(v - float(1.0 / (1.0 - p))) < 1e-5f);
                dropped += v == 0.0f;
            }
            // Binomial standard deviation at n = 2^20 is below 5e-4: 3e-3 is six of them.
            QVERIFY2(std::abs(double(dropped) / n - p) < 3e-3, qPrintable(QString::number(double(dropped) / n)));
            QCOMPARE(probe::trainingDropout(QStringLiteral("fast"), p, n, 3), fast);
            QVERIFY(probe::trainingDropout(QStringLiteral("fast"), p, n, 4) != fast);
            QVERIFY(probe::trainingDropout(QStringLiteral("torch"), p, n, 3) != fast);
        }
        // Neighbouring elements are independent: pairs (kept, kept) as often as (1 - p)^2.
        const std::vector<float> v = probe::trainingDropout(QStringLiteral("fast"), 0.5, n, 5);
        int both = 0;
        for (int i = 0; i + 1 < n; i += 2)
            both += v[std::size_t(i)] != 0.0f && v[std::size_t(i + 1)] != 0.0f;
        QVERIFY2(std::abs(double(both) / (n / 2) - 0.25) < 4e-3, qPrintable(QString::number(double(both) / (n / 2))));
    }

    // Training with them: recorded in model.json (older bundles read as torch), the same run again
    // gives the same losses, another masks kind another run; each epoch records where its time went.
    void fastDropoutMasksTrainAndAreRecorded()
    {
        QTemporaryDir dir;
        const TrainingSet train = smallSet(3, 1);
        TrainOptions o;
        o.config = tiny();
        o.recipe.epochs = 2;
        o.recipe.warmupEpochs = 1;
        o.dropoutMasks = QStringLiteral("fast");
        o.outDir = dir.filePath(QStringLiteral("fast"));
        auto a = trainModel(train, nullptr, fiveClasses(), o);
        QVERIFY2(a.ok(), qPrintable(a.error()));
        QCOMPARE(a->config.dropoutMasks, QStringLiteral("fast"));
        auto read = ModelBundle::read(o.outDir);
        QVERIFY2(read.ok(), qPrintable(read.error()));
        QCOMPARE(read->config.dropoutMasks, QStringLiteral("fast"));
        o.outDir = dir.filePath(QStringLiteral("fast2"));
        auto b = trainModel(train, nullptr, fiveClasses(), o);
        QVERIFY(b.ok());
        QCOMPARE(b->history[1].trainLoss, a->history[1].trainLoss);
        o.dropoutMasks = QStringLiteral("torch");
        o.outDir = dir.filePath(QStringLiteral("torch"));
        auto c = trainModel(train, nullptr, fiveClasses(), o);
        QVERIFY(c.ok());
        QVERIFY(c->history[1].trainLoss != a->history[1].trainLoss);
        o.dropoutMasks = QStringLiteral("bernoulli");
        o.outDir = dir.filePath(QStringLiteral("bad"));
        auto bad = trainModel(train, nullptr, fiveClasses(), o);
        QVERIFY(!bad.ok());
        QVERIFY2(bad.error().contains(QStringLiteral("dropout masks")), qPrintable(bad.error()));
        for (const char *phase : {"data", "forward", "backward", "optimizer", "metrics", "validation", "checkpoint"})
            QVERIFY2(read->history[0].timing.contains(QLatin1String(phase)), phase);
        QVERIFY(read->history[0].timing.value(QStringLiteral("forward")).toDouble() > 0);
        QVERIFY(read->history[0].timing.value(QStringLiteral("backward")).toDouble() > 0);
    }

    void bundleRoundTripAndFineTuning()
    {
        QTemporaryDir dir;
        const TrainingSet train = smallSet(2, 3);
        TrainOptions o;
        o.config = tiny(QStringLiteral("mstcn"));
        o.recipe.epochs = 2;
        o.recipe.warmupEpochs = 1;
        o.outDir = dir.filePath(QStringLiteral("src"));
        o.data = {{QStringLiteral("split"), QStringLiteral("x")}};
        auto src = trainModel(train, nullptr, fiveClasses(), o);
        QVERIFY(src.ok());
        auto read = ModelBundle::read(o.outDir);
        QVERIFY(read.ok());
        QCOMPARE(read->toJson(), src->toJson());
        QCOMPARE(read->parameters, o.config.parameterCount());
        QCOMPARE(read->vocabulary, fiveClasses().names());
        QCOMPARE(read->config.arch, QStringLiteral("mstcn"));
        QVERIFY(read->init.isEmpty());
        QCOMPARE(read->history[1].epoch, 2);
        QVERIFY(read->history[1].seconds > 0);
        // Fine-tuning starts from the source weights (its first epoch's loss is lower than the
        // source's first) and records where it came from; the architecture comes from the source.
        TrainOptions ft = o;
        ft.config = tiny(); // ignored
        ft.initBundle = o.outDir;
        ft.outDir = dir.filePath(QStringLiteral("ft"));
        auto tuned = trainModel(train, nullptr, fiveClasses(), ft);
        QVERIFY2(tuned.ok(), qPrintable(tuned.error()));
        QCOMPARE(tuned->init, src->folder);
        QCOMPARE(tuned->initSha256, src->sha256(QStringLiteral("model.pt"))); // the weights it started from
        auto reread = ModelBundle::read(ft.outDir);
        QVERIFY2(reread.ok(), qPrintable(reread.error()));
        QCOMPARE(reread->initSha256, tuned->initSha256);
        QVERIFY(read->initSha256.isEmpty() && !read->toJson().contains(QStringLiteral("init_sha256")));
        QCOMPARE(tuned->config.arch, QStringLiteral("mstcn"));
        QVERIFY(tuned->history[0].trainLoss < src->history[0].trainLoss);
        // A vocabulary that differs from the source bundle's is refused.
        ft.outDir = dir.filePath(QStringLiteral("ft2"));
        auto other = trainModel(train, nullptr, Vocabulary({QStringLiteral("a"), QStringLiteral("b"), QStringLiteral("c"), QStringLiteral("d"), QStringLiteral("z")}), ft);
        QVERIFY(!other.ok());
        QVERIFY2(other.error().contains(QStringLiteral("vocabulary differs")), qPrintable(other.error()));
    }

    // The baselines go through training (padded batches of 2), the bundle and inference like the
    // TCNs, and learn: the last epoch's loss is below the first's.
    void baselinesTrainSaveAndPredict_data()
    {
        QTest::addColumn<QString>("arch");
        QTest::newRow("asformer") << QStringLiteral("asformer");
        QTest::newRow("bilstm") << QStringLiteral("bilstm");
    }
    void baselinesTrainSaveAndPredict()
    {
        QFETCH(QString, arch);
        QTemporaryDir dir;
        const TrainingSet train = smallSet(3, 21);
        TrainOptions o;
        o.config = tiny(arch);
        o.recipe.epochs = 6;
        o.recipe.warmupEpochs = 1;
        o.recipe.batchSize = 2;
        o.recipe.learningRate = 5e-3;
        o.outDir = dir.filePath(arch);
        auto b = trainModel(train, nullptr, fiveClasses(), o);
        QVERIFY2(b.ok(), qPrintable(b.error()));
        QVERIFY2(b->history.back().trainLoss < b->history.front().trainLoss,
                 qPrintable(QStringLiteral("%1 -> %2").arg(b->history.front().trainLoss).arg(b->history.back().trainLoss)));
        auto read = ModelBundle::read(o.outDir);
        QVERIFY(read.ok());
        QCOMPARE(read->config.arch, arch);
        QCOMPARE(read->parameters, o.config.parameterCount());
        auto s = Segmenter::load(o.outDir);
        QVERIFY2(s.ok(), qPrintable(s.error()));
        auto logits = s->logits(train.features[0]);
        QVERIFY2(logits.ok(), qPrintable(logits.error()));
        QCOMPARE(logits->rows(), 5);
        QCOMPARE(logits->cols(), train.features[0].cols());
    }

    void badBundlesAndInputs()
    {
        QTemporaryDir dir;
        const TrainingSet train = smallSet(1, 4);
        TrainOptions o;
        o.config = tiny();
        o.recipe.epochs = 1;
        o.outDir = dir.filePath(QStringLiteral("m"));
        QVERIFY(trainModel(train, nullptr, fiveClasses(), o).ok());
        auto good = Segmenter::load(o.outDir);
        QVERIFY(good.ok());
        auto wrongDim = good->logits(randomFeatures(23, 10, 1), QStringLiteral("s1"));
        QVERIFY(!wrongDim.ok());
        QVERIFY2(wrongDim.error().contains(QStringLiteral("s1: feature dimension 23, but the model")), qPrintable(wrongDim.error()));
        QVERIFY(good->vocabularyMismatch(fiveClasses().names()).isEmpty());
        QVERIFY(good->vocabularyMismatch({QStringLiteral("a")}).contains(QStringLiteral("the model has 5 classes, the dataset 1")));

        // A damaged model.pt is an error naming it, never a crash: model.json's checksum catches
        // it; a bundle without checksums (written before they were recorded) fails in the reader.
        test::writeFile(o.outDir + QStringLiteral("/model.pt"), "garbage");
        auto corrupt = Segmenter::load(o.outDir);
        QVERIFY(!corrupt.ok());
        QVERIFY2(corrupt.error().contains(QStringLiteral("model.pt: the file does not match model.json")), qPrintable(corrupt.error()));
        QJsonObject json = QJsonDocument::fromJson(readFile(o.outDir + QStringLiteral("/model.json"))).object();
        json.remove(QStringLiteral("files"));
        test::writeFile(o.outDir + QStringLiteral("/model.json"), QJsonDocument(json).toJson());
        corrupt = Segmenter::load(o.outDir);
        QVERIFY(!corrupt.ok());
        QVERIFY2(corrupt.error().contains(QStringLiteral("model.pt: cannot read the weights")), qPrintable(corrupt.error()));
        // Weights of the right shapes but another precision: refused, not misread.
        for (const QString &dtype : {QStringLiteral("float16"), QStringLiteral("float64")}) {
            QVERIFY(probe::saveWeightsAs(o.config, dtype, o.outDir + QStringLiteral("/model.pt")));
            auto typed = Segmenter::load(o.outDir);
            QVERIFY(!typed.ok());
            QVERIFY2(typed.error().contains(QStringLiteral("but the weights must be Float")), qPrintable(typed.error()));
        }
        // Weights of another architecture (a bundle whose model.json says otherwise).
        const QString other = dir.filePath(QStringLiteral("other"));
        o.outDir = other;
        o.config.featureMaps = 8;
        QVERIFY(trainModel(train, nullptr, fiveClasses(), o).ok());
        QFile::remove(dir.filePath(QStringLiteral("m/model.pt")));
        QFile::copy(other + QStringLiteral("/model.pt"), dir.filePath(QStringLiteral("m/model.pt")));
        auto mismatch = Segmenter::load(dir.filePath(QStringLiteral("m")));
        QVERIFY(!mismatch.ok());
        QVERIFY2(mismatch.error().contains(QStringLiteral("do not fit the architecture")), qPrintable(mismatch.error()));
        QFile::remove(dir.filePath(QStringLiteral("m/model.pt")));
        QVERIFY(Segmenter::load(dir.filePath(QStringLiteral("m"))).error().contains(QStringLiteral("the weights are missing")));
        json = QJsonDocument::fromJson(readFile(dir.filePath(QStringLiteral("m/model.json")))).object();
        json.insert(QStringLiteral("init_sha256"), QStringLiteral("not a checksum"));
        test::writeFile(dir.filePath(QStringLiteral("m/model.json")), QJsonDocument(json).toJson());
        QVERIFY(ModelBundle::read(dir.filePath(QStringLiteral("m"))).error().contains(QStringLiteral("model.json: init_sha256 must be a SHA-256 in hex")));
        test::writeFile(dir.filePath(QStringLiteral("m/model.json")), "{");
        QVERIFY(Segmenter::load(dir.filePath(QStringLiteral("m"))).error().contains(QStringLiteral("model.json: invalid JSON")));
        // Training data that does not fit.
        o.outDir = dir.filePath(QStringLiteral("x"));
        o.config.featureDim = 30;
        auto dim = trainModel(train, nullptr, fiveClasses(), o);
        QVERIFY(!dim.ok());
        QVERIFY2(dim.error().contains(QStringLiteral("dimension 24, the model expects 30")), qPrintable(dim.error()));
        QVERIFY(trainModel(TrainingSet{}, nullptr, fiveClasses(), o).error().contains(QStringLiteral("training set is empty")));
    }

    void interruptedFirstEpochLeavesNoBundle()
    {
        // Cancelled before any epoch finished: no model.json that would neither load nor resume.
        QTemporaryDir dir;
        const TrainingSet train = smallSet(2, 4);
        TrainOptions o;
        o.config = tiny();
        o.recipe.epochs = 2;
        o.outDir = dir.filePath(QStringLiteral("m"));
        const std::atomic<bool> cancel{true};
        auto r = trainModel(train, nullptr, fiveClasses(), o, {}, &cancel);
        QVERIFY(!r.ok());
        QVERIFY2(r.error().contains(QStringLiteral("before any epoch had finished: nothing was saved")), qPrintable(r.error()));
        QVERIFY(!QFileInfo::exists(o.outDir + QStringLiteral("/model.json")));
        QVERIFY(trainModel(train, nullptr, fiveClasses(), o).ok()); // the folder is free for a fresh run
    }

    void resumeRefusesWeightsOfAnotherEpoch()
    {
        // A kill between writing model.pt and model.json leaves epoch-2 weights beside an epoch-1
        // model.json: resuming would silently train epoch 2 again on them. The checksum says so.
        // Resuming with another --init is refused too.
        QTemporaryDir dir;
        const TrainingSet train = smallSet(2, 4);
        TrainOptions o;
        o.config = tiny();
        o.recipe.epochs = 3;
        o.outDir = dir.filePath(QStringLiteral("m"));
        std::atomic<bool> cancel{false};
        QByteArray epochOneJson;
        auto r = trainModel(train, nullptr, fiveClasses(), o, [&](const TrainProgress &p) {
            if (p.record && p.epoch == 1)
                epochOneJson = readFile(o.outDir + QStringLiteral("/model.json"));
            if (p.record && p.epoch == 2)
                cancel = true;
        }, &cancel);
        QVERIFY(!r.ok());
        QVERIFY(!epochOneJson.isEmpty());
        // Resuming from another source than the interrupted run started from is refused (its model.json would pair them).
        TrainOptions source = o;
        source.outDir = dir.filePath(QStringLiteral("source"));
        source.recipe.epochs = 1;
        QVERIFY(trainModel(train, nullptr, fiveClasses(), source).ok());
        TrainOptions otherSource = o;
        otherSource.resume = true;
        otherSource.initBundle = source.outDir;
        auto mixed = trainModel(train, nullptr, fiveClasses(), otherSource);
        QVERIFY(!mixed.ok());
        QVERIFY2(mixed.error().contains(QStringLiteral("the interrupted run started from random weights, not from")), qPrintable(mixed.error()));
        test::writeFile(o.outDir + QStringLiteral("/model.json"), epochOneJson); // as if killed before model.json was replaced
        o.resume = true;
        auto resumed = trainModel(train, nullptr, fiveClasses(), o);
        QVERIFY(!resumed.ok());
        QVERIFY2(resumed.error().contains(QStringLiteral("cannot resume")) && resumed.error().contains(QStringLiteral("another epoch")),
                 qPrintable(resumed.error()));
    }

    void splitInferenceStopsWhenCancelled()
    {
        // What Ctrl-C in xtas predict / eval / calibrate sets: the split's inference stops before
        // the next stream, with an error instead of logits.
        QTemporaryDir dir;
        SynthConfig c;
        c.handTrain = 1;
        c.handVal = 1;
        c.robotTrain = 1;
        c.robotVal = 1;
        c.robotTest = 1;
        c.robotCal = 1;
        c.videos = false;
        auto ds = Synthesizer(c).run(dir.filePath(QStringLiteral("ds")), {}, nullptr, 2);
        QVERIFY2(ds.ok(), qPrintable(ds.error()));
        auto train = loadTrainingSet(*ds, QStringLiteral("robot_train"), 192, true);
        QVERIFY(train.ok());
        TrainOptions o;
        o.config = tiny();
        o.config.featureDim = 192;
        o.config.classes = ds->vocabulary.size();
        o.recipe.epochs = 1;
        o.outDir = dir.filePath(QStringLiteral("m"));
        QVERIFY(trainModel(*train, nullptr, ds->vocabulary, o).ok());
        auto model = Segmenter::load(o.outDir);
        QVERIFY(model.ok());
        std::atomic<bool> cancel{false};
        auto all = splitLogits(*model, *ds, QStringLiteral("robot_test"), true, &cancel);
        QVERIFY2(all.ok(), qPrintable(all.error()));
        QCOMPARE(all->streams.size(), 2);
        cancel = true;
        auto stopped = splitLogits(*model, *ds, QStringLiteral("robot_test"), true, &cancel);
        QVERIFY(!stopped.ok());
        QCOMPARE(stopped.error(), QStringLiteral("interrupted"));
    }

    void smallModelOverfitsAShortSequence()
    {
        // One 160-frame synthetic sequence, a small MS-TCN++, no dropout: >= 95% frame accuracy.
        QTemporaryDir dir;
        const TrainingSet one = smallSet(1, 11);
        TrainOptions o;
        o.config = tiny();
        o.config.dropout = 0.0;
        o.config.featureMaps = 32;
        o.recipe.epochs = 150;
        o.recipe.learningRate = 5e-3;
        o.recipe.warmupEpochs = 5;
        o.outDir = dir.filePath(QStringLiteral("fit"));
        auto b = trainModel(one, nullptr, fiveClasses(), o);
        QVERIFY2(b.ok(), qPrintable(b.error()));
        auto s = Segmenter::load(o.outDir);
        QVERIFY(s.ok());
        const FrameLabels pred = Segmenter::argmax(*s->logits(one.features[0]));
        int correct = 0;
        for (std::size_t t = 0; t < pred.size(); ++t)
            correct += pred[t] == one.labels[0][t];
        const double acc = double(correct) / double(pred.size());
        qInfo("overfit accuracy %.3f after %d epochs (loss %.4f -> %.4f)", acc, o.recipe.epochs, b->history.front().trainLoss, b->history.back().trainLoss);
        QVERIFY(acc >= 0.95);
    }

    // Causal models: replacing the features after frame t changes no logit at frames <= t, bit for
    // bit, alone and inside a zero-padded batch with longer and shorter sequences; the same
    // replacement does change an offline model's earlier logits (so the check can fail).
    void causalOutputsIgnoreTheFuture_data()
    {
        QTest::addColumn<QString>("arch");
        QTest::addColumn<bool>("batched");
        for (const char *arch : {"mstcnpp", "mstcn", "tcn"})
            for (bool batched : {false, true})
                QTest::newRow(qPrintable(QStringLiteral("%1 %2").arg(QLatin1String(arch), batched ? QStringLiteral("batch") : QStringLiteral("alone"))))
                    << QString::fromLatin1(arch) << batched;
    }
    void causalOutputsIgnoreTheFuture()
    {
        QFETCH(QString, arch);
        QFETCH(bool, batched);
        ModelConfig c = tiny(arch);
        c.layersPG = 6; // dilations up to 32, more than some of the cut points below
        c.causal = true;
        const int T = 80;
        const FloatMatrix x = randomFeatures(24, T, 11);
        for (int t : {0, 9, 31, 64, T - 2}) {
            FloatMatrix changed = x;
            const FloatMatrix noise = randomFeatures(24, T, 100 + std::uint64_t(t));
            for (int d = 0; d < 24; ++d)
                for (int f = t + 1; f < T; ++f)
                    changed.set(d, f, noise.at(d, f) * 3.0f);
            const auto run = [&](const ModelConfig &config, const FloatMatrix &features) {
                // Padded batch: a longer and a shorter sequence around the one under test.
                const std::vector<FloatMatrix> in = batched
                    ? std::vector<FloatMatrix>{randomFeatures(24, T + 25, 5), features, randomFeatures(24, 13, 6)}
                    : std::vector<FloatMatrix>{features};
                return probe::lastStageLogits(config, 3, in, batched)[batched ? 1 : 0];
            };
            const FloatMatrix a = run(c, x), b = run(c, changed);
            for (int k = 0; k < c.classes; ++k)
                for (int f = 0; f <= t; ++f)
                    QVERIFY2(a.at(k, f) == b.at(k, f), qPrintable(QStringLiteral("class %1 frame %2 changed (cut at %3): %4 vs %5").arg(k).arg(f).arg(t).arg(a.at(k, f)).arg(b.at(k, f))));
            bool later = false;
            for (int k = 0; k < c.classes && t + 1 < T; ++k)
                later = later || a.at(k, t + 1) != b.at(k, t + 1);
            QVERIFY2(later || t + 1 >= T, "the frame after the cut must see the change");
            ModelConfig offline = c;
            offline.causal = false;
            const FloatMatrix oa = run(offline, x), ob = run(offline, changed);
            bool earlier = false;
            for (int k = 0; k < c.classes; ++k)
                earlier = earlier || oa.at(k, t) != ob.at(k, t);
            QVERIFY2(earlier, "an offline model sees the future");
        }
    }

    // A causal bundle's inference (the frame-by-frame engine) equals the torch forward pass of the
    // same weights, and a prefix of the features gives exactly the prefix of the logits.
    void streamingEngineEqualsTorch_data()
    {
        QTest::addColumn<QString>("arch");
        QTest::newRow("mstcnpp") << QStringLiteral("mstcnpp");
        QTest::newRow("mstcn") << QStringLiteral("mstcn");
        QTest::newRow("tcn") << QStringLiteral("tcn");
    }
    void streamingEngineEqualsTorch()
    {
        QFETCH(QString, arch);
        QTemporaryDir dir;
        TrainOptions o;
        o.config = tiny(arch);
        o.causal = true;
        o.recipe.epochs = 1;
        o.outDir = dir.filePath(QStringLiteral("m"));
        auto trained = trainModel(smallSet(2, 21), nullptr, fiveClasses(), o);
        QVERIFY2(trained.ok(), qPrintable(trained.error()));
        QVERIFY(trained->config.causal);
        QVERIFY(readFile(dir.filePath(QStringLiteral("m/model.json"))).contains("\"causal\": true"));
        QVERIFY(trained->data.value(QStringLiteral("longest_stream_frames")).toInt() >= 160);
        auto s = Segmenter::load(o.outDir);
        QVERIFY2(s.ok(), qPrintable(s.error()));
        QVERIFY(s->isCausal());
        const FloatMatrix x = randomFeatures(24, 120, 9);
        auto live = s->logits(x);
        auto torchPass = s->batchLogits({x});
        QVERIFY(live.ok() && torchPass.ok());
        QVERIFY2(maxAbsDiff(*live, torchPass->front()) < 1e-4, qPrintable(QString::number(maxAbsDiff(*live, torchPass->front()))));
        FloatMatrix prefix(24, 47);
        for (int d = 0; d < 24; ++d)
            for (int t = 0; t < 47; ++t)
                prefix.set(d, t, x.at(d, t));
        auto part = s->logits(prefix);
        QVERIFY(part.ok());
        for (int k = 0; k < 5; ++k)
            for (int t = 0; t < 47; ++t)
                QCOMPARE(part->at(k, t), live->at(k, t));
        // Frame by frame through the engine the live mode uses: the same numbers again.
        auto engine = s->streaming();
        QVERIFY(engine.ok());
        std::vector<float> column(24);
        for (int t = 0; t < 120; ++t) {
            for (int d = 0; d < 24; ++d)
                column[std::size_t(d)] = x.at(d, t);
            const std::vector<float> &l = engine->push(column.data());
            for (int k = 0; k < 5; ++k)
                QCOMPARE(l[std::size_t(k)], live->at(k, t));
        }
    }

    void offlineBundleRefusesStreaming()
    {
        QTemporaryDir dir;
        TrainOptions o;
        o.config = tiny();
        o.recipe.epochs = 1;
        o.outDir = dir.filePath(QStringLiteral("m"));
        QVERIFY(trainModel(smallSet(1, 2), nullptr, fiveClasses(), o).ok());
        auto s = Segmenter::load(o.outDir);
        QVERIFY(s.ok() && !s->isCausal());
        auto engine = s->streaming();
        QVERIFY(!engine.ok());
        QVERIFY2(engine.error().contains(QStringLiteral("not causal")) && engine.error().contains(o.outDir), qPrintable(engine.error()));
    }
};

QTEST_GUILESS_MAIN(TestMl)
#include "test_ml.moc"
