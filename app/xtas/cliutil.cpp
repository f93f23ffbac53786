#include "cliutil.h"

#include "ml/device.h"

#include <QRegularExpression>

#include <csignal>
#include <cstdio>

namespace xtas::cli {

namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void onSignal(int) { g_interrupted.store(true); }
} // namespace

QTextStream &out()
{
    static QTextStream stream(stdout);
    return stream;
}

QTextStream &err()
{
    static QTextStream stream(stderr);
    return stream;
}

std::optional<int> parseArguments(QCommandLineParser &parser, const QStringList &args, const QString &command)
{
    parser.setOptionsAfterPositionalArgumentsMode(QCommandLineParser::ParseAsOptions);
    if (!parser.parse(args))
        return usageError(parser, command, parser.errorText());
    if (parser.isSet(QStringLiteral("help"))) {
        // Qt prints the binary's path; users type "xtas COMMAND".
        out() << parser.helpText().replace(QRegularExpression(QStringLiteral("^Usage: \\S+")), QStringLiteral("Usage: xtas ") + command);
        out().flush();
        return 0;
    }
    return std::nullopt;
}

std::optional<int> requireOptions(const QCommandLineParser &parser, const QString &command, const QStringList &names)
{
    for (const QString &n : names)
        if (!parser.isSet(n))
            return usageError(parser, command, QStringLiteral("--%1 is required").arg(n));
    return std::nullopt;
}

int usageError(const QCommandLineParser &, const QString &command, const QString &message)
{
    err() << "xtas " << command << ": " << message << "\n"
          << "Run 'xtas " << command << " --help' for usage.\n";
    err().flush();
    return 2;
}

bool intOption(const QCommandLineParser &parser, const QString &name, int min, int max, int *value)
{
    if (!parser.isSet(name))
        return true;
    bool ok = false;
    const int v = parser.value(name).toInt(&ok);
    if (!ok || v < min || v > max) {
        err() << "--" << name << ": expected an integer from " << min << " to " << max << ", got \"" << parser.value(name) << "\"\n";
        err().flush();
        return false;
    }
    *value = v;
    return true;
}

bool doubleOption(const QCommandLineParser &parser, const QString &name, double min, double max, double *value)
{
    if (!parser.isSet(name))
        return true;
    bool ok = false;
    const double v = parser.value(name).toDouble(&ok);
    if (!ok || v < min || v > max) {
        err() << "--" << name << ": expected a number from " << min << " to " << max << ", got \"" << parser.value(name) << "\"\n";
        err().flush();
        return false;
    }
    *value = v;
    return true;
}

QCommandLineOption deviceOption()
{
    return {QStringLiteral("device"), QStringLiteral("Where torch computes: cpu or cuda (default here: %1).").arg(defaultComputeDevice()), QStringLiteral("D")};
}

std::optional<int> applyDevice(const QCommandLineParser &parser, const QString &command)
{
    const QString name = parser.isSet(QStringLiteral("device")) ? parser.value(QStringLiteral("device")) : defaultComputeDevice();
    if (name != QLatin1String("cpu") && name != QLatin1String("cuda"))
        return usageError(parser, command, QStringLiteral("--device: expected cpu or cuda, got \"%1\"").arg(name));
    if (auto ok = setComputeDevice(name); !ok) {
        err() << "xtas " << command << ": " << ok.error() << "\n";
        err().flush();
        return 1;
    }
    return std::nullopt;
}

const std::atomic<bool> &interruptFlag() { return g_interrupted; }

void installInterruptHandler()
{
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
}

} // namespace xtas::cli
