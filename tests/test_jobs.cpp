// Background jobs: a worker-thread job reports progress and cancels without stalling the event
// loop; a child-process job runs the real `xtas train` to completion, parses its epochs, cancels
// it (the run keeps its last epoch) and reports a failing run's own error; the queue runs one job
// per lane; settings round-trip through QSettings.
#include "settings/workbenchsettings.h"
#include "jobs/jobqueue.h"
#include "jobs/processjob.h"
#include "jobs/threadjob.h"
#include "synth/synthesizer.h"
#include "testutil.h"

#include <QDeadlineTimer>
#include <QPointer>
#include <QSemaphore>
#include <QSettings>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QThread>
#include <QtTest>

#include <future>

#include <errno.h>
#include <signal.h>

using namespace xtas;

class TestJobs : public QObject {
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QString m_dataset;

private Q_SLOTS:
    void initTestCase()
    {
        SynthConfig c;
        c.handTrain = 2;
        c.handVal = 1;
        c.robotTrain = 1;
        c.robotVal = 1;
        c.robotTest = 0;
        c.robotCal = 0;
        c.lengthScale = 0.2;
        c.videos = false;
        m_dataset = m_dir.filePath(QStringLiteral("ds"));
        QVERIFY(Synthesizer(c).run(m_dataset).ok());
    }

    // The work is held until this thread's event loop has turned 5 times (5 ms timer ticks) beside
    // it, so it cannot get on unless the loop kept going while it ran, however fast the machine;
    // then it runs until cancelled, polling the flag as real work does.
    void threadJobReportsProgressAndCancelsWithoutStalling()
    {
        QSemaphore turns; // one per tick of this thread's timer since the job started
        QThread *gui = QThread::currentThread();
        ThreadJob job(QStringLiteral("busy"), [&turns, gui](const JobContext &context) {
            if (QThread::currentThread() == gui)
                return QStringLiteral("the work ran on the thread that started it");
            context.progress(0.01, QStringLiteral("step 1"));
            const QDeadlineTimer giveUp(60000); // only a thread that never turns its loop gets here
            while (!turns.tryAcquire(5, 10)) { // stands in for a forward pass
                if (context.cancelled() || giveUp.hasExpired())
                    return QStringLiteral("the event loop did not turn while the work ran");
            }
            context.progress(0.02, QStringLiteral("step 2"));
            while (!context.cancelled())
                QThread::msleep(1);
            return QString();
        });
        QSignalSpy finished(&job, &Job::finished);
        int ticks = 0;
        QTimer tick;
        connect(&tick, &QTimer::timeout, [&] {
            ++ticks;
            turns.release();
        });
        job.start();
        QCOMPARE(job.state(), Job::State::Running);
        tick.start(5);
        const auto running = xtas::test::measureResponsiveness([&] { return job.statusText() == QLatin1String("step 2") || job.isFinished(); }, 60000);
        tick.stop();
        QVERIFY2(job.state() == Job::State::Running, qPrintable(job.error()));
        // Past its gate: the loop turned 5 times while the work ran, and its reports arrived.
        QCOMPARE(job.statusText(), QStringLiteral("step 2"));
        QCOMPARE(job.progress(), 0.02);
        QVERIFY2(ticks >= 5, qPrintable(QString::number(ticks)));
        job.cancel();
        const auto cancelling = xtas::test::measureResponsiveness([&] { return !finished.isEmpty(); }, 60000);
        QCOMPARE(finished.count(), 1);
        QCOMPARE(job.state(), Job::State::Cancelled);
        qInfo("GUI-thread event loop while the job ran %lld ms: %d ticks, longest gap %lld ms; while cancelling: longest gap %lld ms",
              running.elapsedMs, running.ticks, running.longestGapMs, cancelling.longestGapMs);
    }

