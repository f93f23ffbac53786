#pragma once
// ThreadJob: a Job whose work is a function run on its own worker thread. The function gets a
// JobContext to report progress and log lines (delivered queued to the job's thread) and to see
// whether cancel() was asked; it returns an error message or an empty string. The GUI thread
// never waits for it, not even when the job is destroyed: the destructor asks the work to stop
// and lets it finish on its own (it holds only copies and shared state, its reports to the gone
// job are dropped, and its thread deletes itself when it ends).

#include "jobs/job.h"

#include <QPointer>

#include <atomic>
#include <functional>
#include <memory>

namespace xtas {

class ThreadJob;

class JobContext {
public:
    bool cancelled() const { return m_cancel->load(); }
    // Thread-safe; the newest value wins.
    void progress(double fraction, const QString &status) const;
    void log(const QString &line) const;

private:
    friend class ThreadJob;
    // Made and read on the job's thread only (the work merely copies the shared_ptr around):
    // null once the job is gone.
    std::shared_ptr<const QPointer<ThreadJob>> m_job;
    std::shared_ptr<std::atomic<bool>> m_cancel;
    std::function<void()> m_progressHook;
};

class ThreadJob : public Job {
    Q_OBJECT
public:
    using Work = std::function<QString(const JobContext &context)>;
    ThreadJob(QString title, Work work, QObject *parent = nullptr);
    ~ThreadJob() override; // sets the cancel flag; never waits for the work
    void cancel() override;
    // The cancel flag the work sees (for APIs that take a std::atomic<bool>*); shared, so it
    // stays valid for the work even after the job is gone.
    std::shared_ptr<std::atomic<bool>> cancelFlag() const { return m_cancel; }
    // Sets the work of a job made without one (so the work can capture cancelFlag()).
    void setWork(Work work) { m_work = std::move(work); }
    // For tests only: jobs started from now on call `hook` on their worker thread each time the
    // work reports progress, before the report is posted, so a test can hold a job's work part-way
    // (a job it did not make itself) and watch the GUI thread meanwhile. Set and cleared on the
    // thread that starts jobs; empty (the default): no hook.
    static void setProgressHookForTests(std::function<void()> hook);

protected:
    void run() override;

private:
    friend class JobContext;
    Work m_work;
    std::shared_ptr<std::atomic<bool>> m_cancel;
};

} // namespace xtas
