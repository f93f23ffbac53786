#pragma once
// JobQueue: owns the workbench's jobs; starts the next queued job of a lane when the lane is free,
// so several fine-tuning runs queue instead of fighting over the cores.

#include "jobs/job.h"

#include <QList>
#include <QObject>

namespace xtas {

class JobQueue : public QObject {
    Q_OBJECT
public:
    explicit JobQueue(QObject *parent = nullptr);
    // Takes ownership; the job starts when its lane is free.
    void enqueue(Job *job);
    const QList<Job *> &jobs() const { return m_jobs; }
    QList<Job *> unfinished() const;
    void cancelAll();
    // Removes finished jobs.
    void clearFinished();

Q_SIGNALS:
    void jobAdded(xtas::Job *job);
    void jobRemoved(xtas::Job *job);
    void jobFinished(xtas::Job *job, bool ok);

private:
    void startNext();
    QList<Job *> m_jobs;
};

} // namespace xtas