    void threadJobFailureCarriesItsError()
    {
        ThreadJob job(QStringLiteral("bad"), [](const JobContext &) { return QStringLiteral("x.npy: truncated at byte 12"); });
        QSignalSpy finished(&job, &Job::finished);
        job.start();
        QVERIFY(finished.wait(5000));
        QCOMPARE(finished.at(0).at(0).toBool(), false);
        QCOMPARE(job.state(), Job::State::Failed);
        QCOMPARE(job.error(), QStringLiteral("x.npy: truncated at byte 12"));
        QVERIFY(job.log().contains(job.error()));
    }

    // Destroying a job whose work is still running returns at once: the work is asked to stop
    // (the cancel flag), keeps running until it returns, and its reports to the gone job are
    // dropped; its thread then ends and deletes itself. The work is held on a semaphore the test
    // lets go only after the destructor has returned, so a destructor that waited for it could
    // never return.
    void destroyingARunningThreadJobNeverWaits()
    {
        struct Shared {
            QSemaphore entered, release;
            std::atomic<QThread *> thread{nullptr};
            std::atomic<bool> returned{false}, sawCancel{false};
            std::promise<void> reported;
        };
        const auto shared = std::make_shared<Shared>(); // the work outlives the job
        std::future<void> reported = shared->reported.get_future();
        auto *job = new ThreadJob(QStringLiteral("held"), [shared](const JobContext &context) {
            shared->thread = QThread::currentThread();
            shared->entered.release();
            shared->release.acquire();
            shared->sawCancel = context.cancelled();
            context.progress(0.5, QStringLiteral("after the job is gone"));
            context.log(QStringLiteral("a line for no one"));
            shared->reported.set_value();
            shared->returned = true;
            return QString();
        });
        QSignalSpy finished(job, &Job::finished);
        job->start();
        shared->entered.acquire(); // the work runs and is held
        const QPointer<QThread> thread(shared->thread.load());
        QVERIFY(thread);
        delete job; // returns although the work is held
        QVERIFY(!shared->returned);
        QVERIFY(thread && thread->isRunning());
        shared->release.release();
        reported.wait(); // its reports are posted to the application object now
        QVERIFY(thread);
        QVERIFY(thread->wait()); // the thread ends (its object is deleted on this thread's event loop)
        QVERIFY(shared->returned);
        QVERIFY(shared->sawCancel); // the destructor asked it to stop
        // Deliver what the ended work left: its reports (dropped: the job is gone), the thread's
        // deleteLater and the deferred delete.
        QCoreApplication::sendPostedEvents();
        QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
        QVERIFY(thread.isNull()); // the thread object deleted itself
        QCOMPARE(finished.count(), 0); // the job was gone before the work ended
    }

    // Destroying a job whose child still runs returns without waiting for it: the child gets the
    // SIGTERM a cancel sends (a training run saves its last epoch), and its QProcess, let go,
    // reaps it and deletes itself. `sleep` ignores no signal.
    void destroyingARunningProcessJobTerminatesItsChild()
    {
        auto *job = new ProcessJob(QStringLiteral("sleeper"), QStringLiteral("/bin/sh"), {QStringLiteral("-c"), QStringLiteral("exec sleep 30")});
        job->start();
        QProcess *child = job->findChild<QProcess *>();
        QVERIFY(child && child->processId() > 0);
        const pid_t pid = pid_t(child->processId());
        const QPointer<QProcess> process(child);
        QSignalSpy ended(child, &QProcess::finished);
        delete job;
        QVERIFY(process); // not destroyed with the job (~QProcess kills and waits)
        QVERIFY(process->state() != QProcess::NotRunning);
        QVERIFY(process->waitForFinished(-1)); // the test waits; the destructor did not
        QCOMPARE(ended.count(), 1);
        QCOMPARE(ended.at(0).at(1).value<QProcess::ExitStatus>(), QProcess::CrashExit);
        QCOMPARE(ended.at(0).at(0).toInt(), int(SIGTERM)); // terminated, not killed
        QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
        QVERIFY(process.isNull()); // deleted itself once it had reaped the child
        QCOMPARE(::kill(pid, 0), -1); // gone, no zombie left
        QCOMPARE(errno, ESRCH);
    }

