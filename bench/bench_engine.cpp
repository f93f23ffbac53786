// The engine against plain PyTorch, side by side in one run on the same data and threads:
// training throughput (frames per second of an epoch, batch of 1 video, the paper's MS-TCN++
// 4 x 14 layers x 64 maps) and inference (ms per 10k frames). Also the project's batched training
// (4 videos per step, masked), which changes the optimisation trajectory and is an option, and
// the engine with torch's conv1d in its layers instead of ml/gemmconv.h's matrix products, and
// with the layers' x + dropout(f) as torch's separate operations instead of ml/dropoutresidual.h.
// Run: build/release/bench/bench_engine [THREADS] [VIDEOS] [FRAMES]
#include "benchutil.h"
#include "common/random.h"
#include "data/npy.h"
#include "ml/modelprobe.h"
#include "ml/segmenter.h"
#include "ml/trainer.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>

#include <cstdio>

using namespace xtas;

namespace {

using bench::cpuModel;

FloatMatrix features(int D, int T, Rng &rng)
{
    FloatMatrix m(D, T);
    float *d = m.mutableData();
    for (qint64 i = 0; i < qint64(D) * T; ++i)
        d[i] = float(rng.normal());
    return m;
}

double trainFramesPerSecond(const TrainingSet &set, int batch, const QString &dir, int epochs, const QString &masks = QStringLiteral("torch"))
{
    TrainOptions o;
    o.config = ModelConfig::defaults(QStringLiteral("mstcnpp"));
    o.config.featureDim = set.featureDim();
    o.recipe.epochs = epochs;
    o.recipe.warmupEpochs = 1;
    o.recipe.batchSize = batch;
    o.dropoutMasks = masks;
    o.outDir = dir;
    QStringList names;
    for (int c = 0; c < 22; ++c)
        names.append(QStringLiteral("c%1").arg(c));
    auto b = trainModel(set, nullptr, Vocabulary(names), o);
    if (!b) {
        std::fprintf(stderr, "%s\n", qPrintable(b.error()));
        return 0;
    }
    double best = 1e30;
    const EpochRecord *fastest = nullptr;
    for (const EpochRecord &e : b->history)
        if (e.seconds < best) {
            best = e.seconds;
            fastest = &e;
        }
    // Where that epoch's time went (the trainer's per-phase clocks, docs in modelbundle.h).
    if (fastest) {
        std::printf("epoch breakdown, batch %d, %s dropout masks (%.2f s):", batch, qPrintable(masks), fastest->seconds);
        for (const char *phase : {"data", "forward", "backward", "optimizer", "metrics", "validation", "checkpoint"}) {
            const double s = fastest->timing.value(QLatin1String(phase)).toDouble();
            std::printf(" %s %.3f s (%.0f%%)", phase, s, 100.0 * s / fastest->seconds);
        }
        std::printf("\n");
    }
    return double(set.frames()) / best;
}

} // namespace

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    const QStringList args = app.arguments();
    const int threads = setTorchThreads(args.value(1).toInt());
    const int videos = args.size() > 2 ? args[2].toInt() : 8;
    const int frames = args.size() > 3 ? args[3].toInt() : 2000;
    const int epochs = 2;
    QTemporaryDir dir;
    Rng rng(1);
    TrainingSet set;
    for (int v = 0; v < videos; ++v) {
        set.names.append(QStringLiteral("v%1").arg(v));
        set.features.push_back(features(192, frames, rng));
        FrameLabels y(static_cast<std::size_t>(frames));
        for (int t = 0; t < frames; ++t)
            y[std::size_t(t)] = (t / 90 + v) % 22;
        set.labels.push_back(y);
        (void)writeNpy(dir.filePath(QStringLiteral("x%1.npy").arg(v)), set.features.back());
        FloatMatrix ym(1, frames);
        for (int t = 0; t < frames; ++t)
            ym.set(0, t, float(y[std::size_t(t)]));
        (void)writeNpy(dir.filePath(QStringLiteral("y%1.npy").arg(v)), ym);
    }
    const FloatMatrix infer = features(192, 10000, rng);
    (void)writeNpy(dir.filePath(QStringLiteral("infer.npy")), infer);
    QFile meta(dir.filePath(QStringLiteral("meta.json")));
    meta.open(QIODevice::WriteOnly);
    meta.write(QJsonDocument(QJsonObject{{QStringLiteral("videos"), videos}, {QStringLiteral("dim"), 192}, {QStringLiteral("classes"), 22}}).toJson());
    meta.close();

    std::printf("machine: %d threads of %s; data: %d videos x %d frames, 192-d, 22 classes; MS-TCN++ 4x14x64\n",
                threads, qPrintable(cpuModel()), videos, frames);
    const double xtasTrain = trainFramesPerSecond(set, 1, dir.filePath(QStringLiteral("b1")), epochs);
    const double xtasTrainBatched = trainFramesPerSecond(set, 4, dir.filePath(QStringLiteral("b4")), epochs);
    const double xtasTrainFast = trainFramesPerSecond(set, 1, dir.filePath(QStringLiteral("fast")), epochs, QStringLiteral("fast"));
    auto model = Segmenter::load(dir.filePath(QStringLiteral("b1")));
    const auto inferMs = [&] {
        (void)model->logits(infer);
        double best = 1e30;
        for (int r = 0; r < 5; ++r) {
            QElapsedTimer t;
            t.start();
            (void)model->logits(infer);
            best = std::min(best, t.nsecsElapsed() / 1e6);
        }
        return best;
    };
    const double xtasInfer = inferMs();
    // The same with torch's conv1d in every layer (everything else as above).
    probe::setReferenceConvolutions(true);
    const double convTrain = trainFramesPerSecond(set, 1, dir.filePath(QStringLiteral("conv")), epochs);
    const double convTrainFast = trainFramesPerSecond(set, 1, dir.filePath(QStringLiteral("convfast")), epochs, QStringLiteral("fast"));
    const double convInfer = inferMs();
    probe::setReferenceConvolutions(false);
    // The same with the layers' x + dropout(f) as torch's separate operations (the same bits).
    probe::setReferenceDropout(true);
    const double unfusedTrain = trainFramesPerSecond(set, 1, dir.filePath(QStringLiteral("unfused")), epochs);
    const double unfusedTrainFast = trainFramesPerSecond(set, 1, dir.filePath(QStringLiteral("unfusedfast")), epochs, QStringLiteral("fast"));
    probe::setReferenceDropout(false);

    QProcess py;
    py.start(QStringLiteral("/usr/bin/python3"), {QStringLiteral(XTAS_BENCH_DIR "/mstcn_pytorch.py"), dir.path(),
                                                  QString::number(threads), QString::number(epochs)});
    py.waitForFinished(-1);
    const QJsonObject ref = QJsonDocument::fromJson(py.readAllStandardOutput().trimmed().split('\n').last()).object();
    if (py.exitCode() != 0 || ref.isEmpty()) {
        std::printf("PyTorch reference did not run (needs /usr/bin/python3 with python3-torch): %s\n", py.readAllStandardError().constData());
        std::printf("xtas: train %.0f frames/s (batch 4: %.0f), inference %.1f ms per 10k frames\n", xtasTrain, xtasTrainBatched, xtasInfer);
        return 1;
    }
    const double refTrain = ref.value(QStringLiteral("train_frames_per_s")).toDouble();
    const double refInfer = ref.value(QStringLiteral("infer_ms_per_10k")).toDouble();
    std::printf("| | xtas (LibTorch %s) | PyTorch %s eager | ratio |\n|---|---|---|---|\n", "1.13.1",
                qPrintable(ref.value(QStringLiteral("torch")).toString()));
    std::printf("| training, batch 1 (frames/s) | %.0f | %.0f | %.2fx |\n", xtasTrain, refTrain, xtasTrain / refTrain);
    std::printf("| training, batch 4 masked (frames/s) | %.0f | - | %.2fx |\n", xtasTrainBatched, xtasTrainBatched / refTrain);
    std::printf("| training, batch 1, --dropout-masks fast (frames/s) | %.0f | - | %.2fx |\n", xtasTrainFast, xtasTrainFast / refTrain);
    std::printf("| inference (ms per 10k frames) | %.1f | %.1f | %.2fx faster |\n", xtasInfer, refInfer, refInfer / xtasInfer);
    std::printf("| training, batch 1, torch conv1d (frames/s) | %.0f | - | %.2fx |\n", convTrain, convTrain / refTrain);
    std::printf("| training, batch 1, fast masks, torch conv1d (frames/s) | %.0f | - | %.2fx |\n", convTrainFast, convTrainFast / refTrain);
    std::printf("| inference, torch conv1d (ms per 10k frames) | %.1f | %.1f | %.2fx faster |\n", convInfer, refInfer, refInfer / convInfer);
    std::printf("| training, batch 1, dropout unfused (frames/s) | %.0f | - | %.2fx |\n", unfusedTrain, unfusedTrain / refTrain);
    std::printf("| training, batch 1, fast masks, dropout unfused (frames/s) | %.0f | - | %.2fx |\n", unfusedTrainFast, unfusedTrainFast / refTrain);
    return 0;
}
