#include "cliutil.h"
#include "commands.h"

#include "common/counted.h"
#include "experiments/architectureexperiment.h"
#include "experiments/conformalexperiment.h"
#include "experiments/experimentplan.h"
#include "experiments/intentionexperiment.h"
#include "experiments/mistakesexperiment.h"
#include "experiments/parallelplanrunner.h"
#include "experiments/transferexperiment.h"
#include "ml/device.h"
#include "ml/trainer.h"

#include <QCoreApplication>
#include <QFileInfo>
#include <QThread>

#include <algorithm>
#include <functional>

namespace xtas::cli {

namespace {

// --seeds 42,123,456 into `seeds` (unchanged when the option is absent); a usage error otherwise.
std::optional<int> parseSeeds(const QCommandLineParser &parser, const QString &command, std::vector<std::uint64_t> *seeds)
{
    if (!parser.isSet(QStringLiteral("seeds")))
        return std::nullopt;
    seeds->clear();
    for (const QString &s : parser.value(QStringLiteral("seeds")).split(QLatin1Char(','), Qt::SkipEmptyParts)) {
        bool ok = false;
        const std::uint64_t seed = s.trimmed().toULongLong(&ok);
        if (!ok)
            return usageError(parser, command, QStringLiteral("--seeds: \"%1\" is not a seed").arg(s));
        // A seed's runs are named by it: twice would be one folder for two runs.
        if (std::find(seeds->begin(), seeds->end(), seed) != seeds->end())
            return usageError(parser, command, QStringLiteral("--seeds: %1 is given twice").arg(seed));
        seeds->push_back(seed);
    }
    if (seeds->empty())
        return usageError(parser, command, QStringLiteral("--seeds: no seed given"));
    return std::nullopt;
}

// --dropout-masks KIND, for the layers `which` names.
QCommandLineOption dropoutMasksOption(const QString &which)
{
    return {QStringLiteral("dropout-masks"), QStringLiteral("How training draws the dropout masks of %1: torch (default) or fast\n"
                                                            "(16-bit draws, several times cheaper on CPU; README, Benchmarks). Part of every\n"
                                                            "run's options: runs made with the other kind are trained again.").arg(which),
            QStringLiteral("KIND")};
}

// --dropout-masks torch|fast into `masks` (unchanged when the option is absent); a usage error otherwise.
std::optional<int> parseDropoutMasks(const QCommandLineParser &parser, const QString &command, QString *masks)
{
    if (!parser.isSet(QStringLiteral("dropout-masks")))
        return std::nullopt;
    const QString value = parser.value(QStringLiteral("dropout-masks"));
    if (value != QLatin1String("torch") && value != QLatin1String("fast"))
        return usageError(parser, command, QStringLiteral("--dropout-masks: expected torch or fast, got \"%1\"").arg(value));
    *masks = value;
    return std::nullopt;
}

// The canonical value of --dropout-masks: empty (left out) for the default.
QString masksArgument(const QString &masks) { return masks == ModelConfig().dropoutMasks ? QString() : masks; }

// --collect: the table on stdout, or which runs are missing (exit 1).
template <typename Report>
int printCollected(const Expected<Report> &report, const QString &cmd)
{
    if (!report) {
        err() << "xtas " << cmd << ": " << report.error() << "\n";
        err().flush();
        return 1;
    }
    out() << report->markdown;
    out().flush();
    return 0;
}

const auto logLine = [](const QString &line) {
    err() << line << "\n";
    err().flush();
};

// The cluster options of an experiment: --slurm DIR, --sbatch-option, --no-submit, --run-index, --collect DIR,
// and --jobs N for a local run.
void addClusterOptions(QCommandLineParser &parser)
{
    parser.addOption({QStringLiteral("jobs"), QStringLiteral("Local run: up to N runs of the plan at once, each a child process (this xtas with\n"
                                                             "--run-index I) with --threads T: --threads, or else cores / N (at least 1).\n"
                                                             "1 (default): every run in this process, one after another."),
                      QStringLiteral("N")});
    parser.addOption({QStringLiteral("slurm"), QStringLiteral("Write DIR/submit.sbatch (a Slurm job array, one task per run; later waves in\n"
                                                              "DIR/submit_2.sbatch ... after it) and submit it with sbatch (DIR is the --out folder)."),
                      QStringLiteral("DIR")});
    parser.addOption({QStringLiteral("sbatch-option"), QStringLiteral("One more #SBATCH line of the scripts (repeatable), e.g. --partition=gpu."), QStringLiteral("OPT")});
    parser.addOption({QStringLiteral("no-submit"), QStringLiteral("With --slurm: write the scripts, print the sbatch commands, submit nothing.")});
    parser.addOption({QStringLiteral("run-index"), QStringLiteral("Only run I of the plan (DIR/plan.json; what an array task runs), no table."), QStringLiteral("I")});
    parser.addOption({QStringLiteral("collect"), QStringLiteral("Only build the tables from the finished runs in DIR (as --out DIR); every missing or\n"
                                                                "unfinished run is named (exit 1)."), QStringLiteral("DIR")});
    parser.addOption(deviceOption());
}

struct ClusterMode {
    QString outDir;        // absolute
    QString slurmDir;      // set with --slurm
    QStringList sbatchOptions;
    bool noSubmit = false;
    int runIndex = -1;
    bool collect = false;
    int jobs = 1;          // --jobs: runs at a time, as child processes when > 1
};

// --out / --slurm / --collect name the folder (one of them, or the same one); --run-index goes with
// --out; --jobs with a local run, where N > 1 without --threads sets `threads` to cores / N (at
// least 1), the count each run uses and the report's command says. A usage error (2) otherwise.
std::optional<int> parseClusterMode(const QCommandLineParser &parser, const QString &cmd, int *threads, ClusterMode *mode)
{
    const QStringList dirs{QStringLiteral("out"), QStringLiteral("slurm"), QStringLiteral("collect")};
    QString dir;
    int given = 0;
    for (const QString &d : dirs)
        if (parser.isSet(d)) {
            const QString abs = QFileInfo(parser.value(d)).absoluteFilePath();
            if (!dir.isEmpty() && abs != dir)
                return usageError(parser, cmd, QStringLiteral("--out, --slurm and --collect name the same folder; got %1 and %2").arg(dir, abs));
            dir = abs;
            ++given;
        }
    if (dir.isEmpty())
        return usageError(parser, cmd, QStringLiteral("--out DIR (or --slurm DIR, --collect DIR) is required"));
    mode->outDir = dir;
    mode->collect = parser.isSet(QStringLiteral("collect"));
    mode->noSubmit = parser.isSet(QStringLiteral("no-submit"));
    mode->sbatchOptions = parser.values(QStringLiteral("sbatch-option"));
    if (parser.isSet(QStringLiteral("slurm")))
        mode->slurmDir = dir;
    if (parser.isSet(QStringLiteral("run-index"))) {
        bool ok = false;
        mode->runIndex = parser.value(QStringLiteral("run-index")).toInt(&ok);
        if (!ok || mode->runIndex < 0)
            return usageError(parser, cmd, QStringLiteral("--run-index: expected a run index (0, 1, ...), got \"%1\"").arg(parser.value(QStringLiteral("run-index"))));
    }
    const int modes = int(!mode->slurmDir.isEmpty()) + int(mode->collect) + int(mode->runIndex >= 0);
    if (modes > 1)
        return usageError(parser, cmd, QStringLiteral("--slurm, --collect and --run-index go alone"));
    if ((mode->noSubmit || !mode->sbatchOptions.isEmpty()) && mode->slurmDir.isEmpty())
        return usageError(parser, cmd, QStringLiteral("--no-submit and --sbatch-option go with --slurm DIR"));
    if (!mode->slurmDir.isEmpty() && *threads <= 0)
        return usageError(parser, cmd, QStringLiteral("--slurm needs --threads N: each task's --cpus-per-task, fixed so that torch is deterministic "
                                                      "and the table equals a local run's with the same --threads"));
    if (parser.isSet(QStringLiteral("jobs"))) {
        if (modes > 0)
            return usageError(parser, cmd, QStringLiteral("--jobs goes with a local run (--out DIR), not with --slurm, --collect or --run-index"));
        bool ok = false;
        mode->jobs = parser.value(QStringLiteral("jobs")).toInt(&ok);
        if (!ok || mode->jobs < 1)
            return usageError(parser, cmd, QStringLiteral("--jobs: expected how many runs at a time (1, 2, ...), got \"%1\"").arg(parser.value(QStringLiteral("jobs"))));
        if (mode->jobs > 1 && *threads <= 0)
            *threads = std::max(1, QThread::idealThreadCount() / mode->jobs);
    }
    (void)given;
    return std::nullopt;
}

// The options the experiment's every run depends on, in a fixed order with absolute paths: the
// command recorded in the reports (the same for a local and a cluster run) and what each array task runs.
QStringList canonicalArguments(const QString &which, const QList<QPair<QString, QString>> &values, const QString &outDir)
{
    QStringList a{QStringLiteral("experiment"), which};
    for (const auto &[name, value] : values)
        if (!value.isEmpty())
            a << QStringLiteral("--") + name << value;
    a << QStringLiteral("--out") << outDir;
    return a;
}

// --slurm: the scripts, then sbatch unless --no-submit. Prints what it did and the collect command.
int submitToSlurm(const ExperimentPlan &plan, const ClusterMode &mode, const QStringList &arguments, int threads, const QString &cmd)
{
    SlurmOptions so;
    so.dir = mode.slurmDir;
    so.program = QCoreApplication::applicationFilePath();
    so.arguments = arguments;
    so.threads = threads;
    so.sbatchOptions = mode.sbatchOptions;
    auto scripts = writeSlurmScripts(plan, so);
    if (!scripts) {
        err() << "xtas " << cmd << ": " << scripts.error() << "\n";
        return 1;
    }
    QStringList collect{QStringLiteral("xtas")};
    for (const QString &a : arguments.mid(0, arguments.size() - 2))
        collect << shellQuote(a);
    collect << QStringLiteral("--collect") << shellQuote(mode.slurmDir);
    for (const SlurmArray &a : scripts->arrays)
        out() << QStringLiteral("wrote %1: runs %2-%3\n").arg(a.script).arg(a.first).arg(a.last);
    if (mode.noSubmit) {
        out() << QStringLiteral("not submitted; submit with %1, which runs:\n").arg(scripts->wrapper);
        for (const QString &c : scripts->commands)
            out() << "  " << c << "\n";
    } else {
        auto ids = submitSlurmScripts(*scripts, logLine);
        if (!ids) {
            err() << "xtas " << cmd << ": " << ids.error() << "\n";
            return 1;
        }
        out() << "submitted jobs: " << ids->join(QLatin1Char(' ')) << "\n";
    }
    out() << "when they have finished: " << collect.join(QLatin1Char(' ')) << "\n";
    out().flush();
    return 0;
}

using RunLog = std::function<void(const QString &)>;

// --jobs N > 1: the plan's runs as child processes, `arguments` (canonical, with --threads) plus
// --run-index I, at most N at a time; every child line goes to the log prefixed with its run.
Expected<void> runInChildren(const ExperimentPlan &plan, const QStringList &arguments, int jobs, int threads)
{
    QProcessEnvironment environment = QProcessEnvironment::systemEnvironment();
    environment.insert(QStringLiteral("OMP_NUM_THREADS"), QString::number(threads)); // as a Slurm task gets
    ParallelPlanOptions options;
    options.jobs = jobs;
    options.log = logLine;
    options.cancel = &interruptFlag();
    options.start = processStarter(
        QCoreApplication::applicationFilePath(),
        [arguments](int i) { return QStringList(arguments) << QStringLiteral("--run-index") << QString::number(i); }, environment);
    return runPlanInParallel(plan, options);
}

// After an experiment's options: --slurm writes (and submits) the scripts, --collect prints the
// table, --run-index runs one run of the plan, --jobs N > 1 runs them as N child processes at a
// time then collects, and otherwise every run in order then collect.
// `runs` says what a local run is ("2 seeds x 3 runs") for its first line.
template <typename Report>
int runPlanned(const QCommandLineParser &parser, const QString &cmd, const ExperimentPlan &plan, const ClusterMode &mode, const QStringList &arguments,
               int threads, int epochs, const QString &runs, const std::function<Expected<void>(int, const RunLog &, const std::atomic<bool> *)> &runOne,
               const std::function<Expected<Report>(const RunLog &, const std::atomic<bool> *)> &runAll,
               const std::function<Expected<Report>()> &collect)
{
    if (!mode.slurmDir.isEmpty())
        return submitToSlurm(plan, mode, arguments, threads, cmd);
    if (mode.collect)
        return printCollected(collect(), cmd);
    const int used = setTorchThreads(threads);
    installInterruptHandler();
    if (mode.runIndex >= 0) {
        if (std::size_t(mode.runIndex) >= plan.runs.size())
            return usageError(parser, cmd, QStringLiteral("--run-index %1: the plan has runs 0 to %2").arg(mode.runIndex).arg(int(plan.runs.size()) - 1));
        err() << "xtas " << cmd << ": run " << mode.runIndex << " of " << plan.runs.size() << " (" << plan.runs[std::size_t(mode.runIndex)].name
              << "), " << counted(epochs, QStringLiteral("epoch")) << ", " << counted(used, QStringLiteral("thread")) << " on " << computeDevice() << "\n";
        err().flush();
        if (auto ok = runOne(mode.runIndex, logLine, &interruptFlag()); !ok) {
            err() << "xtas " << cmd << ": " << ok.error() << "\n";
            return interruptFlag().load() ? 130 : 1;
        }
        out() << plan.runs[std::size_t(mode.runIndex)].name << ": done\n";
        out().flush();
        return 0;
    }
    if (mode.jobs > 1) {
        err() << "xtas " << cmd << ": " << runs << ", " << counted(epochs, QStringLiteral("epoch")) << ", " << mode.jobs << " runs at a time with "
              << counted(threads, QStringLiteral("thread")) << " each on " << computeDevice() << "\n";
        err().flush();
        if (auto ok = runInChildren(plan, arguments, mode.jobs, threads); !ok) {
            err() << "xtas " << cmd << ": " << ok.error() << "\n";
            return interruptFlag().load() ? 130 : 1;
        }
        return printCollected(collect(), cmd);
    }
    err() << "xtas " << cmd << ": " << runs << ", " << counted(epochs, QStringLiteral("epoch")) << ", " << counted(used, QStringLiteral("thread")) << " on "
          << computeDevice() << "\n";
    err().flush();
    auto report = runAll(logLine, &interruptFlag());
    if (!report) {
        err() << "xtas " << cmd << ": " << report.error() << "\n";
        return interruptFlag().load() ? 130 : 1;
    }
    out() << report->markdown;
    out().flush();
    return 0;
}

int runTransfer(const QStringList &args)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "The paper's Table 2 on the robot test split: Hand-Only (zero-shot), Robot-Only and Human-to-Robot\n"
        "(hand pretraining + fine-tuning), mean +- std over seeds, written to DIR/transfer.{md,csv,json} with the\n"
        "exact commands of every run. Rerunning in the same DIR reuses finished runs and resumes interrupted ones.\n"
        "The runs (DIR/plan.json): Hand-Only and Robot-Only of every seed, then Human-to-Robot of every seed; each\n"
        "writes DIR/bundles/<run> and DIR/runs/<run>.json. --slurm DIR runs them as Slurm job arrays (docs/cluster.md)."));
    parser.addHelpOption();
    parser.addOption({QStringLiteral("data"), QStringLiteral("Dataset folder (hand_train/val, robot_train/val/test splits)."), QStringLiteral("DS")});
    parser.addOption({QStringLiteral("seeds"), QStringLiteral("Comma-separated seeds (42,123,456)."), QStringLiteral("LIST")});
    parser.addOption({QStringLiteral("epochs"), QStringLiteral("Epochs of every run (100)."), QStringLiteral("N")});
    parser.addOption({QStringLiteral("batch"), QStringLiteral("Videos per step (1)."), QStringLiteral("N")});
    parser.addOption({QStringLiteral("validate-every"), QStringLiteral("Validate after every Nth epoch and the last (10; the weights and\n"
                                                                       "tables do not depend on it)."), QStringLiteral("N")});
    parser.addOption({QStringLiteral("arch"), QStringLiteral("Architecture (mstcnpp)."), QStringLiteral("A")});
    parser.addOption(dropoutMasksOption(QStringLiteral("the TCN layers")));
    parser.addOption({QStringLiteral("threads"), QStringLiteral("Torch threads (all cores)."), QStringLiteral("N")});
    parser.addOption({QStringLiteral("out"), QStringLiteral("Output folder."), QStringLiteral("DIR")});
    parser.addOption({QStringLiteral("vlm"), QStringLiteral("Add the + VLM row: an endpoint, or simulate:accuracy=0.6."), QStringLiteral("URL")});
    parser.addOption({QStringLiteral("vlm-model"), QStringLiteral("Model name for a VLM endpoint."), QStringLiteral("NAME")});
    addClusterOptions(parser);
    const QString cmd = QStringLiteral("experiment transfer");
    if (auto code = parseArguments(parser, args, cmd))
        return *code;
    if (!parser.isSet(QStringLiteral("data")))
        return usageError(parser, cmd, QStringLiteral("--data DS and --out DIR are required"));
    TransferOptions o;
    o.dataset = QFileInfo(parser.value(QStringLiteral("data"))).absoluteFilePath();
    o.vlmEndpoint = parser.value(QStringLiteral("vlm"));
    o.vlmModel = parser.value(QStringLiteral("vlm-model"));
    if (auto code = parseSeeds(parser, cmd, &o.seeds))
        return *code;
    const QString arch = parser.isSet(QStringLiteral("arch")) ? parser.value(QStringLiteral("arch")) : QStringLiteral("mstcnpp");
    if (!ModelConfig::architectures().contains(arch))
        return usageError(parser, cmd, QStringLiteral("--arch: unknown architecture"));
    o.config = ModelConfig::defaults(arch);
    if (auto code = parseDropoutMasks(parser, cmd, &o.config.dropoutMasks))
        return *code;
    int threads = 0;
    if (!intOption(parser, QStringLiteral("epochs"), 1, 100000, &o.epochs) || !intOption(parser, QStringLiteral("batch"), 1, 1024, &o.batchSize) ||
        !intOption(parser, QStringLiteral("threads"), 1, 1024, &threads) ||
        !intOption(parser, QStringLiteral("validate-every"), 1, 100000, &o.validateEvery))
        return 2;
    ClusterMode mode;
    if (auto code = parseClusterMode(parser, cmd, &threads, &mode))
        return *code;
    o.outDir = mode.outDir;
    if (auto code = applyDevice(parser, cmd))
        return *code;
    QStringList seedList;
    for (std::uint64_t s : o.seeds)
        seedList << QString::number(s);
    const QStringList arguments = canonicalArguments(QStringLiteral("transfer"),
        {{QStringLiteral("data"), o.dataset}, {QStringLiteral("seeds"), seedList.join(QLatin1Char(','))},
         {QStringLiteral("epochs"), QString::number(o.epochs)}, {QStringLiteral("batch"), QString::number(o.batchSize)},
         {QStringLiteral("validate-every"), QString::number(o.validateEvery)},
         {QStringLiteral("arch"), arch}, {QStringLiteral("dropout-masks"), masksArgument(o.config.dropoutMasks)},
         {QStringLiteral("threads"), threads > 0 ? QString::number(threads) : QString()},
         {QStringLiteral("device"), computeDevice()}, {QStringLiteral("vlm"), o.vlmEndpoint}, {QStringLiteral("vlm-model"), o.vlmModel}},
        o.outDir);
    o.commandLine = QStringLiteral("xtas ") + arguments.join(QLatin1Char(' '));
    return runPlanned<TransferReport>(
        parser, cmd, transferPlan(o), mode, arguments, threads, o.epochs, counted(qint64(o.seeds.size()), QStringLiteral("seed")) + QStringLiteral(" x 3 runs"),
        [&](int i, const RunLog &log, const std::atomic<bool> *cancel) { return runTransferRun(o, i, log, cancel); },
        [&](const RunLog &log, const std::atomic<bool> *cancel) { return runTransferExperiment(o, log, cancel); },
        [&] { return collectTransferExperiment(o); });
}

