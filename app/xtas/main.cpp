// xtas: the headless command-line tool over xtas_core. Dispatches to a subcommand.
#include "cliutil.h"
#include "commands.h"

#include <QGuiApplication>

#include <algorithm>
#include <functional>
#include <memory>
#include <map>

int main(int argc, char **argv)
{
    // Commands that draw plots need fonts, hence a GUI application, on the offscreen platform so
    // no display is needed; the others stay plain console programs.
    const QByteArray command = argc > 1 ? QByteArray(argv[1]) : QByteArray();
    const bool plots = command == "conformal" || command == "experiment";
    if (plots && qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    std::unique_ptr<QCoreApplication> app(plots ? new QGuiApplication(argc, argv) : new QCoreApplication(argc, argv));
    QCoreApplication::setApplicationName(QStringLiteral("xtas"));
    QCoreApplication::setApplicationVersion(QStringLiteral(XTAS_VERSION));
    using Command = std::function<int(const QStringList &)>;
    const std::map<QString, std::pair<Command, QString>> commands{
        {QStringLiteral("validate"), {xtas::cli::runValidate, QStringLiteral("check a dataset folder and list every problem")}},
        {QStringLiteral("synth"), {xtas::cli::runSynth, QStringLiteral("write a synthetic cross-embodiment dataset")}},
        {QStringLiteral("train"), {xtas::cli::runTrain, QStringLiteral("train a segmentation model (MS-TCN++, MS-TCN, TCN)")}},
        {QStringLiteral("predict"), {xtas::cli::runPredict, QStringLiteral("write per-stream logits and labels of a model on a split")}},
        {QStringLiteral("eval"), {xtas::cli::runEval, QStringLiteral("score a model on a split")}},
        {QStringLiteral("experiment"), {xtas::cli::runExperiment, QStringLiteral("run a study: architectures (Table 1), transfer (Table 2), conformal, intention, mistakes")}},
        {QStringLiteral("conformal"), {xtas::cli::runConformal, QStringLiteral("calibrate and audit conformal prediction sets from prediction folders")}},
        {QStringLiteral("calibrate"), {xtas::cli::runCalibrate, QStringLiteral("fit temperature and conformal thresholds into a model bundle")}},
        {QStringLiteral("vlm"), {xtas::cli::runVlm, QStringLiteral("ask a vision-language model about uncertain segments")}},
        {QStringLiteral("extract"), {xtas::cli::runExtract, QStringLiteral("compute per-frame features from videos with a TorchScript backbone (X3D-M)")}},
        {QStringLiteral("task"), {xtas::cli::runTask, QStringLiteral("learn the task model (steps, order, repeats, durations) from ground truth")}},
        {QStringLiteral("anticipate"), {xtas::cli::runAnticipate, QStringLiteral("score next-action, long-term and early-intention prediction")}},
        {QStringLiteral("import"), {xtas::cli::runImport, QStringLiteral("import segments from CSV files into a dataset; a stream's track from ELAN, CSV, Label Studio")}},
        {QStringLiteral("export"), {xtas::cli::runExport, QStringLiteral("write a stream's tracks for ELAN (.eaf), as CSV or for Label Studio")}},
        {QStringLiteral("live"), {xtas::cli::runLive, QStringLiteral("run a stream frame by frame: action, next action, step, alerts as JSON lines")}},
        {QStringLiteral("mistakes"), {xtas::cli::runMistakes, QStringLiteral("find skipped, repeated, out-of-order and unusual steps; score them against truth")}},
        {QStringLiteral("agree"), {xtas::cli::runAgree, QStringLiteral("inter-annotator agreement of two label folders: accuracy, kappa, Edit, F1, per class")}},
        {QStringLiteral("score"), {xtas::cli::runScore, QStringLiteral("score prediction files against ground truth (MS-TCN metrics)")}},
    };
    const QStringList args = QCoreApplication::arguments();
    const QString name = args.value(1);
    const auto usage = [&](QTextStream &stream) {
        stream << "Usage: xtas COMMAND [OPTIONS]   (xtas COMMAND --help for a command's options)\n\nCommands:\n";
        int width = 0;
        for (const auto &[command, entry] : commands)
            width = std::max(width, int(command.size()));
        for (const auto &[command, entry] : commands)
            stream << "  " << command.leftJustified(width + 2) << entry.second << "\n";
        stream.flush();
    };
    if (name == QLatin1String("--version")) {
        xtas::cli::out() << "xtas " << XTAS_VERSION << "\n";
        return 0;
    }
    if (name.isEmpty() || name == QLatin1String("--help") || name == QLatin1String("-h") || name == QLatin1String("help")) {
        usage(xtas::cli::out());
        return name.isEmpty() ? 2 : 0;
    }
    const auto it = commands.find(name);
    if (it == commands.end()) {
        xtas::cli::err() << "xtas: unknown command \"" << name << "\"\n";
        usage(xtas::cli::err());
        return 2;
    }
    return it->second.first(args.mid(1));
}
