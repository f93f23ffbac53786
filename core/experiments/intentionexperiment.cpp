#include "experiments/intentionexperiment.h"

#include "common/atomicfile.h"
#include "common/chart.h"
#include "common/counted.h"
#include "common/textio.h"
#include "data/dataset.h"
#include "eval/seedstats.h"
#include "experiments/trainedbundle.h"
#include "intent/anticipation.h"
#include "intent/taskmodel.h"
#include "ml/bundlecalibration.h"
#include "ml/intentinference.h"
#include "ml/splitinference.h"
#include "ml/trainingset.h"

#include <QCryptographicHash>
#include <QDir>
#include <QJsonArray>
#include <QJsonDocument>

#include <cmath>
#include <map>
#include <optional>

namespace xtas {

namespace {

const std::vector<int> kNextTargets{50, 60, 70, 80, 90, 95};
constexpr double kAlpha = 0.1; // main level of the next-action sets and of the bundle's frame sets

struct SeedResult {
    std::uint64_t seed = 0;
    SegmentationScores offline, causal, causalPost;
    QJsonObject anticipation;
    std::vector<std::pair<double, double>> curve; // per kNextTargets: coverage %, mean size
    std::vector<double> leads;                    // seconds
};

SegmentationScores scoreTraces(const std::vector<StreamTrace> &traces, const Vocabulary &vocabulary)
{
    MetricAccumulator metrics(vocabulary.backgroundMask());
    for (const StreamTrace &trace : traces) {
        FrameLabels labels;
        for (const LiveFrame &f : trace.frames)
            labels.push_back(f.action);
        (void)metrics.add(labels, trace.truth, trace.stream);
    }
    return metrics.scores();
}

QString cell(const std::vector<double> &values, int digits = 2)
{
    const MeanStd m = meanStd(values);
    return QStringLiteral("%1 +- %2").arg(m.mean, 0, 'f', digits).arg(m.std, 0, 'f', digits);
}

double at(const QJsonObject &o, const QStringList &path)
{
    QJsonValue v = o;
    for (const QString &k : path)
        v = v.toObject().value(k);
    return v.toDouble();
}

// The kinds of run, in the order of a seed's runs within a wave.
enum class Kind { Hand, CausalHand, Offline, Causal };

struct KindInfo {
    Kind kind;
    QString key, name, domain;
    bool causal;
    int wave;      // 0: pretraining, 1: fine-tuning
    Kind init;     // the run it starts from (wave 1)
    bool offline;  // trained here only without --transfer
};

const KindInfo kKinds[] = {
    {Kind::Hand, QStringLiteral("hand_only"), QStringLiteral("Hand-Only"), QStringLiteral("hand"), false, 0, Kind::Hand, true},
    {Kind::CausalHand, QStringLiteral("causal_hand"), QStringLiteral("causal Hand-Only"), QStringLiteral("hand"), true, 0, Kind::CausalHand, false},
    {Kind::Offline, QStringLiteral("human_to_robot"), QStringLiteral("Human-to-Robot"), QStringLiteral("robot"), false, 1, Kind::Hand, true},
    {Kind::Causal, QStringLiteral("causal_h2r"), QStringLiteral("causal Human-to-Robot"), QStringLiteral("robot"), true, 1, Kind::CausalHand, false},
};

const KindInfo &info(Kind k)
{
    for (const KindInfo &i : kKinds)
        if (i.kind == k)
            return i;
    return kKinds[0];
}

struct RunSpec {
    const KindInfo *kind = nullptr;
    std::uint64_t seed = 0;
    QString name;
};

QString runName(Kind k, std::uint64_t seed) { return QStringLiteral("%1_s%2").arg(info(k).key).arg(seed); }

// Wave by wave, seed by seed, so that a wave is a contiguous index range (one job array).
std::vector<RunSpec> intentionRuns(const IntentionOptions &options)
{
    std::vector<RunSpec> runs;
    for (int wave = 0; wave < 2; ++wave)
        for (const std::uint64_t seed : options.seeds)
            for (const KindInfo &k : kKinds)
                if (k.wave == wave && (!k.offline || options.transferDir.isEmpty()))
                    runs.push_back({&k, seed, runName(k.kind, seed)});
    return runs;
}

QString bundlePath(const IntentionOptions &options, Kind k, std::uint64_t seed)
{
    return QDir(options.outDir).filePath(QStringLiteral("bundles/%1").arg(runName(k, seed)));
}

// Empty when the transfer study's offline bundle was trained as this experiment's runs are (MS-TCN++,
// as many epochs, the same dropout masks, one video per step), so the price of going online compares
// like with like; else why not.
QString offlineMismatch(const ModelBundle &b, const IntentionOptions &options)
{
    const int batch = TrainRecipe().batchSize;
    if (b.config.arch == QLatin1String("mstcnpp") && b.recipe.epochs == options.epochs && b.config.dropoutMasks == options.dropoutMasks &&
        b.recipe.batchSize == batch)
        return QString();
    return QStringLiteral("%1 was trained as %2 for %3 with %4 dropout masks and batch %5, this experiment trains mstcnpp for %6 with %7 "
                          "ones and batch %8: run the transfer study with the same --arch, --epochs, --dropout-masks and --batch, or leave "
                          "out --transfer")
        .arg(b.folder, b.config.arch, counted(b.recipe.epochs, QStringLiteral("epoch")), b.config.dropoutMasks).arg(b.recipe.batchSize)
        .arg(counted(options.epochs, QStringLiteral("epoch")), options.dropoutMasks).arg(batch);
}

// The offline Human-to-Robot model: from the transfer study or trained here.
QString offlineBundle(const IntentionOptions &options, std::uint64_t seed)
{
    if (options.transferDir.isEmpty())
        return bundlePath(options, Kind::Offline, seed);
    return QDir(options.transferDir).filePath(QStringLiteral("bundles/%1").arg(runName(Kind::Offline, seed)));
}

QString runFile(const IntentionOptions &options, const QString &name) { return QDir(options.outDir).filePath(QStringLiteral("runs/%1.json").arg(name)); }

// What a run file must say to belong to these options.
QJsonObject runKey(const IntentionOptions &options, const RunSpec &run)
{
    return {{QStringLiteral("run"), run.name},
            {QStringLiteral("seed"), double(run.seed)},
            {QStringLiteral("epochs"), options.epochs},
            {QStringLiteral("transfer"), options.transferDir},
            {QStringLiteral("dropout_masks"), options.dropoutMasks}};
}

// The task model's identity: a run scored with another one (robot_train's labels changed) is stale.
QString taskHash(const TaskModel &task)
{
    return QString::fromLatin1(QCryptographicHash::hash(QJsonDocument(task.toJson()).toJson(QJsonDocument::Compact), QCryptographicHash::Sha256).toHex());
}

// The causal model: calibrated, then streamed over robot_test and robot_cal with the task model.
Expected<QJsonObject> scoreCausal(const QString &causal, const Dataset &ds, const TaskModel &task, const std::atomic<bool> *cancel, SeedResult *r)
{
    // Calibrate the causal model (its sets feed the step sets and the alerts).
    auto model = Segmenter::load(causal);
    if (!model)
        return Error{model.error()};
    auto calibrated = calibrateBundle(*model, ds, QStringLiteral("robot_val"), QStringLiteral("robot_cal"), Alpha{1, 10});
    if (!calibrated)
        return Error{calibrated.error()};
    ModelBundle bundle = model->bundle();
    bundle.calibration = calibrated->json;
    if (auto ok = bundle.writeJson(); !ok)
        return Error{ok.error()};
    model = Segmenter::load(causal);
    if (!model)
        return Error{model.error()};
    auto calibration = intentCalibration(model->bundle(), ds.vocabulary.size());
    if (!calibration)
        return Error{calibration.error()};
    const std::vector<StreamRef> testRefs = ds.streamsInSplit(QStringLiteral("robot_test"));
    const IntentOptions io = defaultIntentOptions(model->bundle(), *calibration, ds.stream(testRefs.front()).fps.value());
    auto test = traceSplit(*model, ds, QStringLiteral("robot_test"), task, *calibration, io, true, cancel);
    auto cal = test ? traceSplit(*model, ds, QStringLiteral("robot_cal"), task, *calibration, io, true, cancel) : Expected<std::vector<StreamTrace>>(Error{test.error()});
    IntentOptions post = io;
    post.postProcess = true;
    auto testPost = cal ? traceSplit(*model, ds, QStringLiteral("robot_test"), task, *calibration, post, true, cancel)
                        : Expected<std::vector<StreamTrace>>(Error{cal.error()});
    if (!testPost)
        return Error{testPost.error()};
    r->causal = scoreTraces(*test, ds.vocabulary);
    r->causalPost = scoreTraces(*testPost, ds.vocabulary);
    AnticipationOptions ao;
    ao.alpha = Alpha{1, 10};
    ao.confirmFrames = io.mistakes.minFrames;
    const std::optional<ConformalThresholds> next = calibrateNextAction(*cal, ao);
    r->anticipation = evaluateAnticipation(task, *test, ao, next, frameScores(*cal));
    for (int target : kNextTargets) {
        AnticipationOptions level = ao;
        level.alpha = Alpha::fromTargetPercent(target);
        const std::optional<ConformalThresholds> q = calibrateNextAction(*cal, level);
        r->curve.push_back(q ? nextActionSetCoverage(*test, q->qGlobal, ao.tauSeconds) : std::make_pair(0.0, 0.0));
    }
    r->leads = earlyIntention(task, *test, next ? std::optional<double>(next->qGlobal) : std::nullopt).leadSeconds;
    QJsonArray curve, leads;
    for (std::size_t k = 0; k < kNextTargets.size(); ++k)
        curve.append(QJsonObject{{QStringLiteral("target"), kNextTargets[k]},
                                 {QStringLiteral("coverage"), r->curve[k].first},
                                 {QStringLiteral("set_size"), r->curve[k].second}});
    for (double s : r->leads)
        leads.append(s);
    return QJsonObject{{QStringLiteral("causal"), r->causal.toJson()},
                       {QStringLiteral("causal_post_processed"), r->causalPost.toJson()},
                       {QStringLiteral("anticipation"), r->anticipation},
                       {QStringLiteral("next_action_coverage"), curve},
                       {QStringLiteral("leads"), leads}};
}

} // namespace

ExperimentPlan intentionPlan(const IntentionOptions &options)
{
    ExperimentPlan plan;
    plan.experiment = QStringLiteral("intention");
    const std::vector<RunSpec> runs = intentionRuns(options);
    for (const RunSpec &r : runs) {
        PlannedRun p{r.name, QStringLiteral("%1, seed %2").arg(r.kind->name).arg(r.seed), {}};
        if (r.kind->wave == 1)
            for (std::size_t i = 0; i < runs.size(); ++i)
                if (runs[i].seed == r.seed && runs[i].kind->kind == r.kind->init)
                    p.after.push_back(int(i));
        plan.runs.push_back(p);
    }
    return plan;
}

Expected<void> runIntentionRun(const IntentionOptions &options, int index, const std::function<void(const QString &)> &log,
                               const std::atomic<bool> *cancel)
{
    const std::vector<RunSpec> runs = intentionRuns(options);
    if (index < 0 || std::size_t(index) >= runs.size())
        return makeError(QStringLiteral("--run-index %1: the intention experiment has runs 0 to %2").arg(index).arg(int(runs.size()) - 1));
    const RunSpec &run = runs[std::size_t(index)];
    const KindInfo &k = *run.kind;
    const std::uint64_t seed = run.seed;
    auto ds = Dataset::open(options.dataset);
    if (!ds)
        return Error{ds.error()};
    // What the scoring needs, checked before any training: the splits and the task model.
    for (const QString &split : {QStringLiteral("robot_test"), QStringLiteral("robot_cal")})
        if (ds->streamsInSplit(split).empty())
            return makeError(QStringLiteral("%1: the split \"%2\" has no streams").arg(ds->root, split));
    auto task = learnTaskModel(*ds, {QStringLiteral("robot_train")});
    if (!task)
        return Error{task.error()};
    auto train = loadTrainingSet(*ds, k.domain + QStringLiteral("_train"));
    if (!train)
        return Error{train.error()};
    auto val = loadTrainingSet(*ds, k.domain + QStringLiteral("_val"));
    if (!val)
        return Error{val.error()};
    const QDir out(options.outDir);
    if (!QDir().mkpath(out.filePath(QStringLiteral("runs"))) || !QDir().mkpath(out.filePath(QStringLiteral("bundles"))))
        return makeError(QStringLiteral("%1: cannot create the folders runs and bundles").arg(options.outDir));

    const QString what = QStringLiteral("%1, seed %2").arg(k.name).arg(seed);
    const QString bundle = bundlePath(options, k.kind, seed);
    const QString init = k.wave == 1 ? bundlePath(options, k.init, seed) : QString();
    if (!init.isEmpty())
        if (const QString problem = weightsProblem(init); !problem.isEmpty()) {
            int needed = 0;
            while (std::size_t(needed) < runs.size() && runs[std::size_t(needed)].name != runName(k.init, seed))
                ++needed;
            return makeError(QStringLiteral("%1 needs the finished %2 run of seed %3 (%4, run %5) first; %6: %7")
                                 .arg(what, info(k.init).name).arg(seed).arg(runName(k.init, seed)).arg(needed).arg(init, problem));
        }
    const QString offline = offlineBundle(options, seed);
    // Refused before any training, in every run: the offline bundle of another recipe (one not
    // there yet is waited for by the causal run below).
    if (!options.transferDir.isEmpty())
        if (auto b = ModelBundle::read(offline))
            if (const QString why = offlineMismatch(*b, options); !why.isEmpty())
                return makeError(why);
    if (k.kind == Kind::Causal && !options.transferDir.isEmpty())
        if (const QString problem = weightsProblem(offline); !problem.isEmpty())
            return makeError(QStringLiteral("%1: no finished Human-to-Robot bundle of seed %2 in the transfer folder (%3)").arg(offline).arg(seed).arg(problem));

    const QString masks = options.dropoutMasks != ModelConfig().dropoutMasks ? QStringLiteral(" --dropout-masks ") + options.dropoutMasks : QString();
    QStringList commands{QStringLiteral("xtas train --data %1 --domain %2 --split train --val val%3 --epochs %4 --seed %5%6 --out %7")
                             .arg(ds->root, k.domain, k.causal && init.isEmpty() ? QStringLiteral(" --causal") : QString()).arg(options.epochs).arg(seed)
                             .arg(masks + (init.isEmpty() ? QString() : QStringLiteral(" --init ") + init), bundle)};
    TrainOptions t;
    t.config = ModelConfig::defaults(QStringLiteral("mstcnpp"));
    t.config.featureDim = train->featureDim();
    t.causal = k.causal;
    t.recipe.epochs = options.epochs;
    t.recipe.warmupEpochs = std::min(t.recipe.warmupEpochs, options.epochs);
    t.recipe.seed = seed;
    t.outDir = bundle;
    t.initBundle = init;
    t.dropoutMasks = options.dropoutMasks; // fine-tuning too, whatever its source used
    t.data = {{QStringLiteral("dataset"), ds->root}, {QStringLiteral("experiment"), QStringLiteral("intention")}};
    if (auto ok = ensureTrained(*train, &*val, ds->vocabulary, t, what, log, cancel); !ok)
        return Error{ok.error()};

    QJsonObject record = runKey(options, run);
    record.insert(QStringLiteral("experiment"), QStringLiteral("intention"));
    record.insert(QStringLiteral("index"), index);
    record.insert(QStringLiteral("what"), what);
    record.insert(QStringLiteral("bundle"), bundle);
    if (k.kind == Kind::Offline) {
        auto scores = scoreBundle(bundle, *ds, QStringLiteral("robot_test"), cancel);
        if (!scores)
            return Error{scores.error()};
        log(QStringLiteral("%1 on robot_test: Edit %2 Acc %3").arg(what).arg(scores->edit, 0, 'f', 2).arg(scores->accuracy, 0, 'f', 2));
        record.insert(QStringLiteral("offline"), scores->toJson());
    }
    if (k.kind == Kind::Causal) {
        log(QStringLiteral("seed %1: scoring on robot_test").arg(seed));
        SeedResult r;
        auto scored = scoreCausal(bundle, *ds, *task, cancel, &r);
        if (!scored)
            return Error{scored.error()};
        for (auto it = scored->begin(); it != scored->end(); ++it)
            record.insert(it.key(), it.value());
        const QString taskPath = out.filePath(QStringLiteral("TASK.json"));
        commands << QStringLiteral("xtas calibrate --model %1 --data %2 --val robot_val --cal robot_cal --alpha 0.1").arg(bundle, ds->root)
                 << QStringLiteral("xtas eval --model %1 --data %2 --split robot_test").arg(offline, ds->root)
                 << QStringLiteral("xtas eval --model %1 --data %2 --split robot_test").arg(bundle, ds->root)
                 << QStringLiteral("xtas anticipate --model %1 --task %2 --data %3 --split robot_test --cal robot_cal --causal [--post-process]")
                        .arg(bundle, taskPath, ds->root);
        record.insert(QStringLiteral("task_sha256"), taskHash(*task));
        QString line = QStringLiteral("seed %1: causal Edit %2 Acc %3; + post-processing Edit %4 Acc %5; next top-1 %6")
                           .arg(seed).arg(r.causal.edit, 0, 'f', 2).arg(r.causal.accuracy, 0, 'f', 2).arg(r.causalPost.edit, 0, 'f', 2)
                           .arg(r.causalPost.accuracy, 0, 'f', 2).arg(at(r.anticipation, {QStringLiteral("next_action"), QStringLiteral("top1")}), 0, 'f', 1);
        // With --transfer the offline model is no run of this plan: scored here, its weights recorded.
        if (!options.transferDir.isEmpty()) {
            auto scores = scoreBundle(offline, *ds, QStringLiteral("robot_test"), cancel);
            if (!scores)
                return Error{scores.error()};
            auto b = ModelBundle::read(offline);
            if (!b)
                return Error{b.error()};
            record.insert(QStringLiteral("offline"), scores->toJson());
            record.insert(QStringLiteral("offline_bundle"), offline);
            record.insert(QStringLiteral("offline_sha256"), b->sha256(QStringLiteral("model.pt")));
            line += QStringLiteral("; offline Edit %1 Acc %2").arg(scores->edit, 0, 'f', 2).arg(scores->accuracy, 0, 'f', 2);
        }
        log(line);
    }
    // Read after scoring: the calibration rewrote model.json, never the weights.
    auto trained = ModelBundle::read(bundle);
    if (!trained)
        return Error{trained.error()};
    record.insert(QStringLiteral("model_sha256"), trained->sha256(QStringLiteral("model.pt")));
    record.insert(QStringLiteral("commands"), QJsonArray::fromStringList(commands));
    return writeFileAtomically(runFile(options, run.name), QJsonDocument(record).toJson(QJsonDocument::Indented));
}

Expected<IntentionReport> runIntentionExperiment(const IntentionOptions &options, const std::function<void(const QString &)> &log,
                                                 const std::atomic<bool> *cancel)
{
    const ExperimentPlan plan = intentionPlan(options);
    for (int i = 0; i < int(plan.runs.size()); ++i)
        if (auto ok = runIntentionRun(options, i, log, cancel); !ok)
            return Error{ok.error()};
    return collectIntentionExperiment(options);
}

Expected<IntentionReport> collectIntentionExperiment(const IntentionOptions &options)
{
    auto ds = Dataset::open(options.dataset);
    if (!ds)
        return Error{ds.error()};
    const QDir out(options.outDir);
    // Learned again (labels only, cheap): the file the report's commands name.
    auto task = learnTaskModel(*ds, {QStringLiteral("robot_train")});
    if (!task)
        return Error{task.error()};
    const QString taskSha = taskHash(*task);
    const std::vector<RunSpec> runs = intentionRuns(options);
    std::map<QString, QJsonObject> records;
    QStringList missing;
    for (std::size_t i = 0; i < runs.size(); ++i) {
        const RunSpec &run = runs[i];
        const QString path = runFile(options, run.name);
        const QString bundle = bundlePath(options, run.kind->kind, run.seed);
        const RunRecord record = finishedRunRecord(path, runKey(options, run), bundle);
        if (!record.problem.isEmpty()) {
            missing << QStringLiteral("%1 (run %2: %3)").arg(run.name).arg(i).arg(record.problem);
            continue;
        }
        const QJsonObject &o = record.json;
        const bool scoresOffline = run.kind->kind == Kind::Offline || (run.kind->kind == Kind::Causal && !options.transferDir.isEmpty());
        if ((scoresOffline && !o.value(QStringLiteral("offline")).isObject()) ||
            (run.kind->kind == Kind::Causal && !o.value(QStringLiteral("anticipation")).isObject())) {
            missing << QStringLiteral("%1 (run %2: %3 has no scores)").arg(run.name).arg(i).arg(path);
            continue;
        }
        if (run.kind->kind == Kind::Causal && o.value(QStringLiteral("task_sha256")).toString() != taskSha) {
            missing << QStringLiteral("%1 (run %2: %3 was scored with another task model; the labels of robot_train have changed since)").arg(run.name).arg(i).arg(path);
            continue;
        }
        if (run.kind->kind == Kind::Causal && !options.transferDir.isEmpty()) {
            const QString offline = offlineBundle(options, run.seed);
            if (const QString problem = weightsProblem(offline, o.value(QStringLiteral("offline_sha256")).toString()); !problem.isEmpty()) {
                missing << QStringLiteral("%1 (run %2: %3 does not describe the offline weights in %4 now; %5)").arg(run.name).arg(i).arg(path, offline, problem);
                continue;
            }
        }
        records.emplace(run.name, o);
    }
    if (!missing.isEmpty())
        return makeError(QStringLiteral("%1: %2 of %3 runs of the intention experiment have not finished: %4. Run them (xtas experiment intention ... "
                                        "--run-index I, the same options), or look at %5 for a cluster's logs")
                             .arg(options.outDir).arg(missing.size()).arg(runs.size()).arg(missing.join(QStringLiteral(", ")), out.filePath(QStringLiteral("logs"))));

    const QString taskPath = out.filePath(QStringLiteral("TASK.json"));
    if (auto ok = task->write(taskPath); !ok)
        return Error{ok.error()};
    QStringList commands{QStringLiteral("xtas task learn --data %1 --split robot_train --out %2").arg(ds->root, taskPath)};
    std::vector<SeedResult> results;
    for (const std::uint64_t seed : options.seeds) {
        for (const Kind k : {Kind::Hand, Kind::Offline, Kind::CausalHand, Kind::Causal})
            if (const auto it = records.find(runName(k, seed)); it != records.end())
                for (const QJsonValue &c : it->second.value(QStringLiteral("commands")).toArray())
                    commands << c.toString();
        const QJsonObject &causal = records.at(runName(Kind::Causal, seed));
        const QJsonObject &offline = options.transferDir.isEmpty() ? records.at(runName(Kind::Offline, seed)) : causal;
        SeedResult r;
        r.seed = seed;
        r.offline = SegmentationScores::fromJson(offline.value(QStringLiteral("offline")).toObject());
        r.causal = SegmentationScores::fromJson(causal.value(QStringLiteral("causal")).toObject());
        r.causalPost = SegmentationScores::fromJson(causal.value(QStringLiteral("causal_post_processed")).toObject());
        r.anticipation = causal.value(QStringLiteral("anticipation")).toObject();
        for (const QJsonValue &v : causal.value(QStringLiteral("next_action_coverage")).toArray())
            r.curve.emplace_back(v.toObject().value(QStringLiteral("coverage")).toDouble(), v.toObject().value(QStringLiteral("set_size")).toDouble());
        r.curve.resize(kNextTargets.size(), {0.0, 0.0});
        for (const QJsonValue &v : causal.value(QStringLiteral("leads")).toArray())
            r.leads.push_back(v.toDouble());
        results.push_back(std::move(r));
    }

    // Reports.
    QStringList seedList;
    for (std::uint64_t s : options.seeds)
        seedList << QString::number(s);
    const bool synthetic = ds->metadata.value(QStringLiteral("synthetic")).toBool();
    QString md = QStringLiteral("# Intention prediction, online (robot test split)\n\n");
    md += QStringLiteral("Dataset: `%1`%2. Seeds %3, %4 per run, MS-TCN++ 4x14x64 pretrained on hands and fine-tuned on the robot "
                         "training split%6; mean +- sample std over seeds. Produced by:\n\n```\n%5\n```\n\n")
              .arg(ds->root, synthetic ? QStringLiteral(" (**synthetic data**, `xtas synth`)") : QString(), seedList.join(QStringLiteral(", ")))
              .arg(counted(options.epochs, QStringLiteral("epoch"))).arg(options.commandLine)
              .arg(options.dropoutMasks != ModelConfig().dropoutMasks ? QStringLiteral(", trained with `--dropout-masks %1`").arg(options.dropoutMasks) : QString());
    md += QStringLiteral("## The price of going online\n\n| Model | Acc | Edit | F1@10 | F1@25 | F1@50 |\n|---|---|---|---|---|---|\n");
    QString csv = QStringLiteral("part,method,seed,metric,value\n");
    const auto segRow = [&](const QString &name, const std::function<const SegmentationScores &(const SeedResult &)> &pick) {
        std::vector<double> acc, edit, f10, f25, f50;
        for (const SeedResult &r : results) {
            const SegmentationScores &s = pick(r);
            acc.push_back(s.accuracy);
            edit.push_back(s.edit);
            f10.push_back(s.f1[0]);
            f25.push_back(s.f1[1]);
            f50.push_back(s.f1[2]);
            for (const auto &[metric, value] : {std::pair{"acc", s.accuracy}, {"edit", s.edit}, {"f1_10", s.f1[0]}, {"f1_25", s.f1[1]}, {"f1_50", s.f1[2]}})
                csv += QStringLiteral("segmentation,%1,%2,%3,%4\n").arg(name).arg(r.seed).arg(QLatin1String(metric)).arg(value, 0, 'f', 4);
        }
        md += QStringLiteral("| %1 | %2 | %3 | %4 | %5 | %6 |\n").arg(name, cell(acc), cell(edit), cell(f10), cell(f25), cell(f50));
    };
    segRow(QStringLiteral("Offline (centred convolutions)"), [](const SeedResult &r) -> const SegmentationScores & { return r.offline; });
    segRow(QStringLiteral("Causal"), [](const SeedResult &r) -> const SegmentationScores & { return r.causal; });
    segRow(QStringLiteral("Causal + OnlineTAS post-processing"), [](const SeedResult &r) -> const SegmentationScores & { return r.causalPost; });
    md += QStringLiteral("\nFor orientation, the literature on 50Salads: ASFormer drops from Edit 79.6 offline to 29.1 strictly online; OnlineTAS with "
                         "its post-processing reaches Edit 69.2, F1@50 62.8, Acc 76.7. Post-processing: the previous label is kept while the "
                         "frame's largest probability is below 0.9 and the segment is shorter than 1/16 of the longest training stream.\n\n");

    const auto series = [&](const QStringList &path) {
        std::vector<double> v;
        for (const SeedResult &r : results)
            v.push_back(at(r.anticipation, path));
        return v;
    };
    const QString n = QStringLiteral("next_action"), b = QStringLiteral("baselines");
    md += QStringLiteral("## Next action, 1 s before each true boundary\n\n| Method | top-1 | class-mean top-5 recall |\n|---|---|---|\n");
    md += QStringLiteral("| Causal model + task model | %1 | %2 |\n").arg(cell(series({n, QStringLiteral("top1")})), cell(series({n, QStringLiteral("top5_recall")})));
    md += QStringLiteral("| Most frequent successor of the current action | %1 | %2 |\n")
              .arg(cell(series({n, b, QStringLiteral("successor_frequency"), QStringLiteral("top1")})),
                   cell(series({n, b, QStringLiteral("successor_frequency"), QStringLiteral("top5_recall")})));
    md += QStringLiteral("| Uniform over allowed successors | %1 | %2 |\n\n")
              .arg(cell(series({n, b, QStringLiteral("uniform_successor"), QStringLiteral("top1")})),
                   cell(series({n, b, QStringLiteral("uniform_successor"), QStringLiteral("top5_recall")})));
    md += QStringLiteral("Conformal sets of the next action, calibrated on robot_cal at the same frames:\n\n| Target | coverage | mean set size |\n|---|---|---|\n");
    for (std::size_t i = 0; i < kNextTargets.size(); ++i) {
        std::vector<double> cov, size;
        for (const SeedResult &r : results) {
            cov.push_back(r.curve[i].first);
            size.push_back(r.curve[i].second);
        }
        md += QStringLiteral("| %1% | %2 | %3 |\n").arg(kNextTargets[i]).arg(cell(cov, 1), cell(size));
    }
    md += QStringLiteral("\n![Coverage of the next-action sets](intention_next_coverage.png)\n\n");

    md += QStringLiteral("## Long-term anticipation (MoC, %)\n\nObserve the first 20% or 30% of each stream (the causal model's labels), predict "
                         "the next 10-50%.\n\n| Observed | Method | 10% | 20% | 30% | 50% |\n|---|---|---|---|---|---|\n");
    for (const QString &a : {QStringLiteral("0.2"), QStringLiteral("0.3")})
        for (const auto &[key, name] : {std::pair{QStringLiteral("moc"), QStringLiteral("task model rolled forward")},
                                        {QStringLiteral("moc_baseline"), QStringLiteral("repeat the last label")},
                                        {QStringLiteral("moc_observed_truth"), QStringLiteral("rolled forward from the ground truth")}}) {
            md += QStringLiteral("| %1% | %2 |").arg(int(std::lround(a.toDouble() * 100))).arg(name);
            for (const QString &bb : {QStringLiteral("0.1"), QStringLiteral("0.2"), QStringLiteral("0.3"), QStringLiteral("0.5")})
                md += QStringLiteral(" %1 |").arg(cell(series({key, a, bb}), 1));
            md += QLatin1Char('\n');
        }
    const QString e = QStringLiteral("early_intention");
    md += QStringLiteral("\n## Early intention\n\nThe steps the operator may be in or about to start (the steps of the frame's conformal set; "
                         "during a pause, the steps of the next-action set), at 90% sets:\n\n| coverage | mean steps in the set | steps known "
                         "alone before they end | mean lead (s) |\n|---|---|---|---|\n");
    std::vector<double> reached = series({e, QStringLiteral("reached")});
    for (double &v : reached)
        v *= 100;
    md += QStringLiteral("| %1 | %2 | %3% | %4 |\n\n").arg(cell(series({e, QStringLiteral("coverage")}), 1), cell(series({e, QStringLiteral("set_size")})),
                                                       cell(reached, 0), cell(series({e, QStringLiteral("mean_lead_seconds")})));
    md += QStringLiteral("A positive lead means the set was that step alone before the step started; negative, that long after its start.\n\n"
                         "![Lead times of early intention](intention_lead.png)\n\n");
    const QString aci = QStringLiteral("aci");
    md += QStringLiteral("## Adaptive conformal inference\n\nFrame sets of the action now, the labels confirmed frame by frame (alpha 0.1, gamma "
                         "0.005, all test streams in a row):\n\n| long-run miscoverage | bound on the distance to alpha | fixed split "
                         "conformal miscoverage | mean set size (adaptive / fixed) |\n|---|---|---|---|\n");
    md += QStringLiteral("| %1 | %2 | %3 | %4 / %5 |\n\n").arg(cell(series({aci, QStringLiteral("miscoverage")}), 4), cell(series({aci, QStringLiteral("bound")}), 4),
                                                           cell(series({aci, QStringLiteral("fixed_miscoverage")}), 4),
                                                           cell(series({aci, QStringLiteral("set_size")})), cell(series({aci, QStringLiteral("fixed_set_size")})));
    md += QStringLiteral("## Every run\n\n```\n%1\n```\n").arg(commands.join(QLatin1Char('\n')));

    // Plots.
    Chart coverage;
    coverage.title = QStringLiteral("Next-action sets: coverage at 1 s before a boundary");
    coverage.xLabel = QStringLiteral("target coverage 1 - alpha");
    coverage.yLabel = QStringLiteral("empirical coverage");
    coverage.xMin = 0.45;
    coverage.xMax = 1.0;
    coverage.yMin = 0.45;
    coverage.yMax = 1.0;
    coverage.diagonal = true;
    for (int t : kNextTargets)
        coverage.xTicks.emplace_back(t / 100.0, QStringLiteral("%1%").arg(t));
    static const QColor colors[] = {QColor(31, 119, 180), QColor(214, 39, 40), QColor(44, 160, 44), QColor(148, 103, 189)};
    for (std::size_t i = 0; i < results.size(); ++i) {
        ChartSeries s{QStringLiteral("seed %1").arg(results[i].seed), colors[i % 4], false, false, {}};
        for (std::size_t k = 0; k < kNextTargets.size(); ++k)
            s.points.emplace_back(kNextTargets[k] / 100.0, results[i].curve[k].first / 100.0);
        coverage.series.push_back(s);
    }
    if (auto ok = writeChart(coverage, out.filePath(QStringLiteral("intention_next_coverage"))); !ok)
        return Error{ok.error()};
    Chart lead;
    lead.title = QStringLiteral("Early intention: lead of the single-step set (all seeds)");
    lead.xLabel = QStringLiteral("seconds before the step starts (negative: after)");
    lead.yLabel = QStringLiteral("step occurrences");
    lead.xMin = -12;
    lead.xMax = 6;
    std::vector<int> bins(18, 0);
    for (const SeedResult &r : results)
        for (double s : r.leads)
            ++bins[std::size_t(std::clamp(int(std::floor(s)) + 12, 0, 17))];
    lead.yMax = std::max(1, *std::max_element(bins.begin(), bins.end())) * 1.1;
    ChartSeries hist{QStringLiteral("occurrences per second"), colors[0], false, true, {}};
    for (int i = 0; i < 18; ++i)
        hist.points.emplace_back(-12 + i + 0.5, bins[std::size_t(i)]);
    lead.series.push_back(hist);
    for (int x = -12; x <= 6; x += 2)
        lead.xTicks.emplace_back(x, QString::number(x));
    if (auto ok = writeChart(lead, out.filePath(QStringLiteral("intention_lead"))); !ok)
        return Error{ok.error()};

    QJsonArray seedsJson;
    for (const SeedResult &r : results) {
        QJsonArray curve;
        for (std::size_t k = 0; k < kNextTargets.size(); ++k)
            curve.append(QJsonObject{{QStringLiteral("target"), kNextTargets[k]},
                                     {QStringLiteral("coverage"), r.curve[k].first},
                                     {QStringLiteral("set_size"), r.curve[k].second}});
        seedsJson.append(QJsonObject{{QStringLiteral("seed"), double(r.seed)},
                                     {QStringLiteral("offline"), r.offline.toJson()},
                                     {QStringLiteral("causal"), r.causal.toJson()},
                                     {QStringLiteral("causal_post_processed"), r.causalPost.toJson()},
                                     {QStringLiteral("anticipation"), r.anticipation},
                                     {QStringLiteral("next_action_coverage"), curve}});
    }
    const QJsonObject root{{QStringLiteral("experiment"), QStringLiteral("intention")},
                           {QStringLiteral("dataset"), ds->root},
                           {QStringLiteral("synthetic"), synthetic},
                           {QStringLiteral("epochs"), options.epochs},
                           {QStringLiteral("alpha"), kAlpha},
                           {QStringLiteral("command"), options.commandLine},
                           {QStringLiteral("commands"), QJsonArray::fromStringList(commands)},
                           {QStringLiteral("seeds"), seedsJson}};
    IntentionReport report;
    report.markdown = md;
    report.csv = csv;
    report.json = QJsonDocument(root).toJson(QJsonDocument::Indented);
    for (const auto &[name, bytes] : {std::pair{QStringLiteral("intention.md"), md.toUtf8()},
                                      {QStringLiteral("intention.csv"), csv.toUtf8()},
                                      {QStringLiteral("intention.json"), report.json}})
        if (auto ok = writeFileAtomically(out.filePath(name), bytes); !ok)
            return Error{ok.error()};
    return report;
}

} // namespace xtas