    // A child that ignores SIGTERM is still running when the destructor has returned, so the
    // destructor cannot have waited for it; the kill timer (here at once) ends it afterwards.
    void destroyingAJobWhoseChildIgnoresSigtermNeverWaits()
    {
        auto *job = new ProcessJob(QStringLiteral("stubborn"), QStringLiteral("/bin/sh"),
                                   {QStringLiteral("-c"), QStringLiteral("trap '' TERM; echo ready; exec sleep 30")});
        job->setKillAfterMs(0);
        job->start();
        QProcess *child = job->findChild<QProcess *>();
        QVERIFY(child && child->processId() > 0);
        const pid_t pid = pid_t(child->processId());
        // "ready": the trap is set (the first line logged is the command line).
        QTRY_VERIFY_WITH_TIMEOUT(job->log().contains(QStringLiteral("ready")), 60000);
        const QPointer<QProcess> process(child);
        QSignalSpy ended(child, &QProcess::finished);
        delete job;
        QVERIFY(process && process->state() == QProcess::Running);
        QCOMPARE(::kill(pid, 0), 0); // still there after the destructor returned
        QTRY_VERIFY_WITH_TIMEOUT(process.isNull(), 60000); // killed by the timer, reaped, deleted
        QCOMPARE(ended.count(), 1);
        QCOMPARE(ended.at(0).at(0).toInt(), int(SIGKILL));
        QCOMPARE(::kill(pid, 0), -1);
        QCOMPARE(errno, ESRCH);
    }

    // The progress protocol (jobs/trainprogress.h): what one end writes the other reads back.
    void trainProgressLinesRoundTrip()
    {
        TrainEpochLine e;
        e.epoch = 3;
        e.epochs = 40;
        e.loss = 4.2479;
        e.trainAccuracy = 46.72;
        e.learningRate = 4.52e-4;
        e.valLoss = 3.1;
        e.valAccuracy = 51.5;
        e.valEdit = 40.2;
        e.valF1 = 30.1;
        e.seconds = 11.0;
        e.etaSeconds = 1301;
        const QString json = QString::fromUtf8(trainProgressJson(e));
        QVERIFY(!json.contains(QLatin1Char('\n')));
        auto back = parseTrainProgress(json);
        QVERIFY(back);
        QCOMPARE(back->epoch, 3);
        QCOMPARE(back->epochs, 40);
        QCOMPARE(back->loss, 4.2479);
        QCOMPARE(back->trainAccuracy, 46.72);
        QCOMPARE(back->learningRate, 4.52e-4);
        QCOMPARE(*back->valAccuracy, 51.5);
        QCOMPARE(*back->valF1, 30.1);
        QCOMPARE(back->etaSeconds, 1301.0);
        QCOMPARE(trainProgressText(e), QStringLiteral("epoch 3/40 loss 4.2479 train_acc 46.72 lr 4.52e-04 val_loss 3.1000 val_acc 51.50 "
                                                      "val_edit 40.20 val_f1_50 30.10 seconds 11.0 eta 1301"));
        e.valLoss = e.valAccuracy = e.valEdit = e.valF1 = std::nullopt;
        auto noVal = parseTrainProgress(QString::fromUtf8(trainProgressJson(e)));
        QVERIFY(noVal && !noVal->valLoss && !noVal->valAccuracy);
        QVERIFY(!trainProgressText(e).contains(QStringLiteral("val_")));
        // Everything else is no progress.
        for (const char *line : {"xtas train: mstcnpp on robot_train (2 streams)", "epoch 1/2 loss 7.7 train_acc 4.6", "{", "[]",
                                 R"({"event":"start","epoch":1,"epochs":2})",
                                 R"({"event":"epoch","epoch":3,"epochs":2,"loss":1,"train_acc":1,"lr":1,"seconds":1,"eta":1})",
                                 R"({"event":"epoch","epoch":1.5,"epochs":2,"loss":1,"train_acc":1,"lr":1,"seconds":1,"eta":1})",
                                 R"({"event":"epoch","epoch":1,"epochs":2,"loss":-1,"train_acc":1,"lr":1,"seconds":1,"eta":1})",
                                 R"({"event":"epoch","epoch":1,"epochs":2,"train_acc":1,"lr":1,"seconds":1,"eta":1})",
                                 R"({"event":"epoch","epoch":1,"epochs":2,"loss":"1","train_acc":1,"lr":1,"seconds":1,"eta":1})",
                                 R"({"event":"epoch","epoch":1,"epochs":2,"loss":1,"train_acc":1,"lr":1,"seconds":1,"eta":1,"val":{"acc":1}})"})
            QVERIFY2(!parseTrainProgress(QString::fromUtf8(line)), line);
        QVERIFY(parseTrainProgress(QStringLiteral(R"({"event":"epoch","epoch":1,"epochs":2,"loss":1,"train_acc":1,"lr":1,"seconds":1,"eta":1})")));
    }

