#pragma once
// ProcessJob: a Job that runs a program (normally `xtas`) as a child process, reads its stdout and
// stderr line by line into the log, and ends Succeeded on exit code 0, Cancelled after cancel()
// (SIGTERM, which xtas answers by saving and exiting 130; killed if it has not ended after
// `killAfterMs`), and Failed otherwise, with the program's last error line as the error.
// TrainJob parses `xtas train`'s per-epoch lines into a history for the curves.

#include "jobs/job.h"

#include <QProcess>

#include <optional>
#include <vector>

namespace xtas {

class ProcessJob : public Job {
    Q_OBJECT
public:
    ProcessJob(QString title, QString program, QStringList arguments, QObject *parent = nullptr);
    void cancel() override;
    QString commandLine() const;
    int exitCode() const { return m_exitCode; }
    void setKillAfterMs(int ms) { m_killAfterMs = ms; }

protected:
    void run() override;
    virtual void onLine(const QString &line) { Q_UNUSED(line); }

private:
    void readLines(QProcess::ProcessChannel channel);
    void flushPartialLines();

    QString m_program;
    QStringList m_arguments;
    QProcess *m_process = nullptr;
    QByteArray m_partial[2];
    QString m_lastError;
    bool m_cancelRequested = false;
    int m_exitCode = -1;
    int m_killAfterMs = 10000;
};

// One "epoch E/N loss X train_acc X lr X [val_loss X val_acc X val_edit X val_f1_50 X] seconds X
// eta X" line of `xtas train`.
struct TrainEpochLine {
    int epoch = 0;
    int epochs = 0;
    double loss = 0;
    double trainAccuracy = 0;
    std::optional<double> valLoss, valAccuracy, valEdit, valF1;
    double seconds = 0;
    double etaSeconds = 0;
};
std::optional<TrainEpochLine> parseTrainEpochLine(const QString &line);

class TrainJob : public ProcessJob {
    Q_OBJECT
public:
    // `outBundle`: the --out folder, offered for inference on success.
    TrainJob(QString title, QString program, QStringList arguments, QString outBundle, QObject *parent = nullptr);
    const std::vector<TrainEpochLine> &history() const { return m_history; }
    QString outBundle() const { return m_outBundle; }

Q_SIGNALS:
    void epochFinished(const xtas::TrainEpochLine &line);

protected:
    void onLine(const QString &line) override;

private:
    QString m_outBundle;
    std::vector<TrainEpochLine> m_history;
};

} // namespace xtas
