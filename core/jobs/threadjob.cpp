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

namespace {
// Runs `apply` on the application's thread, where jobs live, if the job still exists then. Delivered through the application
// object, which outlives every job, so a report of work that outlived its job (see ~ThreadJob)
// finds the QPointer null there and is dropped; the QPointer is made, read and cleared on that
// thread only, the work merely copies the shared_ptr that holds it.
template <typename Apply>
void postToJob(const std::shared_ptr<const QPointer<ThreadJob>> &job, Apply apply)
{
    QCoreApplication *app = QCoreApplication::instance();
    if (!app || !job)
        return; // the application is gone (work that outlived it at exit): no one to tell
    QMetaObject::invokeMethod(app, [job, apply = std::move(apply)] {
        if (ThreadJob *j = job->data())
            apply(j);
    }, Qt::QueuedConnection);
}
} // namespace

void JobContext::progress(double fraction, const QString &status) const
{
    if (m_progressHook)
        m_progressHook();
    postToJob(m_job, [fraction, status](ThreadJob *job) { job->setProgress(fraction, status); });
}

void JobContext::log(const QString &line) const
{
    postToJob(m_job, [line](ThreadJob *job) { job->appendLog(line); });
}

ThreadJob::ThreadJob(QString title, Work work, QObject *parent)
    : Job(std::move(title), Lane::Compute, parent), m_work(std::move(work)), m_cancel(std::make_shared<std::atomic<bool>>(false))
{
}

ThreadJob::~ThreadJob()
{
    // Asks the work to stop and lets go at once: work that cannot stop soon (a forward pass, a
    // network request without a cancel point) finishes on its own. It holds only copies and shared
    // state, what it reports afterwards is dropped (postToJob), the finished handler below goes
    // with this object, and its thread deletes itself when it ends (run()).
    m_cancel->store(true);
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
    context.m_job = std::make_shared<const QPointer<ThreadJob>>(this);
    context.m_cancel = m_cancel;
    context.m_progressHook = progressHook(); // read here, on the starting thread, never by the work
    auto result = std::make_shared<QString>();
    QThread *thread = QThread::create([work = m_work, context = std::move(context), result] { *result = work(context); });
    // The thread object belongs to nobody: it deletes itself once it has ended, whether the job
    // is still there then or not, so the job never has to wait for it.
    connect(thread, &QThread::finished, thread, &QObject::deleteLater);
    connect(thread, &QThread::finished, this, [this, result] {
        if (m_cancel->load())
            finish(State::Cancelled);
        else if (!result->isEmpty())
            finish(State::Failed, *result);
        else
            finish(State::Succeeded);
    });
    thread->start(QThread::LowPriority);
}

} // namespace xtas