    // The real child process, to the end: epochs parsed, bundle written.
    void trainJobRunsXtasTrainToCompletion()
    {
        const QString out = m_dir.filePath(QStringLiteral("tiny"));
        TrainJob job(QStringLiteral("tiny"), QStringLiteral(XTAS_BIN),
                     {QStringLiteral("train"), QStringLiteral("--data"), m_dataset, QStringLiteral("--domain"), QStringLiteral("robot"),
                      QStringLiteral("--split"), QStringLiteral("train"), QStringLiteral("--val"), QStringLiteral("val"),
                      QStringLiteral("--stages"), QStringLiteral("1"), QStringLiteral("--layers"), QStringLiteral("2"), QStringLiteral("--maps"),
                      QStringLiteral("8"), QStringLiteral("--epochs"), QStringLiteral("3"), QStringLiteral("--threads"), QStringLiteral("1"),
                      QStringLiteral("--out"), out},
                     out);
        QSignalSpy epochs(&job, &TrainJob::epochFinished);
        QSignalSpy finished(&job, &Job::finished);
        job.start();
        QCOMPARE(job.state(), Job::State::Running);
        // The child is held (SIGSTOP) while this thread's event loop turns 5 times (5 ms timer
        // ticks): it cannot end meanwhile, so the loop went on beside it however fast it trains.
        const QProcess *child = job.findChild<QProcess *>();
        QVERIFY(child && child->processId() > 0);
        const pid_t pid = pid_t(child->processId());
        QCOMPARE(::kill(pid, SIGSTOP), 0);
        int heldTicks = 0;
        {
            QTimer tick;
            connect(&tick, &QTimer::timeout, [&heldTicks] { ++heldTicks; });
            tick.start(5);
            QTRY_VERIFY_WITH_TIMEOUT(heldTicks >= 5 || job.isFinished(), 60000);
        }
        const bool ranBeside = finished.isEmpty() && job.state() == Job::State::Running;
        QCOMPARE(::kill(pid, SIGCONT), 0);
        QVERIFY2(ranBeside, qPrintable(job.log().join(QLatin1Char('\n'))));
        QVERIFY2(heldTicks >= 5, qPrintable(QString::number(heldTicks))); // the child process never held the loop
        const auto loop = xtas::test::measureResponsiveness([&] { return !finished.isEmpty(); }, 120000);
        QVERIFY2(!finished.isEmpty(), qPrintable(job.log().join(QLatin1Char('\n'))));
        QVERIFY2(job.state() == Job::State::Succeeded, qPrintable(job.log().join(QLatin1Char('\n'))));
        QCOMPARE(epochs.count(), 3);
        QCOMPARE(int(job.history().size()), 3);
        QCOMPARE(job.history().back().epoch, 3);
        QVERIFY(job.history().back().valAccuracy.has_value());
        QCOMPARE(job.progress(), 1.0);
        QVERIFY(QFileInfo::exists(out + QStringLiteral("/model.json")));
        QVERIFY(job.log().front().startsWith(QStringLiteral("$ ")));
        qInfo("GUI-thread event loop during the training job (%lld ms): %d ticks, longest gap %lld ms", loop.elapsedMs, loop.ticks, loop.longestGapMs);
    }

