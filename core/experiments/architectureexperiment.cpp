#include "experiments/architectureexperiment.h"

#include "common/atomicfile.h"
#include "common/counted.h"
#include "data/dataset.h"
#include "eval/seedstats.h"
#include "experiments/trainedbundle.h"
#include "ml/trainingset.h"

#include <QDir>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLocale>

#include <map>
#include <set>

namespace xtas {

namespace {

const QString kTrainSplit = QStringLiteral("hand_train");
const QString kValSplit = QStringLiteral("hand_val");

ArchitectureRow mstcnpp(int layers)
{
    ModelConfig c = ModelConfig::defaults(QStringLiteral("mstcnpp"));
    c.layersPG = c.layersR = layers;
    return {QStringLiteral("mstcnpp%1").arg(layers), QStringLiteral("MS-TCN++ (%1 layers)").arg(layers), c};
}

// Run i of the plan: which row and seed.
struct RunSpec {
    ArchitectureRow row;
    std::uint64_t seed = 0;
    QString name;
};

std::vector<RunSpec> architectureRuns(const ArchitectureOptions &options)
{
    std::vector<RunSpec> runs;
    for (const ArchitectureRow &row : selectedArchitectureRows(options))
        for (const std::uint64_t seed : architectureRowSeeds(options, row.id))
            runs.push_back({row, seed, QStringLiteral("%1_s%2").arg(row.id).arg(seed)});
    return runs;
}

QString runFile(const ArchitectureOptions &options, const QString &name) { return QDir(options.outDir).filePath(QStringLiteral("runs/%1.json").arg(name)); }
QString bundlePath(const ArchitectureOptions &options, const QString &name) { return QDir(options.outDir).filePath(QStringLiteral("bundles/%1").arg(name)); }

// What a run file must say to belong to these options: the run, the data, the recipe and the
// row's architecture (features and classes come from the data).
QJsonObject runKey(const ArchitectureOptions &options, const RunSpec &run)
{
    QJsonObject key{{QStringLiteral("run"), run.name},
                    {QStringLiteral("row"), run.row.id},
                    {QStringLiteral("data"), options.dataset},
                    {QStringLiteral("seed"), double(run.seed)},
                    {QStringLiteral("epochs"), options.epochs}};
    const QJsonObject config = run.row.config.toJson();
    for (const QString &k : {QStringLiteral("arch"), QStringLiteral("stages"), QStringLiteral("layers_pg"), QStringLiteral("layers_r"),
                             QStringLiteral("feature_maps"), QStringLiteral("dropout"), QStringLiteral("channel_masking"),
                             QStringLiteral("dropout_masks")})
        key.insert(k, config.value(k));
    return key;
}

// The architectures whose layers draw dropout masks the ModelConfig::dropoutMasks way (segmentationnet.cpp).
bool hasTcnLayers(const QString &arch) { return arch != QLatin1String("bilstm") && arch != QLatin1String("asformer"); }

// `xtas train` options that give the row's config from ModelConfig::defaults(arch).
QString trainArchitectureOptions(const ModelConfig &c)
{
    const ModelConfig d = ModelConfig::defaults(c.arch);
    QString s = QStringLiteral("--arch %1").arg(c.arch);
    if (c.stages != d.stages)
        s += QStringLiteral(" --stages %1").arg(c.stages);
    if (c.layersPG != d.layersPG)
        s += QStringLiteral(" --layers-pg %1").arg(c.layersPG);
    if (c.layersR != d.layersR)
        s += QStringLiteral(" --layers-r %1").arg(c.layersR);
    if (c.featureMaps != d.featureMaps)
        s += QStringLiteral(" --maps %1").arg(c.featureMaps);
    if (c.dropout != d.dropout)
        s += QStringLiteral(" --dropout %1").arg(c.dropout);
    if (c.dropoutMasks != d.dropoutMasks)
        s += QStringLiteral(" --dropout-masks %1").arg(c.dropoutMasks);
    return s;
}

// Edit, F1@10, F1@25, F1@50, Acc: the column order of the paper's tables.
const QStringList kColumns{QStringLiteral("edit"), QStringLiteral("f1_10"), QStringLiteral("f1_25"), QStringLiteral("f1_50"), QStringLiteral("acc")};
std::vector<double> columns(const SegmentationScores &s) { return {s.edit, s.f1[0], s.f1[1], s.f1[2], s.accuracy}; }

} // namespace

const std::vector<ArchitectureRow> &architectureRows()
{
    static const std::vector<ArchitectureRow> rows{
        {QStringLiteral("bilstm"), QStringLiteral("BiLSTM"), ModelConfig::defaults(QStringLiteral("bilstm"))},
        {QStringLiteral("tcn"), QStringLiteral("TCN (single stage)"), ModelConfig::defaults(QStringLiteral("tcn"))},
        {QStringLiteral("asformer"), QStringLiteral("ASFormer"), ModelConfig::defaults(QStringLiteral("asformer"))},
        mstcnpp(10),
        mstcnpp(12),
        mstcnpp(14),
    };
    return rows;
}

QStringList architectureRowIds()
{
    QStringList ids;
    for (const ArchitectureRow &r : architectureRows())
        ids << r.id;
    return ids;
}

QString checkArchitectureSelection(const QStringList &ids)
{
    if (ids.isEmpty())
        return QStringLiteral("no row given (the rows: %1)").arg(architectureRowIds().join(QLatin1Char(',')));
    const QStringList known = architectureRowIds();
    QStringList unknown, twice;
    std::set<QString> seen;
    for (const QString &id : ids) {
        const bool first = seen.insert(id).second;
        if (!known.contains(id)) {
            if (first)
                unknown << QLatin1Char('"') + id + QLatin1Char('"');
        } else if (!first && !twice.contains(id)) {
            twice << id;
        }
    }
    QStringList problems;
    if (!unknown.isEmpty())
        problems << QStringLiteral("unknown row%1 %2 (the rows: %3)").arg(unknown.size() > 1 ? QStringLiteral("s") : QString(),
                                                                          unknown.join(QStringLiteral(", ")), known.join(QLatin1Char(',')));
    if (!twice.isEmpty())
        problems << QStringLiteral("%1 given twice").arg(twice.join(QStringLiteral(", ")));
    return problems.join(QStringLiteral("; "));
}

QString unavailableArchitectures(const QStringList &ids, const QStringList &available)
{
    QStringList missing;
    for (const ArchitectureRow &row : architectureRows())
        if (ids.contains(row.id) && !available.contains(row.config.arch))
            missing << QStringLiteral("%1 (architecture \"%2\")").arg(row.id, row.config.arch);
    if (missing.isEmpty())
        return QString();
    return QStringLiteral("this xtas cannot train the row%1 %2: its architectures are %3; leave %4 out with --archs")
        .arg(missing.size() > 1 ? QStringLiteral("s") : QString(), missing.join(QStringLiteral(", ")), available.join(QStringLiteral(", ")),
             missing.size() > 1 ? QStringLiteral("them") : QStringLiteral("it"));
}

QString checkRowSeeds(const ArchitectureOptions &options)
{
    const QStringList known = architectureRowIds();
    QStringList problems;
    for (const auto &[id, n] : options.rowSeeds) {
        if (!known.contains(id))
            problems << QStringLiteral("unknown row \"%1\" (the rows: %2)").arg(id, known.join(QLatin1Char(',')));
        else if (n < 1 || std::size_t(n) > options.seeds.size())
            problems << QStringLiteral("%1=%2: a row takes 1 to %3 of the seeds").arg(id).arg(n).arg(options.seeds.size());
    }
    return problems.join(QStringLiteral("; "));
}

std::vector<std::uint64_t> architectureRowSeeds(const ArchitectureOptions &options, const QString &rowId)
{
    const auto it = options.rowSeeds.find(rowId);
    if (it == options.rowSeeds.end() || it->second < 1 || std::size_t(it->second) >= options.seeds.size())
        return options.seeds;
    return {options.seeds.begin(), options.seeds.begin() + it->second};
}

std::vector<ArchitectureRow> selectedArchitectureRows(const ArchitectureOptions &options)
{
    std::vector<ArchitectureRow> rows;
    for (ArchitectureRow row : architectureRows())
        if (options.rows.contains(row.id)) {
            if (hasTcnLayers(row.config.arch))
                row.config.dropoutMasks = options.dropoutMasks;
            rows.push_back(row);
        }
    return rows;
}

ExperimentPlan architecturePlan(const ArchitectureOptions &options)
{
    ExperimentPlan plan;
    plan.experiment = QStringLiteral("architectures");
    for (const RunSpec &r : architectureRuns(options))
        plan.runs.push_back({r.name, QStringLiteral("%1, seed %2").arg(r.row.name).arg(r.seed), {}});
    return plan;
}

Expected<void> runArchitectureRun(const ArchitectureOptions &options, int index, const std::function<void(const QString &)> &log,
                                  const std::atomic<bool> *cancel)
{
    if (const QString bad = checkArchitectureSelection(options.rows); !bad.isEmpty())
        return makeError(QStringLiteral("--archs: %1").arg(bad));
    if (const QString bad = unavailableArchitectures(options.rows); !bad.isEmpty())
        return makeError(bad);
    if (const QString bad = checkRowSeeds(options); !bad.isEmpty())
        return makeError(QStringLiteral("--row-seeds: %1").arg(bad));
    const std::vector<RunSpec> runs = architectureRuns(options);
    if (index < 0 || std::size_t(index) >= runs.size())
        return makeError(QStringLiteral("--run-index %1: the architecture experiment has runs 0 to %2").arg(index).arg(int(runs.size()) - 1));
    const RunSpec &run = runs[std::size_t(index)];
    const QString what = QStringLiteral("%1, seed %2").arg(run.row.name).arg(run.seed);
    const QString bundle = bundlePath(options, run.name);
    const QString recordPath = runFile(options, run.name);
    const QJsonObject key = runKey(options, run);
    if (finishedRunRecord(recordPath, key, bundle).problem.isEmpty()) {
        log(QStringLiteral("%1: skipped, %2 is there with the same options and weights").arg(what, recordPath));
        return {};
    }
    auto ds = Dataset::open(options.dataset);
    if (!ds)
        return Error{ds.error()};
    // The scoring split, checked before any training.
    if (ds->streamsInSplit(kValSplit).empty())
        return makeError(QStringLiteral("%1: the split \"%2\" has no streams").arg(ds->root, kValSplit));
    auto train = loadTrainingSet(*ds, kTrainSplit);
    if (!train)
        return Error{train.error()};
    auto val = loadTrainingSet(*ds, kValSplit, train->featureDim());
    if (!val)
        return Error{val.error()};
    const QDir out(options.outDir);
    if (!QDir().mkpath(out.filePath(QStringLiteral("runs"))) || !QDir().mkpath(out.filePath(QStringLiteral("bundles"))))
        return makeError(QStringLiteral("%1: cannot create the folders runs and bundles").arg(options.outDir));

    TrainOptions t;
    t.config = run.row.config;
    t.config.featureDim = train->featureDim();
    t.recipe.epochs = options.epochs;
    t.recipe.warmupEpochs = std::min(t.recipe.warmupEpochs, options.epochs);
    t.recipe.seed = run.seed;
    t.outDir = bundle;
    t.data = {{QStringLiteral("dataset"), ds->root}, {QStringLiteral("domain"), QStringLiteral("hand")}, {QStringLiteral("split"), kTrainSplit},
              {QStringLiteral("val_split"), kValSplit}, {QStringLiteral("experiment"), QStringLiteral("architectures")}};
    if (auto ok = ensureTrained(*train, &*val, ds->vocabulary, t, what, log, cancel); !ok)
        return Error{ok.error()};
    auto scores = scoreBundle(bundle, *ds, kValSplit, cancel);
    if (!scores)
        return Error{scores.error()};
    auto trained = ModelBundle::read(bundle);
    if (!trained)
        return Error{trained.error()};
    const qint64 parameters = trained->config.parameterCount();
    log(QStringLiteral("%1 on %2: Edit %3 F1@50 %4 Acc %5 (%6 parameters)")
            .arg(what, kValSplit).arg(scores->edit, 0, 'f', 2).arg(scores->f1[2], 0, 'f', 2).arg(scores->accuracy, 0, 'f', 2).arg(parameters));
    const QStringList commands{
        QStringLiteral("xtas train --data %1 --domain hand --split train --val val %2 --epochs %3 --seed %4 --out %5")
            .arg(ds->root, trainArchitectureOptions(run.row.config)).arg(options.epochs).arg(run.seed).arg(bundle),
        QStringLiteral("xtas eval --model %1 --data %2 --split %3").arg(bundle, ds->root, kValSplit)};
    QJsonObject record = key;
    record.insert(QStringLiteral("experiment"), QStringLiteral("architectures"));
    record.insert(QStringLiteral("index"), index);
    record.insert(QStringLiteral("name"), run.row.name);
    record.insert(QStringLiteral("what"), what);
    record.insert(QStringLiteral("bundle"), bundle);
    record.insert(QStringLiteral("config"), trained->config.toJson());
    record.insert(QStringLiteral("parameters"), double(parameters));
    record.insert(QStringLiteral("model_sha256"), trained->sha256(QStringLiteral("model.pt")));
    record.insert(QStringLiteral("commands"), QJsonArray::fromStringList(commands));
    record.insert(QStringLiteral("scores"), scores->toJson());
    return writeFileAtomically(recordPath, QJsonDocument(record).toJson(QJsonDocument::Indented));
}

Expected<ArchitectureReport> runArchitectureExperiment(const ArchitectureOptions &options, const std::function<void(const QString &)> &log,
                                                       const std::atomic<bool> *cancel)
{
    const ExperimentPlan plan = architecturePlan(options);
    for (int i = 0; i < int(plan.runs.size()); ++i)
        if (auto ok = runArchitectureRun(options, i, log, cancel); !ok)
            return Error{ok.error()};
    return collectArchitectureExperiment(options);
}

Expected<ArchitectureReport> collectArchitectureExperiment(const ArchitectureOptions &options)
{
    if (const QString bad = checkArchitectureSelection(options.rows); !bad.isEmpty())
        return makeError(QStringLiteral("--archs: %1").arg(bad));
    if (const QString bad = checkRowSeeds(options); !bad.isEmpty())
        return makeError(QStringLiteral("--row-seeds: %1").arg(bad));
    auto ds = Dataset::open(options.dataset);
    if (!ds)
        return Error{ds.error()};
    const QDir out(options.outDir);
    const std::vector<RunSpec> runs = architectureRuns(options);
    std::map<QString, QJsonObject> records;
    QStringList missing;
    for (std::size_t i = 0; i < runs.size(); ++i) {
        const RunSpec &run = runs[i];
        const RunRecord record = finishedRunRecord(runFile(options, run.name), runKey(options, run), bundlePath(options, run.name));
        if (!record.problem.isEmpty()) {
            missing << QStringLiteral("%1 (run %2: %3)").arg(run.name).arg(i).arg(record.problem);
            continue;
        }
        records.emplace(run.name, record.json);
    }
    if (!missing.isEmpty())
        return makeError(QStringLiteral("%1: %2 of %3 runs of the architecture experiment have not finished: %4. Run them (xtas experiment "
                                        "architectures ... --run-index I, the same options), or look at %5 for a cluster's logs")
                             .arg(options.outDir).arg(missing.size()).arg(runs.size()).arg(missing.join(QStringLiteral(", ")), out.filePath(QStringLiteral("logs"))));

    ArchitectureReport report;
    QJsonObject dataConfig; // the trained config of a run: features and classes of the data
    for (const ArchitectureRow &row : selectedArchitectureRows(options)) {
        ArchitectureResult r;
        r.row = row;
        r.seeds = architectureRowSeeds(options, row.id);
        for (const std::uint64_t seed : r.seeds) {
            const QJsonObject &o = records.at(QStringLiteral("%1_s%2").arg(row.id).arg(seed));
            r.parameters = qint64(o.value(QStringLiteral("parameters")).toDouble());
            r.perSeed.push_back(SegmentationScores::fromJson(o.value(QStringLiteral("scores")).toObject()));
            r.bundles.push_back(o.value(QStringLiteral("bundle")).toString());
            QStringList commands;
            for (const QJsonValue &c : o.value(QStringLiteral("commands")).toArray())
                commands << c.toString();
            r.commands.push_back(commands);
            dataConfig = o.value(QStringLiteral("config")).toObject();
        }
        report.rows.push_back(std::move(r));
    }

    QStringList seedList;
    QJsonArray seedsJson;
    for (const std::uint64_t s : options.seeds) {
        seedList << QString::number(s);
        seedsJson.append(double(s));
    }
    const bool synthetic = ds->metadata.value(QStringLiteral("synthetic")).toBool();
    const QLocale english(QLocale::English);
    QString md = QStringLiteral("# Architecture selection (hand validation split)\n\n");
    md += QStringLiteral("Dataset: `%1`%2. Every architecture trained on %3 (%4 scored after every epoch) and scored on %4; seeds %5, %6, "
                         "mean +- sample std over a row's seeds (Seeds: how many of them, the first ones; a row of one seed "
                         "has no std). Parameters: trainable, for the data's %7-d features and %8 classes.\n\n")
              .arg(ds->root, synthetic ? QStringLiteral(" (**synthetic data**, `xtas synth`)") : QString(), kTrainSplit, kValSplit,
                   seedList.join(QStringLiteral(", ")))
              .arg(counted(options.epochs, QStringLiteral("epoch"))).arg(dataConfig.value(QStringLiteral("feature_dim")).toInt()).arg(dataConfig.value(QStringLiteral("classes")).toInt());
    md += QStringLiteral("| Architecture | Parameters | Edit | F1@10 | F1@25 | F1@50 | Acc | Seeds |\n|---|---|---|---|---|---|---|---|\n");
    QJsonArray rowsJson;
    QStringList commands;
    for (const ArchitectureResult &r : report.rows) {
        md += QStringLiteral("| %1 (`%2`) | %3 |").arg(r.row.name, r.row.id, english.toString(r.parameters));
        QJsonObject meanJson, stdJson;
        for (std::size_t c = 0; c < std::size_t(kColumns.size()); ++c) {
            std::vector<double> values;
            for (const SegmentationScores &s : r.perSeed)
                values.push_back(columns(s)[c]);
            const MeanStd ms = meanStd(values);
            const bool spread = values.size() > 1;
            md += spread ? QStringLiteral(" %1 +- %2 |").arg(ms.mean, 0, 'f', 2).arg(ms.std, 0, 'f', 2) : QStringLiteral(" %1 |").arg(ms.mean, 0, 'f', 2);
            meanJson.insert(kColumns[int(c)], ms.mean);
            stdJson.insert(kColumns[int(c)], spread ? QJsonValue(ms.std) : QJsonValue(QJsonValue::Null));
        }
        md += QStringLiteral(" %1 |\n").arg(r.perSeed.size());
        QJsonArray seeds;
        for (std::size_t i = 0; i < r.perSeed.size(); ++i) {
            QJsonObject o = r.perSeed[i].toJson();
            o.insert(QStringLiteral("seed"), double(r.seeds[i]));
            o.insert(QStringLiteral("bundle"), r.bundles[i]);
            o.insert(QStringLiteral("commands"), QJsonArray::fromStringList(r.commands[i]));
            seeds.append(o);
            commands << r.commands[i];
        }
        ModelConfig config = r.row.config;
        config.featureDim = dataConfig.value(QStringLiteral("feature_dim")).toInt();
        config.classes = dataConfig.value(QStringLiteral("classes")).toInt();
        rowsJson.append(QJsonObject{{QStringLiteral("row"), r.row.id},
                                    {QStringLiteral("name"), r.row.name},
                                    {QStringLiteral("config"), config.toJson()},
                                    {QStringLiteral("parameters"), double(r.parameters)},
                                    {QStringLiteral("mean"), meanJson},
                                    {QStringLiteral("std"), stdJson},
                                    {QStringLiteral("seeds"), seeds}});
    }
    md += QStringLiteral("\nProduced by:\n\n```\n%1\n```\n\nEach run:\n\n```\n%2\n```\n").arg(options.commandLine, commands.join(QLatin1Char('\n')));
    const QJsonObject root{{QStringLiteral("experiment"), QStringLiteral("architectures")},
                           {QStringLiteral("dataset"), ds->root},
                           {QStringLiteral("synthetic"), synthetic},
                           {QStringLiteral("epochs"), options.epochs},
                           {QStringLiteral("seeds"), seedsJson},
                           {QStringLiteral("train_split"), kTrainSplit},
                           {QStringLiteral("val_split"), kValSplit},
                           {QStringLiteral("command"), options.commandLine},
                           {QStringLiteral("rows"), rowsJson}};
    report.markdown = md;
    report.json = QJsonDocument(root).toJson(QJsonDocument::Indented);
    for (const auto &[name, bytes] : {std::pair{QStringLiteral("table.md"), md.toUtf8()}, {QStringLiteral("table.json"), report.json}})
        if (auto ok = writeFileAtomically(out.filePath(name), bytes); !ok)
            return Error{ok.error()};
    return report;
}

} // namespace xtas
