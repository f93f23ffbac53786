#pragma once
// ProcessJob: a Job that runs a program (normally `xtas`) as a child process, reads its stdout and
// stderr line by line into the log, and ends Succeeded on exit code 0, Cancelled after cancel()
// (SIGTERM, which xtas answers by saving and exiting 130; killed if it has not ended after
// `killAfterMs`), and Failed otherwise, with the program's last error line as the error.
// Destroying a running job never waits for the child: it is terminated the same way (SIGTERM, so
// a training run saves its last epoch; killed after `killAfterMs`) and reaped in the background.
// TrainJob parses `xtas train`'s per-epoch lines into a history for the curves.

#include "jobs/job.h"
#include "jobs/trainprogress.h"

#include <QProcess>

#include <optional>
#include <vector>

namespace xtas {

class ProcessJob : public Job {
    Q_OBJECT
public:
    ProcessJob(QString title, QString program, QStringList arguments, QObject *parent = nullptr);
    ~ProcessJob() override;
    void cancel() override;
    QString commandLine() const;
    int exitCode() const { return m_exitCode; }
    void setKillAfterMs(int ms) { m_killAfterMs = ms; }

protected:
    void run() override;
    // Handles one output line and returns what the log shows of it (the line itself, unless a job
    // rewrites what it reads for people).
    virtual QString onLine(const QString &line) { return line; }

private:
    void readLines(QProcess::ProcessChannel channel);
    void flushPartialLines();
    void terminateChild(); // SIGTERM now, SIGKILL after m_killAfterMs

    QString m_program;
    QStringList m_arguments;
    QProcess *m_process = nullptr;
    QByteArray m_partial[2];
    QString m_lastError;
    bool m_cancelRequested = false;
    int m_exitCode = -1;
    int m_killAfterMs = 10000;
};

class TrainJob : public ProcessJob {
    Q_OBJECT
public:
    // `outBundle`: the --out folder, offered for inference on success. Runs `xtas train` with
    // `--progress json` (added unless the arguments choose) and reads its epoch lines.
    TrainJob(QString title, QString program, QStringList arguments, QString outBundle, QObject *parent = nullptr);
    const std::vector<TrainEpochLine> &history() const { return m_history; }
    QString outBundle() const { return m_outBundle; }

Q_SIGNALS:
    void epochFinished(const xtas::TrainEpochLine &line);

protected:
    QString onLine(const QString &line) override; // epoch lines logged as text, not JSON

private:
    QString m_outBundle;
    std::vector<TrainEpochLine> m_history;
};

} // namespace xtas
