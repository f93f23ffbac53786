#include "jobs/threadjob.h"

#include <QPointer>
#include <QThread>

namespace xtas {

void JobContext::progress(double fraction, const QString &status) const
{
    QPointer<ThreadJob> job(m_job);
    QMetaObject::invokeMethod(m_job, [job, fraction, status] {
        if (job)
            job->setProgress(fraction, status);
    }, Qt::QueuedConnection);
}

void JobContext::log(const QString &line) const
{
    QPointer<ThreadJob> job(m_job);
    QMetaObject::invokeMethod(m_job, [job, line] {
        if (job)
            job->appendLog(line);
    }, Qt::QueuedConnection);
}

ThreadJob::ThreadJob(QString title, Work work, QObject *parent)
    : Job(std::move(title), Lane::Compute, parent), m_work(std::move(work)), m_cancel(std::make_shared<std::atomic<bool>>(false))
{
}

ThreadJob::~ThreadJob()
{
    // The work may hold references to this job's context: let it end first.
    if (m_thread) {
        m_cancel->store(true);
        m_thread->wait();
        delete m_thread;
    }
}

void ThreadJob::cancel()
{
    if (state() == State::Queued) {
        finish(State::Cancelled);
        return;
    }
    m_cancel->store(true);
    setProgress(progress(), tr("cancelling"));
}

void ThreadJob::run()
{
    JobContext context;
    context.m_job = this;
    context.m_cancel = m_cancel;
    auto result = std::make_shared<QString>();
    m_thread = QThread::create([work = m_work, context, result] { *result = work(context); });
    connect(m_thread, &QThread::finished, this, [this, result] {
        if (m_cancel->load())
            finish(State::Cancelled);
        else if (!result->isEmpty())
            finish(State::Failed, *result);
        else
            finish(State::Succeeded);
    });
    m_thread->start(QThread::LowPriority);
}

} // namespace xtas
