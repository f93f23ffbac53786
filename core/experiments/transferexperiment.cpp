#include "experiments/transferexperiment.h"

#include "common/atomicfile.h"
#include "common/counted.h"
#include "common/textio.h"
#include "data/dataset.h"
#include "eval/seedstats.h"
#include "experiments/trainedbundle.h"
#include "ml/segmenter.h"
#include "ml/splitinference.h"
#include "ml/trainer.h"
#include "ml/trainingset.h"
#include "vlm/vlmcorrection.h"

#include <QDir>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <map>

namespace xtas {

namespace {

// Edit, F1@10, F1@25, F1@50, Acc: the paper's column order.
std::vector<double> columns(const SegmentationScores &s) { return {s.edit, s.f1[0], s.f1[1], s.f1[2], s.accuracy}; }

// The Human-to-Robot model's robot_test predictions corrected by the VLM (edit-safe).
Expected<SegmentationScores> evaluateWithVlm(const QString &bundle, const Dataset &ds, VlmBackend &backend)
{
    auto model = Segmenter::load(bundle);
    if (!model)
        return Error{model.error()};
    auto val = splitLogits(*model, ds, QStringLiteral("robot_val"));
    if (!val)
        return Error{val.error()};
    auto test = splitLogits(*model, ds, QStringLiteral("robot_test"));
    if (!test)
        return Error{test.error()};
    const double temperature = fitTemperature(val->data).temperature;
    MetricAccumulator metrics(ds.vocabulary.backgroundMask());
    for (int i = 0; i < test->streams.size(); ++i) {
        StreamForCorrection s;
        s.name = test->streams[i];
        s.prediction = Segmenter::argmax(test->data.logits[std::size_t(i)]);
        s.confidence = frameConfidence(softmaxColumns(test->data.logits[std::size_t(i)], temperature));
        s.truth = test->data.labels[std::size_t(i)];
        s.video = ds.absolutePath(ds.stream(ds.find(s.name)).video);
        auto corrected = correctStream(s, ds.vocabulary, backend, CorrectionOptions{});
        if (!corrected)
            return Error{corrected.error()};
        (void)metrics.add(corrected->corrected, *s.truth, s.name);
    }
    return metrics.scores();
}

} // namespace

namespace {

struct Method {
    QString name, key, domain;
    bool fromHand;
};

const Method kMethods[] = {
    {QStringLiteral("Hand-Only"), QStringLiteral("hand_only"), QStringLiteral("hand"), false},
    {QStringLiteral("Robot-Only"), QStringLiteral("robot_only"), QStringLiteral("robot"), false},
    {QStringLiteral("Human-to-Robot"), QStringLiteral("human_to_robot"), QStringLiteral("robot"), true},
};

// Run i of the plan: which method and seed.
struct RunSpec {
    const Method *method = nullptr;
    std::uint64_t seed = 0;
    QString name;
};

std::vector<RunSpec> transferRuns(const TransferOptions &options)
{
    std::vector<RunSpec> runs;
    for (int wave = 0; wave < 2; ++wave)
        for (const std::uint64_t seed : options.seeds)
            for (const Method &m : kMethods)
                if (m.fromHand == (wave == 1))
                    runs.push_back({&m, seed, QStringLiteral("%1_s%2").arg(m.key).arg(seed)});
    return runs;
}

QString runFile(const QDir &out, const QString &name) { return out.filePath(QStringLiteral("runs/%1.json").arg(name)); }

// What a run file must say to belong to these options.
QJsonObject runKey(const TransferOptions &options, const RunSpec &run)
{
    return {{QStringLiteral("run"), run.name},
            {QStringLiteral("seed"), double(run.seed)},
            {QStringLiteral("epochs"), options.epochs},
            {QStringLiteral("batch"), options.batchSize},
            {QStringLiteral("arch"), options.config.arch},
            {QStringLiteral("vlm_endpoint"), options.vlmEndpoint},
            {QStringLiteral("vlm_model"), options.vlmModel},
            {QStringLiteral("dropout_masks"), options.config.dropoutMasks}};
}

} // namespace

ExperimentPlan transferPlan(const TransferOptions &options)
{
    ExperimentPlan plan;
    plan.experiment = QStringLiteral("transfer");
    const std::vector<RunSpec> runs = transferRuns(options);
    for (const RunSpec &r : runs) {
        PlannedRun p{r.name, QStringLiteral("%1, seed %2").arg(r.method->name).arg(r.seed), {}};
        if (r.method->fromHand)
            for (std::size_t i = 0; i < runs.size(); ++i)
                if (runs[i].seed == r.seed && runs[i].method->key == QLatin1String("hand_only"))
                    p.after.push_back(int(i));
        plan.runs.push_back(p);
    }
    return plan;
}

Expected<void> runTransferRun(const TransferOptions &options, int index, const std::function<void(const QString &)> &log,
                              const std::atomic<bool> *cancel)
{
    const std::vector<RunSpec> runs = transferRuns(options);
    if (index < 0 || std::size_t(index) >= runs.size())
        return makeError(QStringLiteral("--run-index %1: the transfer experiment has runs 0 to %2").arg(index).arg(int(runs.size()) - 1));
    const RunSpec &run = runs[std::size_t(index)];
    const Method &m = *run.method;
    const std::uint64_t seed = run.seed;
    auto ds = Dataset::open(options.dataset);
    if (!ds)
        return Error{ds.error()};
    // The test split is read when the model is evaluated; fail before any training if it is empty.
    if (ds->streamsInSplit(QStringLiteral("robot_test")).empty())
        return makeError(QStringLiteral("%1: the split \"robot_test\" has no streams").arg(ds->root));
    auto train = loadTrainingSet(*ds, m.domain + QStringLiteral("_train"));
    if (!train)
        return Error{train.error()};
    auto val = loadTrainingSet(*ds, m.domain + QStringLiteral("_val"));
    if (!val)
        return Error{val.error()};
    const QDir out(options.outDir);
    if (!QDir().mkpath(out.filePath(QStringLiteral("runs"))))
        return makeError(QStringLiteral("%1: cannot create the folder").arg(out.filePath(QStringLiteral("runs"))));

    const QString what = QStringLiteral("%1, seed %2").arg(m.name).arg(seed);
    const QString bundle = out.filePath(QStringLiteral("bundles/%1").arg(run.name));
    const QString handBundle = out.filePath(QStringLiteral("bundles/hand_only_s%1").arg(seed));
    if (m.fromHand) {
        auto hand = ModelBundle::read(handBundle);
        if (!hand || hand->state != QLatin1String("complete"))
            return makeError(QStringLiteral("%1 needs the finished Hand-Only run of seed %2 (hand_only_s%2), and %3 %4")
                                 .arg(what).arg(seed).arg(handBundle, hand ? QStringLiteral("is %1").arg(hand->state) : QStringLiteral("is not there")));
    }
    QString command = QStringLiteral("xtas train --data %1 --domain %2 --split train --val val --arch %3 --epochs %4 --seed %5")
                          .arg(ds->root, m.domain, options.config.arch).arg(options.epochs).arg(seed);
    if (options.batchSize > 1)
        command += QStringLiteral(" --batch %1").arg(options.batchSize);
    if (options.validateEvery > 1)
        command += QStringLiteral(" --validate-every %1").arg(options.validateEvery);
    if (options.config.dropoutMasks != ModelConfig().dropoutMasks)
        command += QStringLiteral(" --dropout-masks %1").arg(options.config.dropoutMasks);
    if (m.fromHand)
        command += QStringLiteral(" --init %1").arg(handBundle);
    command += QStringLiteral(" --out %1").arg(bundle);
    TrainOptions t;
    t.config = options.config;
    t.config.featureDim = train->featureDim();
    t.dropoutMasks = options.config.dropoutMasks; // fine-tuning too, whatever its source used
    t.recipe.epochs = options.epochs;
    t.recipe.warmupEpochs = std::min(t.recipe.warmupEpochs, options.epochs);
    t.recipe.seed = seed;
    t.recipe.batchSize = options.batchSize;
    t.validateEvery = options.validateEvery;
    t.outDir = bundle;
    t.initBundle = m.fromHand ? handBundle : QString();
    t.data = {{QStringLiteral("dataset"), ds->root}, {QStringLiteral("domain"), m.domain},
              {QStringLiteral("split"), m.domain + QStringLiteral("_train")},
              {QStringLiteral("experiment"), QStringLiteral("transfer")}};
    if (auto ok = ensureTrained(*train, &*val, ds->vocabulary, t, what, log, cancel); !ok)
        return Error{ok.error()};
    auto scores = scoreBundle(bundle, *ds, QStringLiteral("robot_test"), cancel);
    if (!scores)
        return Error{scores.error()};
    log(QStringLiteral("%1 on robot_test: Edit %2 F1@50 %3 Acc %4").arg(what).arg(scores->edit, 0, 'f', 2).arg(scores->f1[2], 0, 'f', 2).arg(scores->accuracy, 0, 'f', 2));
    auto trained = ModelBundle::read(bundle);
    if (!trained)
        return Error{trained.error()};
    QJsonObject record = runKey(options, run);
    record.insert(QStringLiteral("experiment"), QStringLiteral("transfer"));
    record.insert(QStringLiteral("index"), index);
    record.insert(QStringLiteral("method"), m.name);
    record.insert(QStringLiteral("bundle"), bundle);
    record.insert(QStringLiteral("model_sha256"), trained->sha256(QStringLiteral("model.pt")));
    record.insert(QStringLiteral("command"), command);
    record.insert(QStringLiteral("scores"), scores->toJson());
    if (!options.vlmEndpoint.isEmpty() && m.fromHand) {
        VlmOptions vlmOptions;
        vlmOptions.model = options.vlmModel;
        vlmOptions.cacheDir = out.filePath(QStringLiteral("vlm-cache"));
        auto backend = makeVlmBackend(options.vlmEndpoint, vlmOptions, ds->vocabulary);
        if (!backend)
            return Error{backend.error()};
        auto corrected = evaluateWithVlm(bundle, *ds, **backend);
        if (!corrected)
            return Error{corrected.error()};
        log(QStringLiteral("+ VLM, seed %1 on robot_test: Edit %2 F1@50 %3 Acc %4 (%5)")
                .arg(seed).arg(corrected->edit, 0, 'f', 2).arg(corrected->f1[2], 0, 'f', 2).arg(corrected->accuracy, 0, 'f', 2).arg((*backend)->describe()));
        record.insert(QStringLiteral("vlm"), QJsonObject{
            {QStringLiteral("method"), QStringLiteral("+ VLM") + ((*backend)->needsImages() ? QString() : QStringLiteral(" (simulated)"))},
            {QStringLiteral("describe"), (*backend)->describe()},
            {QStringLiteral("scores"), corrected->toJson()},
            {QStringLiteral("command"), QStringLiteral("xtas predict --model %1 --data %2 --split robot_test --out PRED && "
                                                       "xtas vlm --data %2 --pred PRED --split robot_test --endpoint %3 --accept edit-safe --out VLM")
                                            .arg(bundle, ds->root, options.vlmEndpoint)}});
    }
    return writeFileAtomically(runFile(out, run.name), QJsonDocument(record).toJson(QJsonDocument::Indented));
}

Expected<TransferReport> runTransferExperiment(const TransferOptions &options, const std::function<void(const QString &)> &log,
                                               const std::atomic<bool> *cancel)
{
    const ExperimentPlan plan = transferPlan(options);
    for (int i = 0; i < int(plan.runs.size()); ++i)
        if (auto ok = runTransferRun(options, i, log, cancel); !ok)
            return Error{ok.error()};
    return collectTransferExperiment(options);
}

Expected<TransferReport> collectTransferExperiment(const TransferOptions &options)
{
    auto ds = Dataset::open(options.dataset);
    if (!ds)
        return Error{ds.error()};
    const QDir out(options.outDir);
    const std::vector<RunSpec> runs = transferRuns(options);
    std::map<QString, QJsonObject> records;
    QStringList missing;
    for (std::size_t i = 0; i < runs.size(); ++i) {
        const RunSpec &run = runs[i];
        const QString path = runFile(out, run.name);
        const RunRecord record = finishedRunRecord(path, runKey(options, run), out.filePath(QStringLiteral("bundles/%1").arg(run.name)));
        if (!record.problem.isEmpty()) {
            missing << QStringLiteral("%1 (run %2: %3)").arg(run.name).arg(i).arg(record.problem);
            continue;
        }
        const QJsonObject &o = record.json;
        if (!options.vlmEndpoint.isEmpty() && run.method->fromHand && !o.value(QStringLiteral("vlm")).isObject()) {
            missing << QStringLiteral("%1 (run %2: %3 has no + VLM scores)").arg(run.name).arg(i).arg(path);
            continue;
        }
        records.emplace(run.name, o);
    }
    if (!missing.isEmpty())
        return makeError(QStringLiteral("%1: %2 of %3 runs of the transfer experiment have not finished: %4. Run them (xtas experiment transfer ... "
                                        "--run-index I, the same options), or look at %5 for a cluster's logs")
                             .arg(options.outDir).arg(missing.size()).arg(runs.size()).arg(missing.join(QStringLiteral(", ")), out.filePath(QStringLiteral("logs"))));

    TransferReport report;
    for (const Method &m : kMethods)
        report.rows.push_back({m.name, {}, {}, {}});
    QString vlmDescription;
    for (const std::uint64_t seed : options.seeds)
        for (std::size_t r = 0; r < std::size(kMethods); ++r) {
            const QJsonObject &o = records.at(QStringLiteral("%1_s%2").arg(kMethods[r].key).arg(seed));
            TransferRow &row = report.rows[r];
            row.perSeed.push_back(SegmentationScores::fromJson(o.value(QStringLiteral("scores")).toObject()));
            row.bundles.push_back(o.value(QStringLiteral("bundle")).toString());
            row.commands.push_back(o.value(QStringLiteral("command")).toString());
            if (!options.vlmEndpoint.isEmpty() && kMethods[r].fromHand) {
                const QJsonObject v = o.value(QStringLiteral("vlm")).toObject();
                if (report.rows.size() == std::size(kMethods))
                    report.rows.push_back({v.value(QStringLiteral("method")).toString(), {}, {}, {}});
                vlmDescription = v.value(QStringLiteral("describe")).toString();
                TransferRow &vlmRow = report.rows.back();
                vlmRow.perSeed.push_back(SegmentationScores::fromJson(v.value(QStringLiteral("scores")).toObject()));
                vlmRow.bundles.push_back(o.value(QStringLiteral("bundle")).toString());
                vlmRow.commands.push_back(v.value(QStringLiteral("command")).toString());
            }
        }
    const bool vlm = !options.vlmEndpoint.isEmpty();

    // Reports.
    QStringList seedList;
    for (std::uint64_t s : options.seeds)
        seedList.append(QString::number(s));
    const bool synthetic = ds->metadata.value(QStringLiteral("synthetic")).toBool();
    QString md = QStringLiteral("# Human-to-robot transfer (robot test split)\n\n");
    const bool fastMasks = options.config.dropoutMasks != ModelConfig().dropoutMasks;
    md += QStringLiteral("Dataset: `%1`%2. Seeds %3, %4, %5%6, mean +- sample std over seeds.\n\n")
              .arg(ds->root, synthetic ? QStringLiteral(" (**synthetic data**, `xtas synth`)") : QString(), seedList.join(QStringLiteral(", ")))
              .arg(counted(options.epochs, QStringLiteral("epoch"))).arg(options.config.arch,
                                       fastMasks ? QStringLiteral(" with `--dropout-masks %1`").arg(options.config.dropoutMasks) : QString());
    if (vlm)
        md += QStringLiteral("The + VLM row: %1; edit-safe acceptance (an audit rule that uses the ground truth).\n\n").arg(vlmDescription);
    md += QStringLiteral("| Method | Edit | F1@10 | F1@25 | F1@50 | Acc |\n|---|---|---|---|---|---|\n");
    QString csv = QStringLiteral("method,seed,edit,f1_10,f1_25,f1_50,acc\n");
    QJsonArray rowsJson;
    for (const TransferRow &row : report.rows) {
        md += QStringLiteral("| %1 |").arg(row.method);
        QJsonObject meanJson, stdJson;
        const QStringList keys{QStringLiteral("edit"), QStringLiteral("f1_10"), QStringLiteral("f1_25"), QStringLiteral("f1_50"), QStringLiteral("acc")};
        for (int c = 0; c < 5; ++c) {
            std::vector<double> values;
            for (const SegmentationScores &s : row.perSeed)
                values.push_back(columns(s)[std::size_t(c)]);
            const MeanStd ms = meanStd(values);
            md += QStringLiteral(" %1 +- %2 |").arg(ms.mean, 0, 'f', 2).arg(ms.std, 0, 'f', 2);
            meanJson.insert(keys[c], ms.mean);
            stdJson.insert(keys[c], ms.std);
        }
        md += QLatin1Char('\n');
        QJsonArray seeds;
        for (std::size_t i = 0; i < row.perSeed.size(); ++i) {
            const std::vector<double> v = columns(row.perSeed[i]);
            csv += QStringLiteral("%1,%2,%3,%4,%5,%6,%7\n").arg(row.method).arg(options.seeds[i]).arg(v[0], 0, 'f', 4)
                       .arg(v[1], 0, 'f', 4).arg(v[2], 0, 'f', 4).arg(v[3], 0, 'f', 4).arg(v[4], 0, 'f', 4);
            QJsonObject o = row.perSeed[i].toJson();
            o.insert(QStringLiteral("seed"), double(options.seeds[i]));
            o.insert(QStringLiteral("bundle"), row.bundles[i]);
            o.insert(QStringLiteral("command"), row.commands[i]);
            seeds.append(o);
        }
        rowsJson.append(QJsonObject{{QStringLiteral("method"), row.method}, {QStringLiteral("mean"), meanJson},
                                    {QStringLiteral("std"), stdJson}, {QStringLiteral("seeds"), seeds}});
    }
    md += QStringLiteral("\nProduced by:\n\n```\n%1\n```\n\nEach run (then `xtas eval --model BUNDLE --data %2 --split robot_test`):\n\n```\n")
              .arg(options.commandLine, ds->root);
    for (const TransferRow &row : report.rows)
        for (const QString &c : row.commands)
            md += c + QLatin1Char('\n');
    md += QStringLiteral("```\n");
    const QJsonObject root{{QStringLiteral("experiment"), QStringLiteral("transfer")},
                           {QStringLiteral("dataset"), ds->root},
                           {QStringLiteral("synthetic"), synthetic},
                           {QStringLiteral("epochs"), options.epochs},
                           {QStringLiteral("config"), options.config.toJson()},
                           {QStringLiteral("command"), options.commandLine},
                           {QStringLiteral("test_split"), QStringLiteral("robot_test")},
                           {QStringLiteral("vlm"), vlm ? QJsonValue(vlmDescription) : QJsonValue()},
                           {QStringLiteral("rows"), rowsJson}};
    report.markdown = md;
    report.csv = csv;
    report.json = QJsonDocument(root).toJson(QJsonDocument::Indented);
    for (const auto &[name, bytes] : {std::pair{QStringLiteral("transfer.md"), md.toUtf8()},
                                      {QStringLiteral("transfer.csv"), csv.toUtf8()},
                                      {QStringLiteral("transfer.json"), report.json}})
        if (auto ok = writeFileAtomically(out.filePath(name), bytes); !ok)
            return Error{ok.error()};
    return report;
}

} // namespace xtas
