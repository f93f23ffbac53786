#include "experiments/mistakesexperiment.h"

#include "common/atomicfile.h"
#include "data/dataset.h"
#include "eval/seedstats.h"
#include "intent/mistakerun.h"
#include "ml/bundlecalibration.h"
#include "ml/overlaypredictor.h"

#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>

#include <map>

namespace xtas {

namespace {

struct Part {
    QString split, trainSplit, bundlePrefix, valSplit, calSplit, title;
};

// One row of a table: the evaluations of a method (one per seed, or one for a deterministic one).
struct Row {
    QString method;
    std::vector<MistakeEvaluation> runs;
};

QString cell(const std::vector<double> &v, int digits = 1)
{
    if (v.size() == 1)
        return QString::number(v.front(), 'f', digits);
    const MeanStd m = meanStd(v);
    return QStringLiteral("%1 +- %2").arg(m.mean, 0, 'f', digits).arg(m.std, 0, 'f', digits);
}

template <typename F>
std::vector<double> values(const Row &row, F pick)
{
    std::vector<double> out;
    for (const MistakeEvaluation &e : row.runs)
        out.push_back(pick(e));
    return out;
}

// The split's truth, counted once: demonstrations, those with a mistake, mistakes per type.
struct TruthCount {
    std::map<QString, int> perType;
    int demos = 0, mistaken = 0;
    QString text() const // "1 out_of_order, 2 skipped_step", or "none"
    {
        QStringList parts;
        for (const auto &[type, count] : perType)
            parts << QStringLiteral("%1 %2").arg(count).arg(type);
        return parts.isEmpty() ? QStringLiteral("none") : parts.join(QStringLiteral(", "));
    }
};

// The detector alone and its two baselines on the ground truth of `split` (rows named by
// `repeatsName` for the second baseline), the truth counted from the detector's run, and the
// command of each run.
Expected<std::vector<Row>> groundTruthRows(const Dataset &ds, const TaskModel &task, const QString &split, const QString &taskPath,
                                           const QString &repeatsName, TruthCount *truth, QStringList *commands)
{
    std::vector<Row> rows;
    for (const auto &[name, baseline] : {std::pair{QStringLiteral("Detector on the ground truth"), QString()},
                                         {QStringLiteral("Baseline: every demonstration flagged"), QStringLiteral("every")},
                                         {repeatsName, QStringLiteral("repeats")}}) {
        MistakeRunOptions o;
        o.baseline = baseline;
        auto r = runMistakeDetection(ds, task, split, o);
        if (!r)
            return Error{r.error()};
        if (baseline.isEmpty())
            for (const DemonstrationMistakes &d : r->demonstrations) {
                ++truth->demos;
                truth->mistaken += !d.truth.empty();
                for (const Mistake &m : d.truth)
                    ++truth->perType[m.type];
            }
        rows.push_back({name, {*r->evaluation}});
        *commands << QStringLiteral("xtas mistakes --task %1 --data %2 --split %3%4 --out DIR")
                         .arg(taskPath, ds.root, split, baseline.isEmpty() ? QString() : QStringLiteral(" --baseline ") + baseline);
    }
    return rows;
}

} // namespace

Expected<QString> runMistakesExperiment(const MistakesExperimentOptions &options, const std::function<void(const QString &)> &log)
{
    auto ds = Dataset::open(options.dataset);
    if (!ds)
        return Error{ds.error()};
    if (!hasMistakeTruth(*ds))
        return makeError(QStringLiteral("%1: the dataset says nothing about its mistakes (notes.mistakes, mistakes/): nothing to score against").arg(ds->root));
    const QDir out(options.outDir);
    if (!QDir().mkpath(out.path()))
        return makeError(QStringLiteral("%1: cannot create the folder").arg(options.outDir));
    const std::vector<Part> parts{
        {QStringLiteral("robot_test"), QStringLiteral("robot_train"), QStringLiteral("human_to_robot"), QStringLiteral("robot_val"),
         QStringLiteral("robot_cal"), QStringLiteral("Robot test split (Human-to-Robot predictions)")},
        // No held-out hand split but the one scored: the hand model's sets come from its training
        // split (smaller than held-out calibration would give; said in the report).
        {QStringLiteral("hand_val"), QStringLiteral("hand_train"), QStringLiteral("hand_only"), QStringLiteral("hand_train"), QStringLiteral("hand_train"),
         QStringLiteral("Hand validation split (Hand-Only predictions)")}};
    QString md = QStringLiteral("# Mistake detection\n\nDataset: `%1`%2. Seeds %3 (the bundles of `%4`). Produced by:\n\n```\n%5\n```\n\n")
                     .arg(ds->root, ds->metadata.value(QStringLiteral("synthetic")).toBool() ? QStringLiteral(" (**synthetic data**)") : QString())
                     .arg([&] {
                         QStringList s;
                         for (std::uint64_t seed : options.seeds)
                             s << QString::number(seed);
                         return s.join(QStringLiteral(", "));
                     }(), options.transferDir, options.commandLine);
    QJsonObject json{{QStringLiteral("experiment"), QStringLiteral("mistakes")}, {QStringLiteral("dataset"), ds->root}};
    QStringList commands;
    const auto cancelled = [&] { return options.cancel && options.cancel->load(); };
    const auto interrupted = [&] {
        return makeError(QStringLiteral("interrupted: no report written (mistakes.md and mistakes.json are written at the end); the same command "
                                        "starts it again"));
    };
    for (const Part &part : parts) {
        if (cancelled())
            return interrupted();
        auto task = learnTaskModel(*ds, {part.trainSplit});
        if (!task)
            return Error{task.error()};
        const QString taskPath = out.filePath(QStringLiteral("TASK_%1.json").arg(part.trainSplit));
        if (auto ok = task->write(taskPath); !ok)
            return Error{ok.error()};
        commands << QStringLiteral("xtas task learn --data %1 --split %2 --out %3").arg(ds->root, part.trainSplit, taskPath);
        const auto evaluate = [&](const MistakeRunOptions &o) -> Expected<MistakeEvaluation> {
            auto r = runMistakeDetection(*ds, *task, part.split, o);
            if (!r)
                return Error{r.error()};
            return *r->evaluation;
        };
        TruthCount truth;
        auto truthRows = groundTruthRows(*ds, *task, part.split, taskPath, QStringLiteral("Baseline: repeated labels only (ground truth)"), &truth, &commands);
        if (!truthRows)
            return Error{truthRows.error()};
        std::vector<Row> rows = std::move(*truthRows);
        Row labels{QStringLiteral("Detector on predictions, labels only"), {}}, sets{QStringLiteral("Detector on predictions, conformal sets"), {}},
            prob{QStringLiteral("Detector on predictions, weighed by probability"), {}}, repeats{QStringLiteral("Baseline: repeated labels only (predictions)"), {}};
        for (const std::uint64_t seed : options.seeds) {
            if (cancelled())
                return interrupted();
            // A copy of the transfer study's bundle is calibrated, so that study stays as it was.
            const QString source = QDir(options.transferDir).filePath(QStringLiteral("bundles/%1_s%2").arg(part.bundlePrefix).arg(seed));
            const QString bundle = out.filePath(QStringLiteral("bundles/%1_s%2").arg(part.bundlePrefix).arg(seed));
            if (auto src = ModelBundle::read(source); !src)
                return Error{src.error()};
            QDir().mkpath(bundle);
            for (const QString &file : {QStringLiteral("model.pt"), QStringLiteral("model.json")}) {
                QFile::remove(QDir(bundle).filePath(file));
                if (!QFile::copy(QDir(source).filePath(file), QDir(bundle).filePath(file)))
                    return makeError(QStringLiteral("%1: cannot copy %2 there").arg(bundle, QDir(source).filePath(file)));
            }
            auto model = Segmenter::load(bundle);
            if (!model)
                return Error{model.error()};
            log(QStringLiteral("%1, seed %2: calibrating a copy of %3 and predicting").arg(part.split).arg(seed).arg(source));
            auto calibrated = calibrateBundle(*model, *ds, part.valSplit, part.calSplit, Alpha{1, 10});
            if (!calibrated)
                return Error{calibrated.error()};
            ModelBundle b = model->bundle();
            b.calibration = calibrated->json;
            if (auto ok = b.writeJson(); !ok)
                return Error{ok.error()};
            commands << QStringLiteral("cp -r %1 %2 && xtas calibrate --model %2 --data %3 --val %4 --cal %5 --alpha 0.1").arg(source, bundle, ds->root, part.valSplit, part.calSplit)
                     << QStringLiteral("xtas predict --model %1 --data %2 --split %3 --out PRED && xtas mistakes --task %4 --data %2 --split %3 --pred PRED "
                                       "[--robust sets|probability] --out DIR").arg(bundle, ds->root, part.split, taskPath);
            QStringList streams;
            for (const StreamRef &ref : ds->streamsInSplit(part.split))
                streams << ds->stream(ref).name;
            auto overlays = predictOverlays(*ds, bundle, streams, options.threads, options.cancel, {});
            if (cancelled())
                return interrupted();
            if (!overlays)
                return Error{overlays.error()};
            QHash<QString, StreamOverlay> byStream;
            for (StreamOverlay &o : *overlays)
                byStream.insert(o.stream, std::move(o));
            for (const auto &[row, robustness, baseline] : {std::tuple{&labels, MistakeRobustness::Labels, QString()},
                                                           {&sets, MistakeRobustness::Sets, QString()},
                                                           {&prob, MistakeRobustness::Probability, QString()},
                                                           {&repeats, MistakeRobustness::Labels, QStringLiteral("repeats")}}) {
                MistakeRunOptions o;
                o.overlays = &byStream;
                o.detector.robustness = robustness;
                o.baseline = baseline;
                auto e = evaluate(o);
                if (!e)
                    return Error{e.error()};
                row->runs.push_back(*e);
            }
        }
        rows.insert(rows.begin() + 1, {labels, sets, prob});
        rows.push_back(repeats);
        md += QStringLiteral("## %1\n\n%2 demonstrations, %3 with a mistake (%4). Tolerance 2 s; a label counts after 0.5 s on predictions. "
                             "Task model from %5; conformal sets (alpha 0.1) calibrated on %6.\n\n")
                  .arg(part.title).arg(truth.demos).arg(truth.mistaken).arg(truth.text())
                  .arg(part.trainSplit, part.calSplit == part.trainSplit ? part.calSplit + QStringLiteral(" (the model's own training split: no other held-out hand split)") : part.calSplit);
        md += QStringLiteral("| Method | P | R | F1 | mean delay (frames) | demonstrations P / R |\n|---|---|---|---|---|---|\n");
        QJsonArray rowsJson;
        for (const Row &row : rows) {
            md += QStringLiteral("| %1 | %2 | %3 | %4 | %5 | %6 / %7 |\n")
                      .arg(row.method, cell(values(row, [](const MistakeEvaluation &e) { return e.overall.precision() * 100; })),
                           cell(values(row, [](const MistakeEvaluation &e) { return e.overall.recall() * 100; })),
                           cell(values(row, [](const MistakeEvaluation &e) { return e.overall.f1() * 100; })),
                           cell(values(row, [](const MistakeEvaluation &e) { return e.matches ? e.meanDelayFrames : 0.0; }), 0),
                           cell(values(row, [](const MistakeEvaluation &e) { return e.demonstrations.precision() * 100; })),
                           cell(values(row, [](const MistakeEvaluation &e) { return e.demonstrations.recall() * 100; })));
            QJsonArray runs;
            for (const MistakeEvaluation &e : row.runs)
                runs.append(e.toJson());
            rowsJson.append(QJsonObject{{QStringLiteral("method"), row.method}, {QStringLiteral("runs"), runs}});
        }
        md += QStringLiteral("\nPer type (recall needs the same type; precision counts the detections of that type):\n\n"
                             "| Method | type | P | R | F1 | tp / fp / fn (summed) |\n|---|---|---|---|---|---|\n");
        for (const Row &row : {rows[0], rows[1], rows[2], rows[3]}) {
            std::map<QString, bool> types;
            for (const MistakeEvaluation &e : row.runs)
                for (const auto &[type, s] : e.perType)
                    types[type] = true;
            for (const auto &[type, unused] : types) {
                (void)unused;
                int tp = 0, fp = 0, fn = 0;
                for (const MistakeEvaluation &e : row.runs) {
                    const auto it = e.perType.find(type);
                    if (it != e.perType.end()) {
                        tp += it->second.tp;
                        fp += it->second.fp;
                        fn += it->second.fn;
                    }
                }
                const auto pick = [&](auto f) {
                    std::vector<double> v;
                    for (const MistakeEvaluation &e : row.runs) {
                        const auto it = e.perType.find(type);
                        v.push_back(it == e.perType.end() ? 0.0 : f(it->second) * 100);
                    }
                    return v;
                };
                md += QStringLiteral("| %1 | %2 | %3 | %4 | %5 | %6 / %7 / %8 |\n")
                          .arg(row.method, type, cell(pick([](const DetectionScores &s) { return s.precision(); })),
                               cell(pick([](const DetectionScores &s) { return s.recall(); })), cell(pick([](const DetectionScores &s) { return s.f1(); })))
                          .arg(tp).arg(fp).arg(fn);
            }
        }
        md += QLatin1Char('\n');
        json.insert(part.split, QJsonObject{{QStringLiteral("task"), taskPath}, {QStringLiteral("rows"), rowsJson}});
    }
    // The detector alone on the ground truth of a dataset with many mistakes: enough truth to say
    // per type what the rules find and what they cannot.
    if (cancelled())
        return interrupted();
    if (!options.detectorDataset.isEmpty()) {
        auto rich = Dataset::open(options.detectorDataset);
        if (!rich)
            return Error{rich.error()};
        md += QStringLiteral("## The detector alone on a mistake-rich dataset\n\n`%1` (%2): the same generator with more mistakes and "
                             "more held-out demonstrations; task models from its own training splits, ground-truth labels.\n\n")
                  .arg(rich->root, rich->metadata.value(QStringLiteral("synthetic")).toBool() ? QStringLiteral("synthetic") : QStringLiteral("given"));
        QJsonObject richJson;
        for (const auto &[split, train] : {std::pair{QStringLiteral("robot_test"), QStringLiteral("robot_train")}, {QStringLiteral("hand_val"), QStringLiteral("hand_train")}}) {
            if (rich->streamsInSplit(split).empty())
                continue;
            auto task = learnTaskModel(*rich, {train});
            if (!task)
                return Error{task.error()};
            const QString taskPath = out.filePath(QStringLiteral("TASK_rich_%1.json").arg(train));
            if (auto ok = task->write(taskPath); !ok)
                return Error{ok.error()};
            commands << QStringLiteral("xtas task learn --data %1 --split %2 --out %3").arg(rich->root, train, taskPath);
            TruthCount truth;
            auto rows = groundTruthRows(*rich, *task, split, taskPath, QStringLiteral("Baseline: repeated labels only"), &truth, &commands);
            if (!rows)
                return Error{rows.error()};
            md += QStringLiteral("### %1\n\n%2 demonstrations, %3 with a mistake (%4).\n\n| Method | P | R | F1 | mean delay (frames) | demonstrations P / R |\n"
                                 "|---|---|---|---|---|---|\n").arg(split).arg(truth.demos).arg(truth.mistaken).arg(truth.text());
            QJsonArray rowsJson;
            for (const Row &row : *rows) {
                const MistakeEvaluation &e = row.runs.front();
                md += QStringLiteral("| %1 | %2 | %3 | %4 | %5 | %6 / %7 |\n").arg(row.method).arg(e.overall.precision() * 100, 0, 'f', 1)
                          .arg(e.overall.recall() * 100, 0, 'f', 1).arg(e.overall.f1() * 100, 0, 'f', 1).arg(e.matches ? e.meanDelayFrames : 0.0, 0, 'f', 0)
                          .arg(e.demonstrations.precision() * 100, 0, 'f', 1).arg(e.demonstrations.recall() * 100, 0, 'f', 1);
                rowsJson.append(QJsonObject{{QStringLiteral("method"), row.method}, {QStringLiteral("evaluation"), e.toJson()}});
            }
            md += QStringLiteral("\n| type | P | R | F1 | tp / fp / fn |\n|---|---|---|---|---|\n");
            for (const auto &[type, s] : rows->front().runs.front().perType)
                md += QStringLiteral("| %1 | %2 | %3 | %4 | %5 / %6 / %7 |\n").arg(type).arg(s.precision() * 100, 0, 'f', 1).arg(s.recall() * 100, 0, 'f', 1)
                          .arg(s.f1() * 100, 0, 'f', 1).arg(s.tp).arg(s.fp).arg(s.fn);
            md += QLatin1Char('\n');
            richJson.insert(split, rowsJson);
        }
        json.insert(QStringLiteral("mistake_rich"), richJson);
    }
    md += QStringLiteral("## Every run\n\n```\n%1\n```\n").arg(commands.join(QLatin1Char('\n')));
    json.insert(QStringLiteral("commands"), QJsonArray::fromStringList(commands));
    for (const auto &[name, bytes] : {std::pair{QStringLiteral("mistakes.md"), md.toUtf8()},
                                      {QStringLiteral("mistakes.json"), QJsonDocument(json).toJson(QJsonDocument::Indented)}})
        if (auto ok = writeFileAtomically(out.filePath(name), bytes); !ok)
            return Error{ok.error()};
    return md;
}

} // namespace xtas
