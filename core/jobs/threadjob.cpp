#include "jobs/threadjob.h"

#include <QCoreApplication>
#include <QThread>

namespace xtas {

namespace {
std::function<void()> &progressHook()
{
    static std::function<void()> hook;
    return hook;
}
} // namespace

void ThreadJob::setProgressHookForTests(std::function<void()> hook)
{
    progressHook() = std::move(hook);
}

// Delivered through the application object, which outlives every job, to the GUI thread, where
// the QPointer (made on the GUI thread while the job was alive) says whether the job still exists.
void JobContext::progress(double fraction, const QString &status) const
{
    if (m_progressHook)
        m_progressHook();
    QMetaObject::invokeMethod(QCoreApplication::instance(), [job = m_job, fraction, status] {
        if (job)
            job->setProgress(fraction, status);
    }, Qt::QueuedConnection);
}

void JobContext::log(const QString &line) const
{
    QMetaObject::invokeMethod(QCoreApplication::instance(), [job = m_job, line] {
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
    if (!m_thread)
        return;
    // Ask the work to stop and give it a moment. Work that cannot stop soon (a network request
    // without a cancel point) is left to finish on its own: it holds only copies and shared
    // state, and its thread object deletes itself when it ends.
    m_cancel->store(true);
    if (m_thread->wait(3000)) {
        delete m_thread;
        return;
    }
    m_thread->disconnect(this);
    connect(m_thread, &QThread::finished, m_thread, &QObject::deleteLater);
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
    context.m_progressHook = progressHook(); // read here, on the starting thread, never by the work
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
