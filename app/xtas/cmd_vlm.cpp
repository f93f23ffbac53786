#include "cliutil.h"
#include "commands.h"

#include "common/atomicfile.h"
#include "data/dataset.h"
#include "data/finitecheck.h"
#include "data/labelfile.h"
#include "ml/modelbundle.h"
#include "review/predictionsinfo.h"
#include "uncertainty/conformal.h"
#include "uncertainty/temperaturescaling.h"
#include "vlm/vlmcorrection.h"

#include <QDir>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>

#include <cmath>

namespace xtas::cli {

namespace {

bool sameFolder(const QString &a, const QString &b)
{
    const auto canonical = [](const QString &p) {
        const QString c = QFileInfo(p).canonicalFilePath();
        return c.isEmpty() ? QDir::cleanPath(QFileInfo(p).absoluteFilePath()) : c;
    };
    return canonical(a) == canonical(b);
}

// The temperature a stream's logits are read with: the one its predictions.json record gives
// (review/predictionsinfo.h: the model that wrote them knew how; the workbench writes calibrated
// log-probabilities with temperature 1), else --model's, else 1. Read after the logits: a writer
// forgets a stream's record before replacing its files and records it after. Warns when --model,
// whose thresholds make the sets, is not what predicted the stream, or was calibrated again since.
double temperatureFor(const QString &predDir, const QString &stream, const QString &modelFolder, double modelTemperature)
{
    const QString file = QDir(predDir).filePath(QStringLiteral("predictions.json"));
    const QJsonObject record = predictionRecord(predDir, stream);
    if (record.isEmpty())
        return modelFolder.isEmpty() ? 1.0 : modelTemperature;
    const QJsonValue value = record.value(QStringLiteral("temperature"));
    const double t = value.toDouble(-1);
    if (!value.isUndefined() && !(t > 0 && std::isfinite(t))) {
        err() << QStringLiteral("xtas vlm: warning: %1: stream %2 has temperature %3; its logits are read with 1\n")
                     .arg(file, stream, value.toVariant().toString());
        return 1.0;
    }
    const double temperature = value.isUndefined() ? 1.0 : t;
    const QString by = record.value(QStringLiteral("bundle")).toString();
    if (!modelFolder.isEmpty()) {
        if (!by.isEmpty() && !sameFolder(by, modelFolder))
            err() << QStringLiteral("xtas vlm: warning: %1 was predicted by %2, not by --model %3; its sets use --model's thresholds\n")
                         .arg(stream, by, modelFolder);
        else if (record.value(QStringLiteral("written_by")).toString() == QLatin1String("xtas predict") && std::abs(temperature - modelTemperature) > 1e-9)
            err() << QStringLiteral("xtas vlm: warning: %1 was predicted at temperature %2, --model is calibrated at %3 now; its sets use "
                                    "the thresholds of --model's calibration\n")
                         .arg(stream)
                         .arg(temperature)
                         .arg(modelTemperature);
    }
    return temperature;
}

} // namespace

int runVlm(const QStringList &args)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Asks a vision-language model about the uncertain segments of predictions (mean confidence < 0.5 or shorter\n"
        "than 30 frames): short ones (< 20 frames) choose between the neighbouring actions or KEEP, longer ones are\n"
        "classified over all class names without the model's label. Writes DIR/suggestions.json and DIR/<stream>.txt\n"
        "(corrected labels). --endpoint is any OpenAI-compatible server (API key from XTAS_VLM_API_KEY), or\n"
        "simulate:accuracy=0.6 for an offline SIMULATION that answers from the ground truth."));
    parser.addHelpOption();
    const QList<QCommandLineOption> options{
        {QStringLiteral("data"), QStringLiteral("Dataset folder (videos, labels)."), QStringLiteral("DS")},
        {QStringLiteral("pred"), QStringLiteral("Prediction folder of xtas predict (<stream>.txt, .logits.npy)."), QStringLiteral("DIR")},
        {QStringLiteral("model"), QStringLiteral("Bundle with the temperature and conformal thresholds (xtas calibrate); without it each\n"
                                                 "stream's logits are read with the temperature its predictions.json record gives."), QStringLiteral("BUNDLE")},
        {QStringLiteral("split"), QStringLiteral("Split whose streams to correct."), QStringLiteral("S")},
        {QStringLiteral("endpoint"), QStringLiteral("http(s)://host:port/v1, or simulate:accuracy=A[,seed=N]."), QStringLiteral("URL")},
        {QStringLiteral("vlm-model"), QStringLiteral("Model name the server knows (e.g. Qwen/Qwen2-VL-7B-Instruct)."), QStringLiteral("NAME")},
        {QStringLiteral("frames"), QStringLiteral("Frames per question (8)."), QStringLiteral("N")},
        {QStringLiteral("accept"), QStringLiteral("edit-safe (default; needs ground truth), set-safe or none."), QStringLiteral("RULE")},
        {QStringLiteral("min-confidence"), QStringLiteral("Flag segments below this mean confidence (0.5)."), QStringLiteral("X")},
        {QStringLiteral("min-length"), QStringLiteral("Flag segments shorter than this (30 frames)."), QStringLiteral("N")},
        {QStringLiteral("concurrency"), QStringLiteral("Requests at a time (4)."), QStringLiteral("N")},
        {QStringLiteral("timeout"), QStringLiteral("Seconds to wait for an answer (120)."), QStringLiteral("S")},
        {QStringLiteral("retries"), QStringLiteral("Further attempts after a failed request, with doubling back-off (3)."), QStringLiteral("N")},
        {QStringLiteral("max-tokens"), QStringLiteral("Answer token cap (64)."), QStringLiteral("N")},
        {QStringLiteral("cache"), QStringLiteral("Answer cache folder (default DIR/cache)."), QStringLiteral("DIR")},
        {QStringLiteral("out"), QStringLiteral("Output folder."), QStringLiteral("DIR")},
        {QStringLiteral("json"), QStringLiteral("Print suggestions.json.")},
    };
    parser.addOptions(options);
    if (auto code = parseArguments(parser, args, QStringLiteral("vlm")))
        return *code;
    if (auto code = requireOptions(parser, QStringLiteral("vlm"), {QStringLiteral("data"), QStringLiteral("pred"), QStringLiteral("split"),
                                                                   QStringLiteral("endpoint"), QStringLiteral("out")}))
        return *code;
    CorrectionOptions correction;
    if (parser.isSet(QStringLiteral("accept")) && !parseAcceptRule(parser.value(QStringLiteral("accept")), &correction.rule))
        return usageError(parser, QStringLiteral("vlm"), QStringLiteral("--accept: expected edit-safe, set-safe or none"));
    VlmOptions vlm;
    vlm.model = parser.value(QStringLiteral("vlm-model"));
    int timeout = 120;
    if (!intOption(parser, QStringLiteral("frames"), 1, 64, &correction.frames) ||
        !doubleOption(parser, QStringLiteral("min-confidence"), 0, 1, &correction.flag.minConfidence) ||
        !intOption(parser, QStringLiteral("min-length"), 0, 1000000, &correction.flag.minLength) ||
        !intOption(parser, QStringLiteral("concurrency"), 1, 256, &vlm.concurrency) ||
        !intOption(parser, QStringLiteral("timeout"), 1, 3600, &timeout) ||
        !intOption(parser, QStringLiteral("retries"), 0, 10, &vlm.retries) ||
        !intOption(parser, QStringLiteral("max-tokens"), 1, 4096, &vlm.maxTokens))
        return 2;
    vlm.timeoutMs = timeout * 1000;
    const QDir outDir(parser.value(QStringLiteral("out")));
    vlm.cacheDir = parser.isSet(QStringLiteral("cache")) ? parser.value(QStringLiteral("cache")) : outDir.filePath(QStringLiteral("cache"));

    auto ds = Dataset::open(parser.value(QStringLiteral("data")));
    if (!ds) {
        err() << "xtas vlm: " << ds.error() << "\n";
        return 1;
    }
    vlm.cancel = &interruptFlag(); // Ctrl-C / SIGTERM abort the open requests at once
    auto backend = makeVlmBackend(parser.value(QStringLiteral("endpoint")), vlm, ds->vocabulary);
    if (!backend)
        return usageError(parser, QStringLiteral("vlm"), backend.error());
    // Temperature and conformal thresholds from the bundle, when given.
    double temperature = 1.0;
    std::optional<ConformalThresholds> thresholds;
    QString modelFolder;
    if (parser.isSet(QStringLiteral("model"))) {
        auto bundle = ModelBundle::read(parser.value(QStringLiteral("model")));
        if (!bundle) {
            err() << "xtas vlm: " << bundle.error() << "\n";
            return 1;
        }
        modelFolder = bundle->folder;
        temperature = bundle->calibration.value(QStringLiteral("temperature")).toDouble(1.0);
        if (bundle->calibration.contains(QStringLiteral("conformal"))) {
            auto t = ConformalThresholds::fromJson(bundle->calibration.value(QStringLiteral("conformal")).toObject(), ds->vocabulary.size(), bundle->jsonPath());
            if (!t) {
                err() << "xtas vlm: " << t.error() << "\n";
                return 1;
            }
            thresholds = *t;
        }
    }
    if (correction.rule == AcceptRule::SetSafe && !thresholds)
        return usageError(parser, QStringLiteral("vlm"), QStringLiteral("--accept set-safe needs --model with conformal thresholds (xtas calibrate)"));

    const std::vector<StreamRef> refs = ds->streamsInSplit(parser.value(QStringLiteral("split")));
    if (refs.empty()) {
        err() << "xtas vlm: the split \"" << parser.value(QStringLiteral("split")) << "\" has no streams\n";
        return 1;
    }
    const QDir pred(parser.value(QStringLiteral("pred")));
    if (const QString broken = PredictionRecords::read(pred.path()).error(); !broken.isEmpty())
        err() << "xtas vlm: warning: " << broken << "; its streams' logits are read with "
              << (modelFolder.isEmpty() ? QStringLiteral("temperature 1") : QStringLiteral("--model's temperature")) << "\n";
    err() << "xtas vlm: " << (*backend)->describe() << ", rule " << acceptRuleName(correction.rule) << ", " << refs.size() << " streams\n";
    err().flush();
    installInterruptHandler();
    QJsonArray streams;
    int totalQueries = 0, totalAccepted = 0;
    double latency = 0;
    int answered = 0, failed = 0;
    QString firstFailure;
    for (const StreamRef &ref : refs) {
        if (interruptFlag().load())
            return 130;
        const StreamInfo &info = ds->stream(ref);
        StreamForCorrection s;
        s.name = info.name;
        auto labels = readLabelFile(pred.filePath(info.name + QStringLiteral(".txt")), ds->vocabulary);
        if (!labels) {
            err() << "xtas vlm: " << labels.error() << "\n";
            return 1;
        }
        s.prediction = *labels;
        std::optional<double> streamTemperature;
        const QString logitsPath = pred.filePath(info.name + QStringLiteral(".logits.npy"));
        if (QFileInfo::exists(logitsPath)) {
            auto logits = readFiniteMatrix(logitsPath, QStringLiteral("logits"), QStringLiteral("class"));
            if (!logits || logits->cols() != int(s.prediction.size()) || logits->rows() != ds->vocabulary.size()) {
                err() << "xtas vlm: " << (logits ? QStringLiteral("%1: not %2 x %3 logits").arg(logitsPath).arg(ds->vocabulary.size()).arg(s.prediction.size()) : logits.error()) << "\n";
                return 1;
            }
            streamTemperature = temperatureFor(pred.path(), info.name, modelFolder, temperature);
            const FloatMatrix probs = softmaxColumns(*logits, *streamTemperature);
            s.confidence = frameConfidence(probs);
            if (thresholds)
                s.sets = predictionSets(probs, *thresholds, ConformalMethod::Global);
        }
        if (!info.labels.isEmpty()) {
            auto truth = ds->loadLabels(ref);
            if (truth && truth->size() == s.prediction.size())
                s.truth = *truth;
        }
        s.video = ds->absolutePath(info.video);
        auto result = correctStream(s, ds->vocabulary, **backend, correction);
        if (interruptFlag().load())
            return 130; // the stream's answers are incomplete: write nothing for it
        if (!result) {
            err() << "xtas vlm: " << result.error() << "\n";
            return 1;
        }
        if (auto ok = writeLabelFile(outDir.filePath(info.name + QStringLiteral(".txt")), result->corrected, ds->vocabulary); !ok) {
            err() << "xtas vlm: " << ok.error() << "\n";
            return 1;
        }
        QJsonObject j = result->toJson(ds->vocabulary);
        if (streamTemperature)
            j.insert(QStringLiteral("temperature"), *streamTemperature);
        streams.append(j);
        totalQueries += result->queries;
        totalAccepted += j.value(QStringLiteral("accepted")).toInt();
        for (const SuggestionRecord &r : result->suggestions) {
            if (r.failed && ++failed == 1)
                firstFailure = QStringLiteral("%1, frames %2-%3: %4").arg(info.name).arg(r.suggestion.segment.start).arg(r.suggestion.segment.end - 1).arg(r.answer);
            if (!r.failed && r.seconds > 0) {
                latency += r.seconds;
                ++answered;
            }
        }
        err() << QStringLiteral("%1: %2 flagged, %3 accepted%4\n").arg(info.name).arg(result->suggestions.size()).arg(j.value(QStringLiteral("accepted")).toInt())
                     .arg(result->editBefore ? QStringLiteral(", Edit %1 -> %2").arg(*result->editBefore, 0, 'f', 2).arg(*result->editAfter, 0, 'f', 2) : QString());
        err().flush();
    }
    const bool simulated = !(*backend)->needsImages();
    QJsonObject report{{QStringLiteral("backend"), (*backend)->describe()},
                       {QStringLiteral("simulated"), simulated},
                       {QStringLiteral("rule"), acceptRuleName(correction.rule)},
                       {QStringLiteral("streams"), streams}};
    if (!modelFolder.isEmpty())
        report.insert(QStringLiteral("temperature"), temperature); // else per stream
    if (auto ok = writeFileAtomically(outDir.filePath(QStringLiteral("suggestions.json")), QJsonDocument(report).toJson()); !ok) {
        err() << "xtas vlm: " << ok.error() << "\n";
        return 1;
    }
    err() << QStringLiteral("%1 streams, %2 questions (%3 per stream), %4 accepted; %5%6\n")
                 .arg(refs.size()).arg(totalQueries).arg(double(totalQueries) / double(refs.size()), 0, 'f', 1).arg(totalAccepted)
                 .arg(answered > 0 ? QStringLiteral("mean answer latency %1 s").arg(latency / answered, 0, 'f', 2) : QStringLiteral("no network answers"))
                 .arg(simulated ? QStringLiteral(" (SIMULATED VLM)") : QString());
    if (failed > 0)
        err() << QStringLiteral("%1 of %2 questions got no answer (the first: %3)\n").arg(failed).arg(totalQueries).arg(firstFailure);
    if (parser.isSet(QStringLiteral("json")))
        out() << QString::fromUtf8(QJsonDocument(report).toJson());
    out().flush();
    if (totalQueries > 0 && failed == totalQueries) {
        err() << "xtas vlm: no question was answered, so nothing was corrected; the labels written are the prediction's\n";
        return 1;
    }
    return 0;
}

} // namespace xtas::cli
