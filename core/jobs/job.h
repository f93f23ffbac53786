#pragma once
// Job: the background-job contract of the workbench. A job runs away from the GUI thread (a
// worker thread or a child process), reports progress and log lines, can be cancelled, and
// announces its end with finished() on the thread that owns it (the GUI thread), so results are
// taken over where widgets live. A JobQueue starts queued jobs one lane at a time.

#include <QObject>
#include <QStringList>

namespace xtas {

class Job : public QObject {
    Q_OBJECT
public:
    enum class State { Queued, Running, Succeeded, Failed, Cancelled };
    // Jobs of one lane run one after another (training saturates the cores; inference is short).
    enum class Lane { Compute, Process };

    explicit Job(QString title, Lane lane, QObject *parent = nullptr);

    QString title() const { return m_title; }
    Lane lane() const { return m_lane; }
    State state() const { return m_state; }
    bool isFinished() const { return m_state == State::Succeeded || m_state == State::Failed || m_state == State::Cancelled; }
    double progress() const { return m_progress; } // 0..1, or -1 when unknown
    QString statusText() const { return m_status; }
    QString error() const { return m_error; }
    const QStringList &log() const { return m_log; }

    void start();
    virtual void cancel() = 0;

    static QString stateName(State state);

Q_SIGNALS:
    void changed();
    void logAppended(const QString &line);
    void finished(bool ok);

protected:
    virtual void run() = 0; // starts the work; must end in finish()
    void setProgress(double fraction, const QString &status);
    void appendLog(const QString &line);
    void finish(State state, const QString &error = QString());

private:
    QString m_title;
    Lane m_lane;
    State m_state = State::Queued;
    double m_progress = 0;
    QString m_status;
    QString m_error;
    QStringList m_log;
};

} // namespace xtas
