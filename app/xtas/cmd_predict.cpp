#include "cliutil.h"
#include "commands.h"

#include "data/dataset.h"
#include "data/labelfile.h"
#include "ml/segmenter.h"
#include "ml/splitinference.h"
#include "ml/trainer.h"
#include "review/predictionsinfo.h"
#include "uncertainty/calibratedframes.h"
#include "uncertainty/conformal.h"
#include "uncertainty/temperaturescaling.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>

namespace xtas::cli {

namespace {

struct Loaded {
    Segmenter model;
    Dataset dataset;
    SplitLogits split;
};

// The model, the dataset and the model's logits on the split (with labels when `needLabels`);
// prints the error and returns nothing on failure.
std::optional<Loaded> load(const QCommandLineParser &parser, const QString &command, bool needLabels)
{
    setTorchThreads(parser.value(QStringLiteral("threads")).toInt());
    installInterruptHandler(); // Ctrl-C / SIGTERM: stop between streams, exit 130
    auto model = Segmenter::load(parser.value(QStringLiteral("model")));
    auto ds = model ? Dataset::open(parser.value(QStringLiteral("data"))) : Expected<Dataset>(Error{model.error()});
    auto split = ds ? splitLogits(*model, *ds, parser.value(QStringLiteral("split")), needLabels, &interruptFlag()) : Expected<SplitLogits>(Error{ds.error()});
    if (!split) {
        err() << "xtas " << command << ": " << split.error() << "\n";
        return std::nullopt;
    }
    return Loaded{std::move(*model), std::move(*ds), std::move(*split)};
}

void addModelOptions(QCommandLineParser &parser)
{
    parser.addHelpOption();
    parser.addOption({QStringLiteral("model"), QStringLiteral("Model bundle folder."), QStringLiteral("BUNDLE")});
    parser.addOption({QStringLiteral("data"), QStringLiteral("Dataset folder."), QStringLiteral("DS")});
    parser.addOption({QStringLiteral("split"), QStringLiteral("Split to run on (e.g. robot_test)."), QStringLiteral("S")});
    parser.addOption({QStringLiteral("threads"), QStringLiteral("Torch threads (all cores)."), QStringLiteral("N")});
    parser.addOption(deviceOption());
}

} // namespace

int runPredict(const QStringList &args)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Runs a model bundle on every stream of a split and writes, per stream, <stream>.logits.npy (float32, C x T,\n"
        "last stage) and <stream>.txt (the predicted labels, one per line). A bundle calibrated by `xtas calibrate`\n"
        "also gives <stream>.confidence.npy (float32, 1 x T: the largest temperature-scaled probability),\n"
        "<stream>.sets.npy (uint8, C x T: conformal set membership) and <stream>.setsize.npy (float32, 1 x T)."));
    addModelOptions(parser);
    parser.addOption({QStringLiteral("out"), QStringLiteral("Prediction folder to write."), QStringLiteral("DIR")});
    parser.addOption({QStringLiteral("sets"), QStringLiteral("Conformal method of the sets: global (default) or classwise."), QStringLiteral("M")});
    if (auto code = parseArguments(parser, args, QStringLiteral("predict")))
        return *code;
    if (auto code = requireOptions(parser, QStringLiteral("predict"), {QStringLiteral("model"), QStringLiteral("data"), QStringLiteral("split"), QStringLiteral("out")}))
        return *code;
    if (auto code = applyDevice(parser, QStringLiteral("predict")))
        return *code;
    auto loaded = load(parser, QStringLiteral("predict"), false);
    if (!loaded)
        return interruptFlag().load() ? 130 : 1;
    const QDir outDir(parser.value(QStringLiteral("out")));
    const QString setsMethod = parser.value(QStringLiteral("sets")).isEmpty() ? QStringLiteral("global") : parser.value(QStringLiteral("sets"));
    if (setsMethod != QLatin1String("global") && setsMethod != QLatin1String("classwise"))
        return usageError(parser, QStringLiteral("predict"), QStringLiteral("--sets: expected global or classwise"));
    // Calibration stored by `xtas calibrate`, if any.
    const QJsonObject calibration = loaded->model.bundle().calibration;
    std::optional<ConformalThresholds> thresholds;
    const double temperature = calibration.value(QStringLiteral("temperature")).toDouble(1.0);
    if (calibration.contains(QStringLiteral("conformal"))) {
        auto t = ConformalThresholds::fromJson(calibration.value(QStringLiteral("conformal")).toObject(), loaded->dataset.vocabulary.size(),
                                               loaded->model.bundle().jsonPath());
        if (!t) {
            err() << "xtas predict: " << t.error() << "\n";
            return 1;
        }
        thresholds = *t;
    }
    const SplitLogits &split = loaded->split;
    // How each stream's files were made (review/predictionsinfo.h), recorded once they are written:
    // the temperature lets readers form the calibrated probabilities.
    const QJsonObject record{{QStringLiteral("bundle"), loaded->model.bundle().folder},
                             {QStringLiteral("causal"), loaded->model.isCausal()},
                             {QStringLiteral("temperature"), temperature},
                             {QStringLiteral("sets"), thresholds ? setsMethod : QString()},
                             {QStringLiteral("split"), parser.value(QStringLiteral("split"))},
                             {QStringLiteral("written_by"), QStringLiteral("xtas predict")}};
    if (!QDir().mkpath(outDir.path())) {
        err() << "xtas predict: " << outDir.path() << ": cannot create the folder\n";
        return 1;
    }
    // predictions.json is rewritten twice per batch of streams, not twice per stream (at thousands
    // of streams each rewrite parses and writes thousands of records): a batch's records are
    // forgotten, its files written, then its records written. A run killed outright leaves at
    // most one batch unrecorded (read with temperature 1 until predicted again); Ctrl-C and a
    // failed write record the streams that were written whole.
    constexpr int kBatch = 64;
    const int n = int(split.streams.size());
    for (int first = 0; first < n; first += kBatch) {
        const QStringList batch = split.streams.mid(first, kBatch);
        if (auto ok = forgetPredictions(outDir.path(), batch); !ok) { // an earlier model's records must not pass for these files
            err() << "xtas predict: " << ok.error() << "\n";
            return 1;
        }
        QStringList written;
        const auto recordWritten = [&] { return written.isEmpty() ? Expected<void>() : recordPredictions(outDir.path(), written, record); };
        for (int i = first; i < first + int(batch.size()); ++i) {
            if (interruptFlag().load()) {
                if (auto ok = recordWritten(); !ok)
                    err() << "xtas predict: " << ok.error() << "\n";
                return 130; // what was written is whole and recorded; the rest is not there
            }
            const QString &name = split.streams[i];
            const FloatMatrix *logits = &split.data.logits[std::size_t(i)];
            Expected<void> ok = writeNpy(outDir.filePath(name + QStringLiteral(".logits.npy")), *logits);
            if (ok)
                ok = writeLabelFile(outDir.filePath(name + QStringLiteral(".txt")), Segmenter::argmax(*logits), loaded->dataset.vocabulary);
            if (ok && thresholds) {
                const CalibratedFrames frames = calibrateFrames(*logits, temperature, thresholds,
                                                                setsMethod == QLatin1String("global") ? ConformalMethod::Global : ConformalMethod::Classwise);
                FloatMatrix confidence(1, logits->cols()), size(1, logits->cols());
                for (int t = 0; t < logits->cols(); ++t) {
                    confidence.set(0, t, frames.confidence[std::size_t(t)]);
                    size.set(0, t, frames.setSize[std::size_t(t)]);
                }
                ok = writeNpy(outDir.filePath(name + QStringLiteral(".confidence.npy")), confidence);
                if (ok)
                    ok = writeNpy(outDir.filePath(name + QStringLiteral(".sets.npy")), *frames.sets);
                if (ok)
                    ok = writeNpy(outDir.filePath(name + QStringLiteral(".setsize.npy")), size);
            } else if (ok) {
                // An uncalibrated model has no sets: an earlier run's must not pass for this one's.
                for (const char *suffix : {".confidence.npy", ".sets.npy", ".setsize.npy"})
                    if (const QString stale = outDir.filePath(name + QLatin1String(suffix)); QFileInfo::exists(stale) && !QFile::remove(stale))
                        ok = makeError(QStringLiteral("%1: cannot remove the earlier run's file").arg(stale));
            }
            if (!ok) {
                err() << "xtas predict: " << ok.error() << "\n";
                if (auto recorded = recordWritten(); !recorded)
                    err() << "xtas predict: " << recorded.error() << "\n";
                return 1;
            }
            written << name;
            err() << QStringLiteral("[%1/%2] %3 (%4 frames)\n").arg(i + 1).arg(n).arg(name).arg(logits->cols());
            err().flush();
        }
        if (auto ok = recordWritten(); !ok) {
            err() << "xtas predict: " << ok.error() << "\n";
            return 1;
        }
    }
    out().flush();
    return 0;
}