int runArchitectures(const QStringList &args)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "The paper's Table 1, the choice of architecture on hand validation data: every row trained on hand_train\n"
        "(hand_val scored after every epoch) and scored on hand_val (Edit, F1@{10,25,50}, Acc), mean +- std over seeds,\n"
        "with each architecture's parameter count and the commands of every run, written to DIR/table.{md,json}.\n"
        "The rows: bilstm, tcn (single stage), asformer, mstcnpp10, mstcnpp12, mstcnpp14 (MS-TCN++ with 10/12/14\n"
        "layers per stage). The runs (DIR/plan.json): one per row and seed, all in one wave; each writes\n"
        "DIR/bundles/<row>_s<seed> and DIR/runs/<row>_s<seed>.json, and a run whose record is there with the same\n"
        "options is skipped. --slurm DIR runs them as a Slurm job array (docs/cluster.md)."));
    parser.addHelpOption();
    parser.addOption({QStringLiteral("data"), QStringLiteral("Dataset folder (hand_train and hand_val splits)."), QStringLiteral("DS")});
    parser.addOption({QStringLiteral("seeds"), QStringLiteral("Comma-separated seeds (42,123,456)."), QStringLiteral("LIST")});
    parser.addOption({QStringLiteral("epochs"), QStringLiteral("Epochs of every run (100)."), QStringLiteral("N")});
    parser.addOption({QStringLiteral("archs"), QStringLiteral("Comma-separated rows (all: %1); the table keeps its order.").arg(architectureRowIds().join(QLatin1Char(','))),
                      QStringLiteral("LIST")});
    parser.addOption({QStringLiteral("row-seeds"),
                      QStringLiteral("Rows trained on only the first N of the seeds, as ROW=N,ROW=N (the paper's count of runs:\n"
                                     "bilstm=1,asformer=1,tcn=2); the other rows take every seed."),
                      QStringLiteral("LIST")});
    parser.addOption(dropoutMasksOption(QStringLiteral("the rows with TCN layers (tcn, mstcnpp*)")));
    parser.addOption({QStringLiteral("threads"), QStringLiteral("Torch threads (all cores)."), QStringLiteral("N")});
    parser.addOption({QStringLiteral("out"), QStringLiteral("Output folder."), QStringLiteral("DIR")});
    addClusterOptions(parser);
    const QString cmd = QStringLiteral("experiment architectures");
    if (auto code = parseArguments(parser, args, cmd))
        return *code;
    if (!parser.isSet(QStringLiteral("data")))
        return usageError(parser, cmd, QStringLiteral("--data DS and --out DIR are required"));
    ArchitectureOptions o;
    o.dataset = QFileInfo(parser.value(QStringLiteral("data"))).absoluteFilePath();
    if (auto code = parseSeeds(parser, cmd, &o.seeds))
        return *code;
    if (auto code = parseDropoutMasks(parser, cmd, &o.dropoutMasks))
        return *code;
    if (parser.isSet(QStringLiteral("archs"))) {
        o.rows.clear();
        for (const QString &id : parser.value(QStringLiteral("archs")).split(QLatin1Char(','), Qt::SkipEmptyParts))
            o.rows << id.trimmed();
    }
    if (const QString bad = checkArchitectureSelection(o.rows); !bad.isEmpty())
        return usageError(parser, cmd, QStringLiteral("--archs: %1").arg(bad));
    for (const QString &item : parser.value(QStringLiteral("row-seeds")).split(QLatin1Char(','), Qt::SkipEmptyParts)) {
        const QStringList parts = item.trimmed().split(QLatin1Char('='));
        bool ok = false;
        const int n = parts.size() == 2 ? parts[1].toInt(&ok) : 0;
        if (!ok)
            return usageError(parser, cmd, QStringLiteral("--row-seeds: \"%1\" is not ROW=N").arg(item.trimmed()));
        if (!o.rowSeeds.emplace(parts[0], n).second)
            return usageError(parser, cmd, QStringLiteral("--row-seeds: %1 given twice").arg(parts[0]));
    }
    if (const QString bad = checkRowSeeds(o); !bad.isEmpty())
        return usageError(parser, cmd, QStringLiteral("--row-seeds: %1").arg(bad));
    // In table order: the plan's order, whatever order --archs gave.
    QStringList rows;
    for (const ArchitectureRow &row : selectedArchitectureRows(o))
        rows << row.id;
    o.rows = rows;
    int threads = 0;
    if (!intOption(parser, QStringLiteral("epochs"), 1, 100000, &o.epochs) || !intOption(parser, QStringLiteral("threads"), 1, 1024, &threads))
        return 2;
    ClusterMode mode;
    if (auto code = parseClusterMode(parser, cmd, &threads, &mode))
        return *code;
    o.outDir = mode.outDir;
    // Only the rows asked for: a build without an architecture runs the others (collect only reads the records).
    if (const QString bad = unavailableArchitectures(o.rows); !bad.isEmpty() && !mode.collect) {
        err() << "xtas " << cmd << ": " << bad << "\n";
        return 1;
    }
    if (auto code = applyDevice(parser, cmd))
        return *code;
    QStringList seedList;
    for (std::uint64_t s : o.seeds)
        seedList << QString::number(s);
    // Only the counts that take fewer than all seeds, in table order: one spelling per plan.
    QStringList rowSeeds;
    for (const QString &row : o.rows)
        if (const std::size_t n = architectureRowSeeds(o, row).size(); n < o.seeds.size())
            rowSeeds << QStringLiteral("%1=%2").arg(row).arg(n);
    const QStringList arguments = canonicalArguments(QStringLiteral("architectures"),
        {{QStringLiteral("data"), o.dataset}, {QStringLiteral("seeds"), seedList.join(QLatin1Char(','))},
         {QStringLiteral("epochs"), QString::number(o.epochs)}, {QStringLiteral("archs"), o.rows.join(QLatin1Char(','))},
         {QStringLiteral("row-seeds"), rowSeeds.join(QLatin1Char(','))},
         {QStringLiteral("dropout-masks"), masksArgument(o.dropoutMasks)},
         {QStringLiteral("threads"), threads > 0 ? QString::number(threads) : QString()}, {QStringLiteral("device"), computeDevice()}},
        o.outDir);
    o.commandLine = QStringLiteral("xtas ") + arguments.join(QLatin1Char(' '));
    const ExperimentPlan plan = architecturePlan(o);
    return runPlanned<ArchitectureReport>(
        parser, cmd, plan, mode, arguments, threads, o.epochs, rowSeeds.isEmpty() ? QStringLiteral("%1 x %2").arg(counted(o.rows.size(), QStringLiteral("row")), counted(qint64(o.seeds.size()), QStringLiteral("seed")))
                                                                : QStringLiteral("%1 of %2").arg(counted(qint64(plan.runs.size()), QStringLiteral("run")), counted(o.rows.size(), QStringLiteral("row"))),
        [&](int i, const RunLog &log, const std::atomic<bool> *cancel) { return runArchitectureRun(o, i, log, cancel); },
        [&](const RunLog &log, const std::atomic<bool> *cancel) { return runArchitectureExperiment(o, log, cancel); },
        [&] { return collectArchitectureExperiment(o); });
}

