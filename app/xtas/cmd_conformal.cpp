#include "cliutil.h"
#include "commands.h"

#include "common/atomicfile.h"
#include "uncertainty/conformalstudy.h"
#include "uncertainty/predictionfolder.h"

#include <QDir>
#include <QJsonArray>
#include <QJsonDocument>

namespace xtas::cli {

namespace {

// --alpha A or --levels 0.80,0.85,... (target levels) into miscoverage levels.
std::optional<std::vector<Alpha>> parseLevels(const QCommandLineParser &parser)
{
    std::vector<Alpha> levels;
    if (parser.isSet(QStringLiteral("alpha"))) {
        auto a = Alpha::parse(parser.value(QStringLiteral("alpha")));
        if (!a) {
            err() << "--alpha: " << a.error() << "\n";
            return std::nullopt;
        }
        levels.push_back(*a);
        return levels;
    }
    for (const QString &l : parser.value(QStringLiteral("levels")).split(QLatin1Char(','), Qt::SkipEmptyParts)) {
        auto target = Alpha::parse(l); // a target such as 0.93 has the same decimal form
        if (!target) {
            err() << "--levels: " << target.error() << "\n";
            return std::nullopt;
        }
        levels.push_back({target->den - target->num, target->den});
    }
    return levels;
}

} // namespace

int runConformal(const QStringList &args)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Conformal prediction sets from prediction folders (<stream>.logits.npy, float32 C x T): the temperature is\n"
        "fitted on --val (or given), thresholds computed on --cal only, coverage and set size measured on --test.\n"
        "Methods: global (split conformal) and classwise (regularised class-conditional). Frames of one video are not\n"
        "exchangeable: the guarantee is marginal over videos like the calibration ones; the per-video spread is reported."));
    parser.addHelpOption();
    const QList<QCommandLineOption> options{
        {QStringLiteral("cal"), QStringLiteral("Calibration prediction folder."), QStringLiteral("DIR")},
        {QStringLiteral("test"), QStringLiteral("Test prediction folder."), QStringLiteral("DIR")},
        {QStringLiteral("val"), QStringLiteral("Validation prediction folder (fits the temperature)."), QStringLiteral("DIR")},
        {QStringLiteral("temperature"), QStringLiteral("Use this temperature instead of fitting one."), QStringLiteral("T")},
        {QStringLiteral("gt"), QStringLiteral("Ground-truth folder."), QStringLiteral("DIR")},
        {QStringLiteral("mapping"), QStringLiteral("mapping.txt."), QStringLiteral("FILE")},
        {QStringLiteral("alpha"), QStringLiteral("Miscoverage level, e.g. 0.07."), QStringLiteral("A")},
        {QStringLiteral("levels"), QStringLiteral("Target levels, e.g. 0.80,0.85,0.90,0.93,0.95,0.97,0.99."), QStringLiteral("LIST")},
        {QStringLiteral("method"), QStringLiteral("global, classwise or both (default both)."), QStringLiteral("M")},
        {QStringLiteral("score"), QStringLiteral("lac (1 - p(y), default), aps or raps."), QStringLiteral("S")},
        {QStringLiteral("json"), QStringLiteral("Print JSON.")},
        {QStringLiteral("out"), QStringLiteral("Write conformal.csv, conformal.json and coverage/set_size plots (PNG, SVG)."), QStringLiteral("DIR")},
    };
    parser.addOptions(options);
    if (auto code = parseArguments(parser, args, QStringLiteral("conformal")))
        return *code;
    if (auto code = requireOptions(parser, QStringLiteral("conformal"), {QStringLiteral("cal"), QStringLiteral("test"), QStringLiteral("gt"), QStringLiteral("mapping")}))
        return *code;
    if (parser.isSet(QStringLiteral("val")) == parser.isSet(QStringLiteral("temperature")))
        return usageError(parser, QStringLiteral("conformal"), QStringLiteral("give exactly one of --val DIR and --temperature T"));
    if (parser.isSet(QStringLiteral("alpha")) == parser.isSet(QStringLiteral("levels")))
        return usageError(parser, QStringLiteral("conformal"), QStringLiteral("give exactly one of --alpha A and --levels LIST"));
    ConformalStudyOptions study;
    const QString method = parser.value(QStringLiteral("method")).isEmpty() ? QStringLiteral("both") : parser.value(QStringLiteral("method"));
    if (method != QLatin1String("both") && method != QLatin1String("global") && method != QLatin1String("classwise"))
        return usageError(parser, QStringLiteral("conformal"), QStringLiteral("--method: expected global, classwise or both"));
    study.global = method != QLatin1String("classwise");
    study.classwise = method != QLatin1String("global");
    if (parser.isSet(QStringLiteral("score")) && !parseScoreKind(parser.value(QStringLiteral("score")), &study.score.kind))
        return usageError(parser, QStringLiteral("conformal"), QStringLiteral("--score: expected lac, aps or raps"));
    auto levels = parseLevels(parser);
    if (!levels || levels->empty())
        return 2;
    study.levels = *levels;

    auto vocab = Vocabulary::readMapping(parser.value(QStringLiteral("mapping")));
    if (!vocab) {
        err() << "xtas conformal: " << vocab.error() << "\n";
        return 1;
    }
    const QString gt = parser.value(QStringLiteral("gt"));
    auto cal = loadPredictionFolder(parser.value(QStringLiteral("cal")), gt, *vocab);
    auto test = cal ? loadPredictionFolder(parser.value(QStringLiteral("test")), gt, *vocab) : Expected<PredictionSet>(Error{cal.error()});
    if (!cal || !test) {
        err() << "xtas conformal: " << (cal ? test.error() : cal.error()) << "\n";
        return 1;
    }
    std::optional<TemperatureFit> fit;
    if (parser.isSet(QStringLiteral("temperature"))) {
        if (!doubleOption(parser, QStringLiteral("temperature"), 1e-3, 1e3, &study.temperature))
            return 2;
    } else {
        auto val = loadPredictionFolder(parser.value(QStringLiteral("val")), gt, *vocab);
        if (!val) {
            err() << "xtas conformal: " << val.error() << "\n";
            return 1;
        }
        fit = fitTemperature(val->data);
        study.temperature = fit->temperature;
        err() << QStringLiteral("temperature %1 fitted on %2 frames: NLL %3 -> %4, ECE %5 -> %6\n")
                     .arg(fit->temperature, 0, 'f', 4).arg(fit->frames).arg(fit->nllBefore, 0, 'f', 4).arg(fit->nllAfter, 0, 'f', 4)
                     .arg(fit->eceBefore, 0, 'f', 4).arg(fit->eceAfter, 0, 'f', 4);
    }
    const std::vector<ConformalLevelResult> results = runConformalStudy(cal->data, test->data, study);
    QJsonArray levelsJson;
    for (const ConformalLevelResult &r : results)
        levelsJson.append(conformalLevelJson(r, study));
    QJsonObject report = results.size() == 1 ? levelsJson.first().toObject()
                                             : QJsonObject{{QStringLiteral("temperature"), study.temperature}, {QStringLiteral("levels"), levelsJson}};
    if (fit)
        report.insert(QStringLiteral("temperature_fit"), QJsonObject{{QStringLiteral("nll_before"), fit->nllBefore}, {QStringLiteral("nll_after"), fit->nllAfter},
                                                                    {QStringLiteral("ece_before"), fit->eceBefore}, {QStringLiteral("ece_after"), fit->eceAfter},
                                                                    {QStringLiteral("frames"), double(fit->frames)}});
    if (parser.isSet(QStringLiteral("out"))) {
        const QDir dir(parser.value(QStringLiteral("out")));
        Expected<void> ok = writeFileAtomically(dir.filePath(QStringLiteral("conformal.json")), QJsonDocument(report).toJson());
        if (ok)
            ok = writeFileAtomically(dir.filePath(QStringLiteral("conformal.csv")), conformalCsv(results, study).toUtf8());
        if (ok)
            ok = writeConformalPlots({{QString(), results}}, study, vocab->size(), dir.path(), QStringLiteral("Conformal prediction"));
        if (!ok) {
            err() << "xtas conformal: " << ok.error() << "\n";
            return 1;
        }
    }
    if (parser.isSet(QStringLiteral("json"))) {
        out() << QString::fromUtf8(QJsonDocument(report).toJson(QJsonDocument::Indented));
    } else {
        out() << QStringLiteral("temperature %1; %2 calibration frames, %3 test frames in %4 videos\n")
                     .arg(study.temperature, 0, 'f', 4).arg(results.front().thresholds.calibrationFrames)
                     .arg(results.front().global.frames + (study.global ? 0 : results.front().classwise.frames)).arg(test->streams.size());
        out() << QStringLiteral("%1 %2 %3 %4 %5 %6\n").arg(QStringLiteral("target"), 7).arg(QStringLiteral("method"), -10)
                     .arg(QStringLiteral("coverage"), 9).arg(QStringLiteral("set size"), 9).arg(QStringLiteral("empty"), 7).arg(QStringLiteral("videos min/med/max"));
        for (const ConformalLevelResult &r : results)
            for (const auto &[name, rep, enabled] : {std::tuple{QStringLiteral("global"), &r.global, study.global},
                                                     {QStringLiteral("classwise"), &r.classwise, study.classwise}})
                if (enabled)
                    out() << QStringLiteral("%1 %2 %3 %4 %5 %6/%7/%8\n").arg(1.0 - r.thresholds.alpha.value(), 7, 'f', 2).arg(name, -10)
                                 .arg(rep->coverage, 9, 'f', 4).arg(rep->meanSetSize, 9, 'f', 2).arg(rep->emptyRate, 7, 'f', 4)
                                 .arg(rep->videoMin, 0, 'f', 3).arg(rep->videoMedian, 0, 'f', 3).arg(rep->videoMax, 0, 'f', 3);
    }
    out().flush();
    return 0;
}

} // namespace xtas::cli