    void trainJobCancelsAndReportsErrors()
    {
        const QString out = m_dir.filePath(QStringLiteral("long"));
        TrainJob job(QStringLiteral("long"), QStringLiteral(XTAS_BIN),
                     {QStringLiteral("train"), QStringLiteral("--data"), m_dataset, QStringLiteral("--domain"), QStringLiteral("hand"),
                      QStringLiteral("--split"), QStringLiteral("train"), QStringLiteral("--stages"), QStringLiteral("1"), QStringLiteral("--layers"),
                      QStringLiteral("2"), QStringLiteral("--maps"), QStringLiteral("8"), QStringLiteral("--epochs"), QStringLiteral("100000"),
                      QStringLiteral("--threads"), QStringLiteral("1"), QStringLiteral("--out"), out},
                     out);
        QSignalSpy epochs(&job, &TrainJob::epochFinished);
        QSignalSpy finished(&job, &Job::finished);
        job.start();
        QVERIFY(epochs.wait(60000));
        job.cancel();
        QVERIFY(finished.wait(20000));
        QCOMPARE(job.state(), Job::State::Cancelled);
        QVERIFY(QFileInfo::exists(out + QStringLiteral("/model.json"))); // xtas saved before exiting
        QCOMPARE(job.exitCode(), 130);

        // A run that fails shows xtas's own error line.
        TrainJob bad(QStringLiteral("bad"), QStringLiteral(XTAS_BIN),
                     {QStringLiteral("train"), QStringLiteral("--data"), m_dataset, QStringLiteral("--domain"), QStringLiteral("robot"),
                      QStringLiteral("--split"), QStringLiteral("nosuchsplit"), QStringLiteral("--out"), m_dir.filePath(QStringLiteral("bad"))},
                     QString());
        QSignalSpy badFinished(&bad, &Job::finished);
        bad.start();
        QVERIFY(badFinished.wait(60000));
        QCOMPARE(bad.state(), Job::State::Failed);
        QVERIFY2(bad.error().contains(QStringLiteral("nosuchsplit")), qPrintable(bad.error()));
        // A program that is not there.
        ProcessJob missing(QStringLiteral("missing"), m_dir.filePath(QStringLiteral("no-such-program")), {});
        QSignalSpy missingFinished(&missing, &Job::finished);
        missing.start();
        QTRY_VERIFY_WITH_TIMEOUT(!missingFinished.isEmpty(), 10000);
        QCOMPARE(missing.state(), Job::State::Failed);
        QVERIFY2(missing.error().contains(QStringLiteral("could not be started")), qPrintable(missing.error()));
    }