int runConformalStudy(const QStringList &args)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "The paper's coverage / set-size study: for the Robot-Only and Human-to-Robot models of one seed from an\n"
        "`xtas experiment transfer` folder, temperature on robot_val, thresholds on robot_cal, coverage and mean set\n"
        "size on robot_test at 80-99% targets for standard and class-conditional conformal prediction.\n"
        "Writes DIR/conformal.{md,csv,json} and DIR/{coverage,set_size}.{png,svg}."));
    parser.addHelpOption();
    parser.addOption({QStringLiteral("data"), QStringLiteral("Dataset folder."), QStringLiteral("DS")});
    parser.addOption({QStringLiteral("transfer"), QStringLiteral("Output folder of xtas experiment transfer."), QStringLiteral("DIR")});
    parser.addOption({QStringLiteral("seed"), QStringLiteral("Which seed's models (42)."), QStringLiteral("N")});
    parser.addOption({QStringLiteral("score"), QStringLiteral("lac (default), aps or raps."), QStringLiteral("S")});
    parser.addOption({QStringLiteral("threads"), QStringLiteral("Torch threads (all cores)."), QStringLiteral("N")});
    parser.addOption({QStringLiteral("out"), QStringLiteral("Output folder."), QStringLiteral("DIR")});
    if (auto code = parseArguments(parser, args, QStringLiteral("experiment conformal")))
        return *code;
    if (auto code = requireOptions(parser, QStringLiteral("experiment conformal"), {QStringLiteral("data"), QStringLiteral("transfer"), QStringLiteral("out")}))
        return *code;
    ConformalExperimentOptions o;
    o.dataset = parser.value(QStringLiteral("data"));
    o.transferDir = parser.value(QStringLiteral("transfer"));
    o.outDir = parser.value(QStringLiteral("out"));
    int seed = 42, threads = 0;
    if (!intOption(parser, QStringLiteral("seed"), 0, 2147483647, &seed) || !intOption(parser, QStringLiteral("threads"), 1, 1024, &threads))
        return 2;
    o.seed = std::uint64_t(seed);
    if (parser.isSet(QStringLiteral("score")) && !parseScoreKind(parser.value(QStringLiteral("score")), &o.score.kind))
        return usageError(parser, QStringLiteral("experiment conformal"), QStringLiteral("--score: expected lac, aps or raps"));
    o.commandLine = QStringLiteral("xtas ") + QCoreApplication::arguments().mid(1).join(QLatin1Char(' '));
    setTorchThreads(threads);
    auto report = runConformalExperiment(o);
    if (!report) {
        err() << "xtas experiment conformal: " << report.error() << "\n";
        return 1;
    }
    out() << *report;
    out().flush();
    return 0;
}

