#include "experiments/parallelplanrunner.h"

#include <QEventLoop>
#include <QProcess>
#include <QTimer>

#include <algorithm>
#include <deque>

#ifdef Q_OS_LINUX
#include <csignal>
#include <sys/prctl.h>
#include <unistd.h>
#endif

namespace xtas {

PlanScheduler::PlanScheduler(const ExperimentPlan &plan, int jobs) : m_state(plan.runs.size(), State::Waiting), m_jobs(std::max(1, jobs))
{
    for (const PlannedRun &r : plan.runs)
        m_after.push_back(r.after);
}

std::vector<int> PlanScheduler::next() const
{
    std::vector<int> ready;
    if (m_stopped)
        return ready;
    const int free = m_jobs - m_running;
    for (std::size_t i = 0; i < m_state.size() && int(ready.size()) < free; ++i) {
        if (m_state[i] != State::Waiting)
            continue;
        const bool met = std::all_of(m_after[i].begin(), m_after[i].end(), [&](int d) {
            return d >= 0 && std::size_t(d) < m_state.size() && m_state[std::size_t(d)] == State::Succeeded;
        });
        if (met)
            ready.push_back(int(i));
    }
    return ready;
}

void PlanScheduler::started(int index)
{
    if (index < 0 || std::size_t(index) >= m_state.size() || m_state[std::size_t(index)] != State::Waiting)
        return;
    m_state[std::size_t(index)] = State::Running;
    ++m_running;
}

void PlanScheduler::finished(int index, bool ok)
{
    if (index < 0 || std::size_t(index) >= m_state.size() || m_state[std::size_t(index)] != State::Running)
        return;
    m_state[std::size_t(index)] = ok ? State::Succeeded : State::Failed;
    --m_running;
    if (!ok)
        m_stopped = true;
}

void PlanScheduler::stop() { m_stopped = true; }

bool PlanScheduler::done() const { return m_running == 0 && next().empty(); }

bool PlanScheduler::succeeded() const
{
    return std::all_of(m_state.begin(), m_state.end(), [](State s) { return s == State::Succeeded; });
}

Expected<void> runPlanInParallel(const ExperimentPlan &plan, const ParallelPlanOptions &options)
{
    const int n = int(plan.runs.size());
    if (const QString bad = plan.check(); !bad.isEmpty())
        return makeError(QStringLiteral("the %1 experiment: %2").arg(plan.experiment, bad));
    if (!options.start)
        return makeError(QStringLiteral("no way to start the runs was given"));
    const auto log = [&](const QString &line) {
        if (options.log)
            options.log(line);
    };
    const auto title = [&](int i) { return QStringLiteral("run %1 of %2 (%3)").arg(i).arg(n).arg(plan.runs[std::size_t(i)].name); };

    struct RunState {
        std::deque<QString> tail;
        bool reported = false;
        int exitCode = 0;
        QString problem;
    };
    std::vector<RunState> states(static_cast<std::size_t>(n));
    std::vector<int> failures; // in the order they failed
    int finished = 0;
    bool cancelled = false, pumping = false, again = false;
    PlanScheduler scheduler(plan, options.jobs);
    QEventLoop loop;
    std::function<void()> pump;
    // Declared after everything their callbacks use, so destroyed first.
    std::vector<std::unique_ptr<PlanRunProcess>> processes(states.size());

    const auto onFinished = [&](int i, int exitCode, const QString &problem) {
        RunState &s = states[std::size_t(i)];
        if (s.reported)
            return;
        s.reported = true;
        s.exitCode = exitCode;
        s.problem = problem;
        const bool ok = exitCode == 0 && problem.isEmpty();
        scheduler.finished(i, ok);
        if (ok) {
            ++finished;
            log(QStringLiteral("%1: done (%2 of %3 runs finished)").arg(title(i)).arg(finished).arg(n));
        } else {
            failures.push_back(i);
            if (cancelled || (options.cancel && options.cancel->load())) // Ctrl-C reaches the children too
                log(QStringLiteral("%1: stopped (%2)").arg(title(i), problem.isEmpty() ? QStringLiteral("exit code %1").arg(exitCode) : problem));
            else
                log(QStringLiteral("%1: %2; starting nothing more, waiting for the %3 running")
                        .arg(title(i), problem.isEmpty() ? QStringLiteral("failed with exit code %1").arg(exitCode) : problem).arg(scheduler.running()));
        }
        pump();
    };
    pump = [&] {
        if (pumping) { // a run reported from within a starter: go round once more
            again = true;
            return;
        }
        pumping = true;
        do {
            again = false;
            if (!cancelled && options.cancel && options.cancel->load()) {
                cancelled = true;
                scheduler.stop();
                log(QStringLiteral("interrupted: stopping the %1 running run(s)").arg(scheduler.running()));
                for (int i = 0; i < n; ++i)
                    if (processes[std::size_t(i)] && !states[std::size_t(i)].reported)
                        processes[std::size_t(i)]->terminate();
            }
            for (int i : scheduler.next()) {
                if (scheduler.stopped())
                    break;
                scheduler.started(i);
                log(QStringLiteral("%1: started (%2)").arg(title(i), plan.runs[std::size_t(i)].what));
                PlanRunEvents events;
                events.line = [&, i](const QString &line) {
                    std::deque<QString> &tail = states[std::size_t(i)].tail;
                    tail.push_back(line);
                    while (int(tail.size()) > std::max(1, options.tailLines))
                        tail.pop_front();
                    log(QStringLiteral("[%1] %2").arg(plan.runs[std::size_t(i)].name, line));
                };
                events.finished = [&, i](int exitCode, const QString &problem) { onFinished(i, exitCode, problem); };
                processes[std::size_t(i)] = options.start(i, events);
                if (!processes[std::size_t(i)])
                    onFinished(i, -1, QStringLiteral("could not be started"));
            }
            if (scheduler.done())
                loop.quit();
        } while (again);
        pumping = false;
    };

    QTimer poll;
    if (options.cancel) {
        QObject::connect(&poll, &QTimer::timeout, &loop, [&] { pump(); });
        poll.start(std::max(1, options.pollMs));
    }
    QTimer::singleShot(0, &loop, [&] { pump(); });
    loop.exec();
    poll.stop();

    if (cancelled || (options.cancel && options.cancel->load()))
        return makeError(QStringLiteral("interrupted: %1 of %2 runs finished, the others were stopped or not started; the same command "
                                        "goes on from there (finished runs are reused, interrupted ones resumed)").arg(finished).arg(n));
    if (!failures.empty()) {
        const int first = failures.front();
        const RunState &s = states[std::size_t(first)];
        QStringList tail(s.tail.begin(), s.tail.end());
        QString message = QStringLiteral("%1 failed (%2)").arg(title(first), s.problem.isEmpty() ? QStringLiteral("exit code %1").arg(s.exitCode) : s.problem);
        message += tail.isEmpty() ? QStringLiteral(" without output") : QStringLiteral("; its last lines:\n  %1").arg(tail.join(QStringLiteral("\n  ")));
        if (failures.size() > 1) {
            QStringList others;
            for (std::size_t k = 1; k < failures.size(); ++k)
                others << plan.runs[std::size_t(failures[k])].name;
            message += QStringLiteral("\nAlso failed: %1.").arg(others.join(QStringLiteral(", ")));
        }
        message += QStringLiteral("\n%1 of %2 runs finished; nothing more was started.").arg(finished).arg(n);
        return makeError(message);
    }
    return {};
}

namespace {

class ProcessRun final : public PlanRunProcess {
public:
    ProcessRun(const QString &program, const QStringList &arguments, const QProcessEnvironment &environment, int killAfterMs, PlanRunEvents events)
        : m_events(std::move(events)), m_killAfterMs(killAfterMs)
    {
        m_process.setProcessChannelMode(QProcess::MergedChannels);
        m_process.setProcessEnvironment(environment);
#ifdef Q_OS_LINUX
        // A run must not outlive the xtas that started it (a SIGKILL, an OOM kill): the kernel sends it
        // SIGTERM, which it handles like Ctrl+C (its last finished epoch stays; the same command resumes).
        // If the parent died before prctl, the child's parent is no longer it: stop at once (_exit:
        // until exec the child has the parent's SIGTERM handler, which would only set a flag).
        const pid_t parent = getpid();
        m_process.setChildProcessModifier([parent] {
            prctl(PR_SET_PDEATHSIG, SIGTERM);
            if (getppid() != parent)
                _exit(128 + SIGTERM);
        });
#endif
        QObject::connect(&m_process, &QProcess::readyReadStandardOutput, &m_process, [this] { readLines(); });
        QObject::connect(&m_process, &QProcess::errorOccurred, &m_process, [this](QProcess::ProcessError error) {
            if (error == QProcess::FailedToStart)
                report(-1, QStringLiteral("could not start %1: %2").arg(m_process.program(), m_process.errorString()));
        });
        QObject::connect(&m_process, &QProcess::finished, &m_process, [this](int exitCode, QProcess::ExitStatus status) {
            readLines();
            if (!m_partial.isEmpty() && m_events.line)
                m_events.line(QString::fromUtf8(m_partial));
            m_partial.clear();
            report(status == QProcess::NormalExit ? exitCode : -1, status == QProcess::NormalExit ? QString() : QStringLiteral("crashed"));
        });
        m_process.start(program, arguments);
    }