int runEval(const QStringList &args)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Runs a model bundle on a split and scores it against the ground truth with the MS-TCN metrics\n"
        "(background: the dataset's background labels)."));
    addModelOptions(parser);
    parser.addOption({QStringLiteral("json"), QStringLiteral("Print one JSON object.")});
    if (auto code = parseArguments(parser, args, QStringLiteral("eval")))
        return *code;
    if (auto code = requireOptions(parser, QStringLiteral("eval"), {QStringLiteral("model"), QStringLiteral("data"), QStringLiteral("split")}))
        return *code;
    if (auto code = applyDevice(parser, QStringLiteral("eval")))
        return *code;
    auto loaded = load(parser, QStringLiteral("eval"), true);
    if (!loaded)
        return interruptFlag().load() ? 130 : 1;
    const SegmentationScores s = scoreLogits(loaded->split, loaded->dataset.vocabulary);
    if (parser.isSet(QStringLiteral("json"))) {
        out() << QString::fromUtf8(QJsonDocument(s.toJson()).toJson(QJsonDocument::Compact)) << "\n";
    } else {
        out() << QStringLiteral("%1 on %2 (%3 videos, %4 frames): Acc %5  Edit %6  F1@10 %7  F1@25 %8  F1@50 %9\n")
                     .arg(loaded->model.bundle().folder, parser.value(QStringLiteral("split"))).arg(s.videos).arg(s.frames)
                     .arg(s.accuracy, 0, 'f', 2).arg(s.edit, 0, 'f', 2).arg(s.f1[0], 0, 'f', 2).arg(s.f1[1], 0, 'f', 2).arg(s.f1[2], 0, 'f', 2);
    }
    out().flush();
    return 0;
}

} // namespace xtas::cli