int runIntention(const QStringList &args)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "The intention study on the robot test split: offline vs causal vs causal + OnlineTAS post-processing\n"
        "(Acc / Edit / F1), and with the causal Human-to-Robot model calibrated on robot_val / robot_cal and the task\n"
        "model of robot_train: next action at 1 s (top-1, top-5 recall, baselines, conformal sets at 50-95%),\n"
        "long-term MoC, early intention and adaptive conformal inference; mean +- std over seeds. Writes\n"
        "DIR/intention.{md,csv,json} and two plots. --transfer DIR reuses the offline bundles of `xtas experiment\n"
        "transfer` (same epochs); finished runs in DIR are reused.\n"
        "The runs (DIR/plan.json): Hand-Only (without --transfer) and causal Hand-Only of every seed, then\n"
        "Human-to-Robot (without --transfer) and causal Human-to-Robot of every seed, each scoring what it trained;\n"
        "each writes DIR/bundles/<run> and DIR/runs/<run>.json. --slurm DIR runs them as Slurm job arrays (docs/cluster.md)."));
    parser.addHelpOption();
    parser.addOption({QStringLiteral("data"), QStringLiteral("Dataset folder."), QStringLiteral("DS")});
    parser.addOption({QStringLiteral("seeds"), QStringLiteral("Comma-separated seeds (42,123,456)."), QStringLiteral("LIST")});
    parser.addOption({QStringLiteral("epochs"), QStringLiteral("Epochs of every run (100)."), QStringLiteral("N")});
    parser.addOption({QStringLiteral("transfer"), QStringLiteral("Output folder of xtas experiment transfer (offline bundles: MS-TCN++,\n"
                                                                 "the same --epochs and --dropout-masks, batch 1)."), QStringLiteral("DIR")});
    parser.addOption(dropoutMasksOption(QStringLiteral("the TCN layers (fine-tuning too)")));
    parser.addOption({QStringLiteral("threads"), QStringLiteral("Torch threads (all cores)."), QStringLiteral("N")});
    parser.addOption({QStringLiteral("out"), QStringLiteral("Output folder."), QStringLiteral("DIR")});
    addClusterOptions(parser);
    const QString cmd = QStringLiteral("experiment intention");
    if (auto code = parseArguments(parser, args, cmd))
        return *code;
    if (!parser.isSet(QStringLiteral("data")))
        return usageError(parser, cmd, QStringLiteral("--data DS and --out DIR are required"));
    IntentionOptions o;
    o.dataset = QFileInfo(parser.value(QStringLiteral("data"))).absoluteFilePath();
    if (parser.isSet(QStringLiteral("transfer")))
        o.transferDir = QFileInfo(parser.value(QStringLiteral("transfer"))).absoluteFilePath();
    if (auto code = parseSeeds(parser, cmd, &o.seeds))
        return *code;
    if (auto code = parseDropoutMasks(parser, cmd, &o.dropoutMasks))
        return *code;
    int threads = 0;
    if (!intOption(parser, QStringLiteral("epochs"), 1, 100000, &o.epochs) || !intOption(parser, QStringLiteral("threads"), 1, 1024, &threads))
        return 2;
    ClusterMode mode;
    if (auto code = parseClusterMode(parser, cmd, &threads, &mode))
        return *code;
    o.outDir = mode.outDir;
    if (auto code = applyDevice(parser, cmd))
        return *code;
    QStringList seedList;
    for (std::uint64_t s : o.seeds)
        seedList << QString::number(s);
    const QStringList arguments = canonicalArguments(QStringLiteral("intention"),
        {{QStringLiteral("data"), o.dataset}, {QStringLiteral("seeds"), seedList.join(QLatin1Char(','))},
         {QStringLiteral("epochs"), QString::number(o.epochs)}, {QStringLiteral("transfer"), o.transferDir},
         {QStringLiteral("dropout-masks"), masksArgument(o.dropoutMasks)},
         {QStringLiteral("threads"), threads > 0 ? QString::number(threads) : QString()}, {QStringLiteral("device"), computeDevice()}},
        o.outDir);
    o.commandLine = QStringLiteral("xtas ") + arguments.join(QLatin1Char(' '));
    const ExperimentPlan plan = intentionPlan(o);
    return runPlanned<IntentionReport>(
        parser, cmd, plan, mode, arguments, threads, o.epochs, QStringLiteral("%1 x %2").arg(counted(qint64(o.seeds.size()), QStringLiteral("seed")), counted(qint64(plan.runs.size() / o.seeds.size()), QStringLiteral("run"))),
        [&](int i, const RunLog &log, const std::atomic<bool> *cancel) { return runIntentionRun(o, i, log, cancel); },
        [&](const RunLog &log, const std::atomic<bool> *cancel) { return runIntentionExperiment(o, log, cancel); },
        [&] { return collectIntentionExperiment(o); });
}

