// An experiment's plan run with several runs at a time (`xtas experiment ... --jobs N`,
// core/experiments/parallelplanrunner.h), without training: the scheduler alone (dependencies,
// the limit of N, no launching after a failure), the runner with fake processes that report from
// the event loop (lines prefixed with the run, a failure's tail, every running run finished before
// it returns, cancel terminating the running ones), and the QProcess starter with /bin/sh; on Linux,
// that a run dies with the xtas that started it (this binary run as that parent, then SIGKILLed).
#include "experiments/parallelplanrunner.h"

#include <QEventLoop>
#include <QProcess>
#include <QRegularExpression>
#include <QTimer>
#include <QtTest>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <map>
#include <set>

#ifdef Q_OS_LINUX
#include <cerrno>
#include <csignal>
#include <poll.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace {

// The transfer experiment's shape with two seeds: wave 1 runs 0-3, run 4 after 0, run 5 after 2.
xtas::ExperimentPlan transferLikePlan()
{
    xtas::ExperimentPlan plan;
    plan.experiment = QStringLiteral("transfer");
    for (const QString &name : {QStringLiteral("hand_only_s1"), QStringLiteral("robot_only_s1"), QStringLiteral("hand_only_s2"),
                                QStringLiteral("robot_only_s2"), QStringLiteral("human_to_robot_s1"), QStringLiteral("human_to_robot_s2")})
        plan.runs.push_back({name, name, {}});
    plan.runs[4].after = {0};
    plan.runs[5].after = {2};
    return plan;
}

// A fake run: on the next turn of the event loop it prints its lines and ends with `exitCode`;
// with `hang` it ends only when terminated (exit 130 on the next turn).
class FakeRun final : public xtas::PlanRunProcess {
public:
    FakeRun(xtas::PlanRunEvents events, QStringList lines, int exitCode, bool hang, std::function<void()> onTerminate = {})
        : m_events(std::move(events)), m_onTerminate(std::move(onTerminate))
    {
        if (!hang)
            QTimer::singleShot(0, &m_context, [this, lines, exitCode] { end(lines, exitCode); });
    }
    void terminate() override
    {
        if (m_onTerminate)
            m_onTerminate();
        QTimer::singleShot(0, &m_context, [this] { end({QStringLiteral("terminated")}, 130); });
    }

private:
    void end(const QStringList &lines, int exitCode)
    {
        for (const QString &l : lines)
            m_events.line(l);
        m_events.finished(exitCode, QString());
    }
    xtas::PlanRunEvents m_events;
    std::function<void()> m_onTerminate;
    QObject m_context;
};

// What the runner did, in order: "start 2", "end 2", ...
struct Trace {
    QStringList events;
    std::set<int> ended;
    int running = 0, mostRunning = 0;
    QStringList log;
};

} // namespace

