#include "cliutil.h"
#include "commands.h"

#include "experiments/conformalexperiment.h"
#include "experiments/transferexperiment.h"
#include "ml/trainer.h"

#include <QCoreApplication>

namespace xtas::cli {

namespace {

int runTransfer(const QStringList &args)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "The paper's Table 2 on the robot test split: Hand-Only (zero-shot), Robot-Only and Human-to-Robot\n"
        "(hand pretraining + fine-tuning), mean +- std over seeds, written to DIR/transfer.{md,csv,json} with the\n"
        "exact commands of every run. Rerunning in the same DIR reuses finished runs and resumes interrupted ones."));
    parser.addHelpOption();
    parser.addOption({QStringLiteral("data"), QStringLiteral("Dataset folder (hand_train/val, robot_train/val/test splits)."), QStringLiteral("DS")});
    parser.addOption({QStringLiteral("seeds"), QStringLiteral("Comma-separated seeds (42,123,456)."), QStringLiteral("LIST")});
    parser.addOption({QStringLiteral("epochs"), QStringLiteral("Epochs of every run (100)."), QStringLiteral("N")});
    parser.addOption({QStringLiteral("batch"), QStringLiteral("Videos per step (1)."), QStringLiteral("N")});
    parser.addOption({QStringLiteral("arch"), QStringLiteral("Architecture (mstcnpp)."), QStringLiteral("A")});
    parser.addOption({QStringLiteral("threads"), QStringLiteral("Torch threads (all cores)."), QStringLiteral("N")});
    parser.addOption({QStringLiteral("out"), QStringLiteral("Output folder."), QStringLiteral("DIR")});
    parser.addOption({QStringLiteral("vlm"), QStringLiteral("Add the + VLM row: an endpoint, or simulate:accuracy=0.6."), QStringLiteral("URL")});
    parser.addOption({QStringLiteral("vlm-model"), QStringLiteral("Model name for a VLM endpoint."), QStringLiteral("NAME")});
    if (auto code = parseArguments(parser, args, QStringLiteral("experiment transfer")))
        return *code;
    if (!parser.isSet(QStringLiteral("data")) || !parser.isSet(QStringLiteral("out")))
        return usageError(parser, QStringLiteral("experiment transfer"), QStringLiteral("--data DS and --out DIR are required"));
    TransferOptions o;
    o.dataset = parser.value(QStringLiteral("data"));
    o.outDir = parser.value(QStringLiteral("out"));
    o.vlmEndpoint = parser.value(QStringLiteral("vlm"));
    o.vlmModel = parser.value(QStringLiteral("vlm-model"));
    if (parser.isSet(QStringLiteral("seeds"))) {
        o.seeds.clear();
        for (const QString &s : parser.value(QStringLiteral("seeds")).split(QLatin1Char(','), Qt::SkipEmptyParts)) {
            bool ok = false;
            o.seeds.push_back(s.trimmed().toULongLong(&ok));
            if (!ok)
                return usageError(parser, QStringLiteral("experiment transfer"), QStringLiteral("--seeds: \"%1\" is not a seed").arg(s));
        }
        if (o.seeds.empty())
            return usageError(parser, QStringLiteral("experiment transfer"), QStringLiteral("--seeds: no seed given"));
    }
    const QString arch = parser.isSet(QStringLiteral("arch")) ? parser.value(QStringLiteral("arch")) : QStringLiteral("mstcnpp");
    if (!ModelConfig::architectures().contains(arch))
        return usageError(parser, QStringLiteral("experiment transfer"), QStringLiteral("--arch: unknown architecture"));
    o.config = ModelConfig::defaults(arch);
    int threads = 0;
    if (!intOption(parser, QStringLiteral("epochs"), 1, 100000, &o.epochs) || !intOption(parser, QStringLiteral("batch"), 1, 1024, &o.batchSize) ||
        !intOption(parser, QStringLiteral("threads"), 1, 1024, &threads))
        return 2;
    o.commandLine = QStringLiteral("xtas ") + QCoreApplication::arguments().mid(1).join(QLatin1Char(' '));
    const int used = setTorchThreads(threads);
    installInterruptHandler();
    err() << "xtas experiment transfer: " << o.seeds.size() << " seeds x 3 runs, " << o.epochs << " epochs, " << used << " threads\n";
    err().flush();
    auto report = runTransferExperiment(o, [](const QString &line) {
        err() << line << "\n";
        err().flush();
    }, &interruptFlag());
    if (!report) {
        err() << "xtas experiment transfer: " << report.error() << "\n";
        return interruptFlag().load() ? 130 : 1;
    }
    out() << report->markdown;
    out().flush();
    return 0;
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

} // namespace

int runExperiment(const QStringList &args)
{
    const QString which = args.value(1);
    if (which == QLatin1String("transfer"))
        return runTransfer(args.mid(1));
    if (which == QLatin1String("conformal"))
        return runConformalStudy(args.mid(1));
    err() << "xtas experiment: expected an experiment name: transfer or conformal\n";
    return 2;
}

} // namespace xtas::cli