int runMistakesStudy(const QStringList &args)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "The mistakes study on robot_test (Human-to-Robot predictions, task model of robot_train) and hand_val (Hand-Only\n"
        "predictions, task model of hand_train): the detector on the ground truth and on each seed's predictions (labels,\n"
        "conformal sets, probability), beside two baselines. Needs an `xtas experiment transfer` folder (its bundles get\n"
        "calibrated: alpha 0.1). Writes DIR/mistakes.{md,json} at the end; Ctrl-C or SIGTERM stop it (exit 130, no report)."));
    parser.addHelpOption();
    parser.addOption({QStringLiteral("data"), QStringLiteral("Dataset folder."), QStringLiteral("DS")});
    parser.addOption({QStringLiteral("transfer"), QStringLiteral("Output folder of xtas experiment transfer."), QStringLiteral("DIR")});
    parser.addOption({QStringLiteral("seeds"), QStringLiteral("Comma-separated seeds (42,123,456)."), QStringLiteral("LIST")});
    parser.addOption({QStringLiteral("detector-data"), QStringLiteral("Also the detector alone on the ground truth of this (mistake-rich) dataset."), QStringLiteral("DS")});
    parser.addOption({QStringLiteral("threads"), QStringLiteral("Torch threads (all cores)."), QStringLiteral("N")});
    parser.addOption({QStringLiteral("out"), QStringLiteral("Output folder."), QStringLiteral("DIR")});
    const QString cmd = QStringLiteral("experiment mistakes");
    if (auto code = parseArguments(parser, args, cmd))
        return *code;
    if (auto code = requireOptions(parser, cmd, {QStringLiteral("data"), QStringLiteral("transfer"), QStringLiteral("out")}))
        return *code;
    MistakesExperimentOptions o;
    o.dataset = parser.value(QStringLiteral("data"));
    o.transferDir = parser.value(QStringLiteral("transfer"));
    o.outDir = parser.value(QStringLiteral("out"));
    o.detectorDataset = parser.value(QStringLiteral("detector-data"));
    if (auto code = parseSeeds(parser, cmd, &o.seeds))
        return *code;
    if (!intOption(parser, QStringLiteral("threads"), 1, 1024, &o.threads))
        return 2;
    o.commandLine = QStringLiteral("xtas ") + QCoreApplication::arguments().mid(1).join(QLatin1Char(' '));
    setTorchThreads(o.threads);
    installInterruptHandler(); // Ctrl-C / SIGTERM: stop, no report written, exit 130
    o.cancel = &interruptFlag();
    auto report = runMistakesExperiment(o, logLine);
    if (!report) {
        err() << "xtas experiment mistakes: " << report.error() << "\n";
        return interruptFlag().load() ? 130 : 1;
    }
    out() << *report;
    out().flush();
    return 0;
}

} // namespace

int runExperiment(const QStringList &args)
{
    const QString which = args.value(1);
    if (which == QLatin1String("transfer"))
        return runTransfer(args.mid(1));
    if (which == QLatin1String("architectures"))
        return runArchitectures(args.mid(1));
    if (which == QLatin1String("conformal"))
        return runConformalStudy(args.mid(1));
    if (which == QLatin1String("intention"))
        return runIntention(args.mid(1));
    if (which == QLatin1String("mistakes"))
        return runMistakesStudy(args.mid(1));
    err() << "xtas experiment: expected an experiment name: architectures, transfer, conformal, intention or mistakes\n";
    return 2;
}

} // namespace xtas::cli
