#include "jobs/job.h"

namespace xtas {

Job::Job(QString title, Lane lane, QObject *parent) : QObject(parent), m_title(std::move(title)), m_lane(lane)
{
    m_status = tr("queued");
}

QString Job::stateName(State state)
{
    switch (state) {
    case State::Queued: return tr("queued");
    case State::Running: return tr("running");
    case State::Succeeded: return tr("done");
    case State::Failed: return tr("failed");
    case State::Cancelled: return tr("cancelled");
    }
    return {};
}

void Job::start()
{
    if (m_state != State::Queued)
        return;
    m_state = State::Running;
    m_status = tr("starting");
    Q_EMIT changed();
    run();
}

void Job::setProgress(double fraction, const QString &status)
{
    m_progress = fraction;
    if (!status.isEmpty())
        m_status = status;
    Q_EMIT changed();
}

void Job::appendLog(const QString &line)
{
    m_log << line;
    Q_EMIT logAppended(line);
}

void Job::finish(State state, const QString &error)
{
    if (isFinished())
        return;
    m_state = state;
    m_error = error;
    m_status = state == State::Failed && !error.isEmpty() ? error : stateName(state);
    if (state == State::Succeeded)
        m_progress = 1.0;
    if (!error.isEmpty())
        appendLog(error);
    Q_EMIT changed();
    Q_EMIT finished(state == State::Succeeded);
}

} // namespace xtas
