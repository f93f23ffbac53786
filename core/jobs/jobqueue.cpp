#include "jobs/jobqueue.h"

namespace xtas {

JobQueue::JobQueue(QObject *parent) : QObject(parent) {}

void JobQueue::enqueue(Job *job)
{
    job->setParent(this);
    m_jobs << job;
    connect(job, &Job::finished, this, [this, job](bool ok) {
        Q_EMIT jobFinished(job, ok);
        startNext();
    });
    Q_EMIT jobAdded(job);
    startNext();
}

QList<Job *> JobQueue::unfinished() const
{
    QList<Job *> out;
    for (Job *j : m_jobs)
        if (!j->isFinished())
            out << j;
    return out;
}

void JobQueue::startNext()
{
    for (const Job::Lane lane : {Job::Lane::Compute, Job::Lane::Process}) {
        bool busy = false;
        Job *next = nullptr;
        for (Job *j : m_jobs) {
            if (j->lane() != lane)
                continue;
            busy = busy || j->state() == Job::State::Running;
            if (!next && j->state() == Job::State::Queued)
                next = j;
        }
        if (!busy && next)
            next->start();
    }
}

void JobQueue::cancelAll()
{
    for (Job *j : unfinished())
        j->cancel();
}

void JobQueue::clearFinished()
{
    for (Job *j : QList<Job *>(m_jobs)) {
        if (!j->isFinished())
            continue;
        m_jobs.removeOne(j);
        Q_EMIT jobRemoved(j);
        j->deleteLater();
    }
}

} // namespace xtas
