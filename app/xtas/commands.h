#pragma once
// The subcommands of `xtas`. Each parses its own arguments (args[0] is the command name), prints
// results on stdout and progress and errors on stderr, and returns the process exit code:
// 0 success, 1 the input has problems or the job failed, 2 bad usage, 130 interrupted.

#include <QStringList>

namespace xtas::cli {

int runValidate(const QStringList &args);
int runSynth(const QStringList &args);
int runScore(const QStringList &args);
int runTrain(const QStringList &args);
int runPredict(const QStringList &args);
int runEval(const QStringList &args);
int runExperiment(const QStringList &args);
int runConformal(const QStringList &args);
int runCalibrate(const QStringList &args);
int runVlm(const QStringList &args);
int runExtract(const QStringList &args);
int runTask(const QStringList &args);
int runMistakes(const QStringList &args);
int runAnticipate(const QStringList &args);
int runLive(const QStringList &args);
int runImport(const QStringList &args);
int runImportTrack(const QStringList &args);
int runExport(const QStringList &args);
int runAgree(const QStringList &args);

} // namespace xtas::cli
