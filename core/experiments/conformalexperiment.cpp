#include "experiments/conformalexperiment.h"

#include "common/atomicfile.h"
#include "ml/splitinference.h"
#include "uncertainty/conformalstudy.h"

#include <QDir>
#include <QJsonArray>
#include <QJsonDocument>

namespace xtas {

Expected<QString> runConformalExperiment(const ConformalExperimentOptions &options)
{
    auto ds = Dataset::open(options.dataset);
    if (!ds)
        return Error{ds.error()};
    ConformalStudyOptions study;
    study.score = options.score;
    for (int pct : kPaperTargetPercents)
        study.levels.push_back(Alpha::fromTargetPercent(pct));

    const std::pair<QString, QString> regimes[] = {{QStringLiteral("Robot-Only"), QStringLiteral("robot_only")},
                                                   {QStringLiteral("Human-to-Robot"), QStringLiteral("human_to_robot")}};
    std::vector<StudyCurves> curves;
    QJsonArray regimesJson;
    QString csv;
    QString md = QStringLiteral("# Conformal prediction on the robot test split\n\n"
                                "Dataset `%1`%2; models of seed %3 from `%4`; score %5; temperature fitted on robot_val, thresholds on "
                                "robot_cal only.\n\n")
                     .arg(ds->root, ds->metadata.value(QStringLiteral("synthetic")).toBool() ? QStringLiteral(" (**synthetic data**)") : QString())
                     .arg(options.seed).arg(options.transferDir, scoreKindName(options.score.kind));
    for (const auto &[label, key] : regimes) {
        const QString bundle = QDir(options.transferDir).filePath(QStringLiteral("bundles/%1_s%2").arg(key).arg(options.seed));
        auto model = Segmenter::load(bundle);
        if (!model)
            return makeError(QStringLiteral("%1 (run `xtas experiment transfer` into %2 first)").arg(model.error(), options.transferDir));
        auto val = splitLogits(*model, *ds, QStringLiteral("robot_val"));
        if (!val)
            return Error{val.error()};
        auto cal = splitLogits(*model, *ds, QStringLiteral("robot_cal"));
        if (!cal)
            return Error{cal.error()};
        auto test = splitLogits(*model, *ds, QStringLiteral("robot_test"));
        if (!test)
            return Error{test.error()};
        const TemperatureFit fit = fitTemperature(val->data);
        study.temperature = fit.temperature;
        std::vector<ConformalLevelResult> results = runConformalStudy(cal->data, test->data, study);
        md += QStringLiteral("## %1\n\nTemperature %2 (NLL %3 -> %4, ECE %5 -> %6).\n\n"
                             "| target | standard coverage | standard set size | class-cond. coverage | class-cond. set size | "
                             "class-cond. empty | per-video coverage (standard, min / median / max) |\n|---|---|---|---|---|---|---|\n")
                  .arg(label).arg(fit.temperature, 0, 'f', 3).arg(fit.nllBefore, 0, 'f', 3).arg(fit.nllAfter, 0, 'f', 3)
                  .arg(fit.eceBefore, 0, 'f', 3).arg(fit.eceAfter, 0, 'f', 3);
        QJsonArray levels;
        for (const ConformalLevelResult &r : results) {
            md += QStringLiteral("| %1% | %2% | %3 | %4% | %5 | %6% | %7 / %8 / %9 |\n")
                      .arg(qRound(100 * (1.0 - r.thresholds.alpha.value()))).arg(100 * r.global.coverage, 0, 'f', 1)
                      .arg(r.global.meanSetSize, 0, 'f', 1).arg(100 * r.classwise.coverage, 0, 'f', 1).arg(r.classwise.meanSetSize, 0, 'f', 1)
                      .arg(100 * r.classwise.emptyRate, 0, 'f', 1).arg(r.global.videoMin, 0, 'f', 3).arg(r.global.videoMedian, 0, 'f', 3)
                      .arg(r.global.videoMax, 0, 'f', 3);
            levels.append(conformalLevelJson(r, study));
        }
        md += QLatin1Char('\n');
        const QString part = conformalCsv(results, study, label);
        csv += csv.isEmpty() ? part : part.section(QLatin1Char('\n'), 1);
        regimesJson.append(QJsonObject{{QStringLiteral("model"), label}, {QStringLiteral("bundle"), bundle},
                                       {QStringLiteral("temperature"), fit.temperature}, {QStringLiteral("levels"), levels}});
        curves.push_back({label, std::move(results)});
    }
    md += QStringLiteral("Frames of one video are not exchangeable, so the split-conformal guarantee is marginal over\n"
                         "videos drawn like the calibration videos, not per frame of a given video: the per-video\n"
                         "columns show how far single videos fall from the target.\n\nProduced by:\n\n```\n%1\n```\n\n"
                         "![coverage](coverage.png) ![set size](set_size.png)\n").arg(options.commandLine);
    const QDir out(options.outDir);
    const QJsonObject root{{QStringLiteral("experiment"), QStringLiteral("conformal")}, {QStringLiteral("dataset"), ds->root},
                           {QStringLiteral("seed"), double(options.seed)}, {QStringLiteral("command"), options.commandLine},
                           {QStringLiteral("regimes"), regimesJson}};
    for (const auto &[name, bytes] : {std::pair{QStringLiteral("conformal.md"), md.toUtf8()},
                                      {QStringLiteral("conformal.csv"), csv.toUtf8()},
                                      {QStringLiteral("conformal.json"), QJsonDocument(root).toJson()}})
        if (auto ok = writeFileAtomically(out.filePath(name), bytes); !ok)
            return Error{ok.error()};
    if (auto ok = writeConformalPlots(curves, study, ds->vocabulary.size(), out.path(), QStringLiteral("Robot test split")); !ok)
        return Error{ok.error()};
    return md;
}

} // namespace xtas
