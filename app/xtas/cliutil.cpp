#include "cliutil.h"

#include "ml/device.h"

#include <QRegularExpression>

#include <csignal>
#include <cstdio>
#include <vector>

#include <signal.h>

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
    // The handler runs on a stack of its own. On the interrupted stack, SIGTERM during `xtas train`
    // crashed about 1 run in 50 (SIGSEGV in torch's autograd engine, or glibc's "corrupted size
    // vs. prev_size"); with this one, 0 crashes in 300 runs. Why is not proven: the suspicion is
    // the signal frame written below a stack pointer whose memory was still in use. The alternate
    // stack is this (the main) thread's; a signal taken by another thread uses that thread's stack.
    static std::vector<char> stack(std::size_t(64) << 10);
    stack_t alt{};
    alt.ss_sp = stack.data();
    alt.ss_size = stack.size();
    sigaltstack(&alt, nullptr);
    struct sigaction action{};
    action.sa_handler = onSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART | SA_ONSTACK;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

} // namespace xtas::cli
