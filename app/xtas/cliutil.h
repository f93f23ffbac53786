#pragma once
// Small helpers shared by the xtas subcommands: stdout/stderr streams, usage errors, parsing
// numeric options with a message that names the option, and Ctrl-C / SIGTERM as a cancel flag.

#include <QCommandLineParser>
#include <QTextStream>

#include <atomic>
#include <optional>

namespace xtas::cli {

QTextStream &out();
QTextStream &err();

// Parses `args` with --help handled; returns the exit code when the command must stop here
// (0 after --help, 2 after a usage error), nothing when it should go on.
std::optional<int> parseArguments(QCommandLineParser &parser, const QStringList &args, const QString &command);

// Usage error (2) naming the first of `names` that was not given, or nothing when all were.
std::optional<int> requireOptions(const QCommandLineParser &parser, const QString &command, const QStringList &names);

// Prints "xtas CMD: message" and the usage hint; returns 2.
int usageError(const QCommandLineParser &parser, const QString &command, const QString &message);

// Parses the option's value; false (after printing which option and value) when it is not a
// number in [min, max].
bool intOption(const QCommandLineParser &parser, const QString &name, int min, int max, int *value);
bool doubleOption(const QCommandLineParser &parser, const QString &name, double min, double max, double *value);

// --device cpu|cuda for the commands that run torch (default: cuda when the LibTorch in use has
// it, else cpu), and applying it: nothing when it is set up, else the exit code after the message
// (2: neither cpu nor cuda; 1: cuda with a LibTorch without CUDA, saying how to build with one).
QCommandLineOption deviceOption();
std::optional<int> applyDevice(const QCommandLineParser &parser, const QString &command);

// Set by SIGINT/SIGTERM once installInterruptHandler() was called.
const std::atomic<bool> &interruptFlag();
void installInterruptHandler();

} // namespace xtas::cli