    // Each compute job's work is held until the test lets it end, so a second compute job started
    // beside it would be seen running, however long the machine takes for anything else.
    void queueRunsOneJobPerLane()
    {
        std::atomic<int> entered{0}, running{0}, maxRunning{0};
        QSemaphore release; // one permit lets one held work end
        const auto work = [&](const JobContext &context) {
            ++entered;
            const int now = ++running;
            for (int seen = maxRunning.load(); now > seen && !maxRunning.compare_exchange_weak(seen, now);) {
            }
            const QDeadlineTimer giveUp(60000); // a failed test lets go of nothing
            bool released = false;
            while (!(released = release.tryAcquire(1, 10)) && !context.cancelled() && !giveUp.hasExpired()) {
            }
            --running;
            return released ? QString() : QStringLiteral("never let go");
        };
        JobQueue queue; // after what its jobs' work uses: its jobs end before that goes
        QList<Job *> jobs;
        for (int i = 0; i < 3; ++i) {
            jobs << new ThreadJob(QStringLiteral("job %1").arg(i), work);
            queue.enqueue(jobs.back());
        }
        QCOMPARE(jobs[0]->state(), Job::State::Running);
        QCOMPARE(jobs[1]->state(), Job::State::Queued);
        jobs[2]->cancel(); // a queued job cancels at once
        QCOMPARE(jobs[2]->state(), Job::State::Cancelled);
        QTRY_COMPARE_WITH_TIMEOUT(entered.load(), 1, 60000); // job 0's work, held
        // The other lane is free: a child process starts beside the running compute job and runs
        // to its end while job 0 is held; job 1 waits its turn all along.
        auto *child = new ProcessJob(QStringLiteral("version"), QStringLiteral(XTAS_BIN), {QStringLiteral("--version")});
        queue.enqueue(child);
        QCOMPARE(child->state(), Job::State::Running);
        QCOMPARE(jobs[0]->state(), Job::State::Running);
        QTRY_VERIFY_WITH_TIMEOUT(child->isFinished(), 60000);
        QCOMPARE(child->state(), Job::State::Succeeded);
        QVERIFY(child->log().join(QLatin1Char('\n')).contains(QStringLiteral("xtas ")));
        QCOMPARE(jobs[1]->state(), Job::State::Queued);
        QCOMPARE(jobs[0]->state(), Job::State::Running);
        QCOMPARE(entered.load(), 1);
        QCOMPARE(running.load(), 1);
        release.release(); // job 0 ends; job 1 starts after it
        QTRY_VERIFY_WITH_TIMEOUT(jobs[0]->isFinished(), 60000);
        QCOMPARE(jobs[0]->state(), Job::State::Succeeded);
        QCOMPARE(jobs[1]->state(), Job::State::Running);
        QTRY_COMPARE_WITH_TIMEOUT(entered.load(), 2, 60000); // job 1's work, held
        QCOMPARE(running.load(), 1);
        release.release();
        QTRY_VERIFY_WITH_TIMEOUT(queue.unfinished().isEmpty(), 60000);
        QCOMPARE(maxRunning.load(), 1);
        QCOMPARE(jobs[1]->state(), Job::State::Succeeded);
        queue.clearFinished();
        QTRY_COMPARE(queue.jobs().size(), 0);
    }

    void settingsRoundTrip()
    {
        QTemporaryDir dir;
        QSettings store(dir.filePath(QStringLiteral("s.ini")), QSettings::IniFormat);
        const WorkbenchSettings defaults = WorkbenchSettings::load(store);
        QCOMPARE(defaults.autosaveSeconds, 60);
        QCOMPARE(defaults.threads, 0);
        WorkbenchSettings s;
        s.vlm.endpoint = QStringLiteral("http://127.0.0.1:8000/v1");
        s.vlm.model = QStringLiteral("Qwen/Qwen2.5-VL-7B-Instruct");
        s.vlm.maxTokens = 32;
        s.vlm.temperature = 0.2;
        s.vlm.timeoutMs = 30000;
        s.threads = 2;
        s.autosaveSeconds = 15;
        s.language = QStringLiteral("de");
        s.modelBundle = QStringLiteral("/data/models/a");
        s.save(store);
        QSettings again(dir.filePath(QStringLiteral("s.ini")), QSettings::IniFormat);
        QVERIFY(WorkbenchSettings::load(again) == s);
        // Damaged values fall back to the defaults, not to "autosave off".
        again.setValue(QStringLiteral("autosaveSeconds"), -5);
        QCOMPARE(WorkbenchSettings::load(again).autosaveSeconds, 60);
        again.setValue(QStringLiteral("autosaveSeconds"), QStringLiteral("soon"));
        QCOMPARE(WorkbenchSettings::load(again).autosaveSeconds, 60);
        again.setValue(QStringLiteral("autosaveSeconds"), 0);
        QCOMPARE(WorkbenchSettings::load(again).autosaveSeconds, 0);
    }
};

QTEST_GUILESS_MAIN(TestJobs)
#include "test_jobs.moc"