class TestParallelPlanRunner : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void schedulerRespectsDependenciesAndTheLimit()
    {
        const xtas::ExperimentPlan plan = transferLikePlan();
        for (int jobs : {1, 2, 3, 8}) {
            xtas::PlanScheduler s(plan, jobs);
            std::vector<int> order, running;
            std::set<int> succeeded;
            int most = 0;
            while (!s.done()) {
                for (int i : s.next()) {
                    for (int d : plan.runs[std::size_t(i)].after)
                        QVERIFY2(succeeded.count(d), qPrintable(QStringLiteral("jobs %1: run %2 offered before run %3 finished").arg(jobs).arg(i).arg(d)));
                    s.started(i);
                    order.push_back(i);
                    running.push_back(i);
                }
                QVERIFY(s.running() <= jobs);
                QCOMPARE(s.running(), int(running.size()));
                most = std::max(most, s.running());
                QVERIFY(!running.empty());
                // The run started first ends first.
                s.finished(running.front(), true);
                succeeded.insert(running.front());
                running.erase(running.begin());
            }
            QVERIFY(s.succeeded());
            QCOMPARE(int(order.size()), 6);
            QCOMPARE(most, std::min(jobs, 4)); // at most the 4 runs of wave 1 (and the first fine-tuning) at once
            if (jobs == 1)
                QCOMPARE(order, (std::vector<int>{0, 1, 2, 3, 4, 5})); // a local run's order
        }
        // With room to spare a run still waits for its dependency; it comes as soon as that ends.
        xtas::PlanScheduler s(plan, 8);
        QCOMPARE(s.next(), (std::vector<int>{0, 1, 2, 3}));
        for (int i : s.next())
            s.started(i);
        QVERIFY(s.next().empty());
        s.finished(2, true);
        QCOMPARE(s.next(), std::vector<int>{5});
        s.finished(0, true);
        QCOMPARE(s.next(), (std::vector<int>{4, 5}));
        // The limit: two at a time, in index order.
        xtas::PlanScheduler two(plan, 2);
        QCOMPARE(two.next(), (std::vector<int>{0, 1}));
        two.started(0);
        QCOMPARE(two.next(), std::vector<int>{1});
        two.started(1);
        QVERIFY(two.next().empty());
        two.finished(0, true);
        QCOMPARE(two.next(), std::vector<int>{2});
    }

    void schedulerStopsLaunchingAfterAFailure()
    {
        xtas::PlanScheduler s(transferLikePlan(), 2);
        s.started(0);
        s.started(1);
        s.finished(1, false);
        QVERIFY(s.stopped());
        QVERIFY(s.next().empty()); // a free slot, runs 2-3 ready: nothing
        QVERIFY(!s.done());        // run 0 still running
        s.finished(0, true);
        QVERIFY(s.next().empty()); // run 4's dependency is done, still nothing
        QVERIFY(s.done());
        QVERIFY(!s.succeeded());
        // stop() (cancel) the same way.
        xtas::PlanScheduler c(transferLikePlan(), 2);
        c.started(0);
        c.stop();
        QVERIFY(c.next().empty() && !c.done());
        c.finished(0, true);
        QVERIFY(c.done() && !c.succeeded());
    }

    void runnerRunsEveryRunInDependencyOrder()
    {
        const xtas::ExperimentPlan plan = transferLikePlan();
        Trace t;
        xtas::ParallelPlanOptions o;
        o.jobs = 2;
        o.log = [&](const QString &line) { t.log << line; };
        o.start = [&](int i, const xtas::PlanRunEvents &events) -> std::unique_ptr<xtas::PlanRunProcess> {
            for (int d : plan.runs[std::size_t(i)].after)
                if (!t.ended.count(d))
                    t.events << QStringLiteral("run %1 started before run %2 ended").arg(i).arg(d);
            t.events << QStringLiteral("start %1").arg(i);
            t.mostRunning = std::max(t.mostRunning, ++t.running);
            xtas::PlanRunEvents e = events;
            e.finished = [&t, i, inner = events.finished](int code, const QString &problem) {
                t.events << QStringLiteral("end %1").arg(i);
                t.ended.insert(i);
                --t.running;
                inner(code, problem);
            };
            return std::make_unique<FakeRun>(e, QStringList{QStringLiteral("line of %1").arg(i)}, 0, false);
        };
        const auto ok = xtas::runPlanInParallel(plan, o);
        QVERIFY2(ok.ok(), qPrintable(ok.ok() ? QString() : ok.error()));
        QVERIFY2(!t.events.join(QLatin1Char('\n')).contains(QLatin1String("before")), qPrintable(t.events.join(QLatin1Char('\n'))));
        QCOMPARE(int(t.ended.size()), 6);
        QCOMPARE(t.running, 0);
        QCOMPARE(t.mostRunning, 2);
        QVERIFY2(t.log.contains(QStringLiteral("[human_to_robot_s2] line of 5")), qPrintable(t.log.join(QLatin1Char('\n'))));
        QVERIFY2(t.log.contains(QStringLiteral("run 4 of 6 (human_to_robot_s1): started (human_to_robot_s1)")), qPrintable(t.log.join(QLatin1Char('\n'))));
        QVERIFY2(t.log.contains(QStringLiteral("run 5 of 6 (human_to_robot_s2): done (6 of 6 runs finished)")), qPrintable(t.log.join(QLatin1Char('\n'))));
    }

    void runnerStopsLaunchingAfterAFailure()
    {
        const xtas::ExperimentPlan plan = transferLikePlan();
        Trace t;
        xtas::ParallelPlanOptions o;
        o.jobs = 2;
        o.tailLines = 2;
        o.log = [&](const QString &line) { t.log << line; };
        o.start = [&](int i, const xtas::PlanRunEvents &events) -> std::unique_ptr<xtas::PlanRunProcess> {
            t.events << QStringLiteral("start %1").arg(i);
            xtas::PlanRunEvents e = events;
            e.finished = [&t, i, inner = events.finished](int code, const QString &problem) {
                t.events << QStringLiteral("end %1 %2").arg(i).arg(code);
                t.ended.insert(i);
                inner(code, problem);
            };
            // Run 1 fails; the others succeed.
            return std::make_unique<FakeRun>(e, QStringList{QStringLiteral("first"), QStringLiteral("second"), QStringLiteral("last")},
                                             i == 1 ? 3 : 0, false);
        };
        const auto ok = xtas::runPlanInParallel(plan, o);
        QVERIFY(!ok.ok());
        const QString error = ok.error();
        QVERIFY2(error.startsWith(QLatin1String("run 1 of 6 (robot_only_s1) failed (exit code 3); its last lines:\n  second\n  last")), qPrintable(error));
        QVERIFY2(!error.contains(QLatin1String("first")), qPrintable(error));
        QVERIFY2(error.contains(QLatin1String("nothing more was started")), qPrintable(error));
        // Nothing started after the failure; everything started has ended before the return.
        const int failed = int(t.events.indexOf(QStringLiteral("end 1 3")));
        QVERIFY(failed >= 0);
        for (int k = failed + 1; k < t.events.size(); ++k)
            QVERIFY2(!t.events[k].startsWith(QLatin1String("start")), qPrintable(t.events.join(QLatin1Char('\n'))));
        QCOMPARE(int(t.ended.size()), int(t.events.filter(QStringLiteral("start")).size()));
        QVERIFY(t.ended.size() < plan.runs.size());
        QVERIFY2(!t.ended.count(4) || t.events.indexOf(QStringLiteral("start 4")) < failed, qPrintable(t.events.join(QLatin1Char('\n'))));
        QVERIFY2(t.log.filter(QStringLiteral("run 1 of 6 (robot_only_s1): failed with exit code 3; starting nothing more")).size() == 1,
                 qPrintable(t.log.join(QLatin1Char('\n'))));
    }

    void runnerNamesEveryFailureAndRunsThatCannotStart()
    {
        // Both runs of wave 1 fail (one cannot even be started): the first is the error, the other named.
        xtas::ExperimentPlan plan;
        plan.experiment = QStringLiteral("x");
        plan.runs = {{QStringLiteral("a"), QStringLiteral("a"), {}}, {QStringLiteral("b"), QStringLiteral("b"), {}}, {QStringLiteral("c"), QStringLiteral("c"), {0}}};
        xtas::ParallelPlanOptions o;
        o.jobs = 2;
        std::vector<int> started;
        o.start = [&](int i, const xtas::PlanRunEvents &events) -> std::unique_ptr<xtas::PlanRunProcess> {
            started.push_back(i);
            if (i == 1)
                return nullptr;
            return std::make_unique<FakeRun>(events, QStringList{}, 1, false);
        };
        const auto ok = xtas::runPlanInParallel(plan, o);
        QVERIFY(!ok.ok());
        QVERIFY2(ok.error().startsWith(QLatin1String("run 1 of 3 (b) failed (could not be started) without output")), qPrintable(ok.error()));
        QVERIFY2(ok.error().contains(QLatin1String("Also failed: a.")) && ok.error().contains(QLatin1String("0 of 3 runs finished")), qPrintable(ok.error()));
        QCOMPARE(started, (std::vector<int>{0, 1}));
        // A plan whose dependency does not come before the run is refused before anything starts.
        plan.runs[0].after = {2};
        started.clear();
        const auto bad = xtas::runPlanInParallel(plan, o);
        QVERIFY(!bad.ok() && bad.error().contains(QLatin1String("run 0 (a) depends on run 2")));
        QVERIFY(started.empty());
    }

    void cancelTerminatesTheRunningRuns()
    {
        const xtas::ExperimentPlan plan = transferLikePlan();
        std::atomic<bool> cancel{false};
        std::vector<int> started, terminated;
        xtas::ParallelPlanOptions o;
        o.jobs = 2;
        o.cancel = &cancel;
        o.pollMs = 1;
        o.start = [&](int i, const xtas::PlanRunEvents &events) -> std::unique_ptr<xtas::PlanRunProcess> {
            started.push_back(i);
            if (started.size() == 2)
                cancel.store(true); // Ctrl-C while both run
            return std::make_unique<FakeRun>(events, QStringList{}, 0, true, [&terminated, i] { terminated.push_back(i); });
        };
        const auto ok = xtas::runPlanInParallel(plan, o);
        QVERIFY(!ok.ok());
        QVERIFY2(ok.error().startsWith(QLatin1String("interrupted: 0 of 6 runs finished")), qPrintable(ok.error()));
        QCOMPARE(started, (std::vector<int>{0, 1}));
        std::sort(terminated.begin(), terminated.end());
        QCOMPARE(terminated, (std::vector<int>{0, 1}));
        // Cancelled before anything started: nothing starts.
        started.clear();
        const auto before = xtas::runPlanInParallel(plan, o);
        QVERIFY(!before.ok() && before.error().startsWith(QLatin1String("interrupted")));
        QVERIFY(started.empty());
    }

    void processStarterReadsLinesAndExitCodes()
    {
        // Real child processes (/bin/sh): stdout and stderr lines, a last line without newline, the exit code.
        xtas::ExperimentPlan plan;
        plan.experiment = QStringLiteral("sh");
        plan.runs = {{QStringLiteral("ok"), QStringLiteral("ok"), {}}, {QStringLiteral("bad"), QStringLiteral("bad"), {}},
                     {QStringLiteral("later"), QStringLiteral("later"), {1}}};
        xtas::ParallelPlanOptions o;
        o.jobs = 2;
        QStringList log;
        o.log = [&](const QString &line) { log << line; };
        o.start = xtas::processStarter(QStringLiteral("/bin/sh"), [](int i) {
            return QStringList{QStringLiteral("-c"), i == 1 ? QStringLiteral("echo out1; echo err1 >&2; printf 'no newline'; exit 3")
                                                            : QStringLiteral("echo out%1; echo err%1 >&2").arg(i)};
        });
        const auto ok = xtas::runPlanInParallel(plan, o);
        QVERIFY(!ok.ok());
        QVERIFY2(ok.error().startsWith(QLatin1String("run 1 of 3 (bad) failed (exit code 3); its last lines:\n")), qPrintable(ok.error()));
        QVERIFY2(ok.error().contains(QLatin1String("  err1\n  no newline")), qPrintable(ok.error()));
        QVERIFY2(log.contains(QStringLiteral("[ok] out0")) && log.contains(QStringLiteral("[ok] err0")) && log.contains(QStringLiteral("[bad] out1")),
                 qPrintable(log.join(QLatin1Char('\n'))));
        QVERIFY2(log.filter(QStringLiteral("(later)")).isEmpty(), qPrintable(log.join(QLatin1Char('\n'))));
        // A program that is not there.
        o.start = xtas::processStarter(QStringLiteral("/nonexistent/xtas"), [](int) { return QStringList(); });
        const auto missing = xtas::runPlanInParallel(plan, o);
        QVERIFY(!missing.ok());
        QVERIFY2(missing.error().contains(QLatin1String("could not start /nonexistent/xtas")), qPrintable(missing.error()));
    }

    void processStarterTerminatesOnCancel()
    {
        // `cat` waits on its stdin for ever; cancel sends it SIGTERM.
        xtas::ExperimentPlan plan;
        plan.experiment = QStringLiteral("cat");
        plan.runs = {{QStringLiteral("a"), QStringLiteral("a"), {}}, {QStringLiteral("b"), QStringLiteral("b"), {0}}};
        std::atomic<bool> cancel{false};
        xtas::ParallelPlanOptions o;
        o.jobs = 2;
        o.cancel = &cancel;
        o.pollMs = 1;
        QStringList log;
        o.log = [&](const QString &line) {
            log << line;
            if (line.contains(QLatin1String("started")))
                cancel.store(true);
        };
        o.start = xtas::processStarter(QStringLiteral("/bin/cat"), [](int) { return QStringList(); });
        const auto ok = xtas::runPlanInParallel(plan, o);
        QVERIFY(!ok.ok());
        QVERIFY2(ok.error().startsWith(QLatin1String("interrupted: 0 of 2 runs finished")), qPrintable(ok.error()));
        QVERIFY2(log.filter(QStringLiteral("run 0 of 2 (a): stopped")).size() == 1, qPrintable(log.join(QLatin1Char('\n'))));
        QVERIFY2(log.filter(QStringLiteral("(b): started")).isEmpty(), qPrintable(log.join(QLatin1Char('\n'))));
    }

    void runsDieWithTheirParent()
    {
#if !defined(Q_OS_LINUX) || !defined(SYS_pidfd_open)
        QSKIP("the parent-death signal is Linux only (and waiting on it needs pidfd_open)");
#else
        // This binary as `xtas experiment`: its one run echoes its pid and sleeps. SIGKILL the parent
        // (it cannot clean up); the run must end on its own. The waits are hang guards only: a run
        // that outlives them is the failure, and is killed so that no test leaves it behind.
        QProcess parent;
        parent.setProcessChannelMode(QProcess::ForwardedErrorChannel);
        parent.start(QCoreApplication::applicationFilePath(), {QStringLiteral("--plan-parent")});
        QVERIFY2(parent.waitForStarted(60000), qPrintable(parent.errorString()));
        QByteArray out;
        qint64 pid = 0;
        while (pid == 0 && parent.waitForReadyRead(60000)) {
            out += parent.readAll();
            const auto match = QRegularExpression(QStringLiteral("\\[sleeper\\] pid (\\d+)\n")).match(QString::fromUtf8(out));
            if (match.hasMatch())
                pid = match.captured(1).toLongLong();
        }
        QVERIFY2(pid > 0, out.constData());
        const int pidfd = int(syscall(SYS_pidfd_open, pid_t(pid), 0));
        if (pidfd < 0 && (errno == ENOSYS || errno == EPERM)) { // an old kernel, or a sandbox that refuses it
            parent.kill();
            parent.waitForFinished(60000);
            ::kill(pid_t(pid), SIGKILL);
            QSKIP("pidfd_open is not available here to wait on another process with");
        }
        QVERIFY2(pidfd >= 0, "the run must still be there while its parent lives");
        parent.kill();
        QVERIFY(parent.waitForFinished(60000));
        pollfd wait{pidfd, POLLIN, 0};
        int ready = 0;
        do
            ready = poll(&wait, 1, 60000); // readable once the run has exited
        while (ready < 0 && errno == EINTR);
        close(pidfd);
        if (ready != 1)
            ::kill(pid_t(pid), SIGKILL);
        QCOMPARE(ready, 1);
#endif
    }
};

// `--plan-parent`: the parent of runsDieWithTheirParent, a plan of one run that never ends by itself.
int runPlanParent(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    xtas::ExperimentPlan plan;
    plan.experiment = QStringLiteral("sleep");
    plan.runs = {{QStringLiteral("sleeper"), QStringLiteral("sleeper"), {}}};
    xtas::ParallelPlanOptions o;
    o.log = [](const QString &line) {
        std::fputs(qPrintable(line + QLatin1Char('\n')), stdout);
        std::fflush(stdout);
    };
    o.start = xtas::processStarter(QStringLiteral("/bin/sh"), [](int) {
        return QStringList{QStringLiteral("-c"), QStringLiteral("echo pid $$; exec sleep 100000")};
    });
    return xtas::runPlanInParallel(plan, o).ok() ? 0 : 1;
}

int main(int argc, char **argv)
{
    if (argc > 1 && qstrcmp(argv[1], "--plan-parent") == 0)
        return runPlanParent(argc, argv);
    QCoreApplication app(argc, argv);
    TestParallelPlanRunner test;
    QTEST_SET_MAIN_SOURCE_PATH
    return QTest::qExec(&test, argc, argv);
}
#include "test_parallel_plan_runner.moc"