    ~ProcessRun() override
    {
        QObject::disconnect(&m_process, nullptr, nullptr, nullptr);
        if (m_process.state() != QProcess::NotRunning) {
            m_process.kill();
            m_process.waitForFinished(5000);
        }
    }

    void terminate() override
    {
        if (m_process.state() == QProcess::NotRunning)
            return;
        m_process.terminate();
        QTimer::singleShot(m_killAfterMs, &m_process, [this] {
            if (m_process.state() != QProcess::NotRunning)
                m_process.kill();
        });
    }

private:
    void readLines()
    {
        m_partial += m_process.readAllStandardOutput();
        for (qsizetype nl = m_partial.indexOf('\n'); nl >= 0; nl = m_partial.indexOf('\n')) {
            QByteArray line = m_partial.left(nl);
            m_partial.remove(0, nl + 1);
            if (line.endsWith('\r'))
                line.chop(1);
            if (m_events.line)
                m_events.line(QString::fromUtf8(line));
        }
    }

    void report(int exitCode, const QString &problem)
    {
        if (m_reported)
            return;
        m_reported = true;
        if (m_events.finished)
            m_events.finished(exitCode, problem);
    }

    PlanRunEvents m_events;
    int m_killAfterMs;
    QProcess m_process;
    QByteArray m_partial;
    bool m_reported = false;
};

} // namespace

PlanRunStarter processStarter(const QString &program, std::function<QStringList(int index)> arguments, const QProcessEnvironment &environment,
                              int killAfterMs)
{
    return [program, arguments = std::move(arguments), environment, killAfterMs](int index, const PlanRunEvents &events) -> std::unique_ptr<PlanRunProcess> {
        return std::make_unique<ProcessRun>(program, arguments(index), environment, killAfterMs, events);
    };
}

} // namespace xtas
