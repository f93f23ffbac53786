// Background jobs: a worker-thread job reports progress and cancels without stalling the event
// loop; a child-process job runs the real `xtas train` to completion, parses its epochs, cancels
// it (the run keeps its last epoch) and reports a failing run's own error; the queue runs one job
// per lane; settings round-trip through QSettings.
#include "app/workbenchsettings.h"
#include "jobs/jobqueue.h"
#include "jobs/processjob.h"
#include "jobs/threadjob.h"
#include "synth/synthesizer.h"
#include "testutil.h"

#include <QElapsedTimer>
#include <QSettings>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QThread>
#include <QtTest>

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

    void threadJobReportsProgressAndCancelsWithoutStalling()
    {
        std::atomic<int> steps{0};
        ThreadJob job(QStringLiteral("busy"), [&steps](const JobContext &context) {
            for (int i = 0; i < 100000 && !context.cancelled(); ++i) {
                QThread::msleep(2); // stands in for a forward pass
                ++steps;
                if (i % 10 == 0)
                    context.progress(i / 1000.0, QStringLiteral("step %1").arg(i));
            }
            return QString();
        });
        QSignalSpy finished(&job, &Job::finished);
        job.start();
        QCOMPARE(job.state(), Job::State::Running);
        const auto running = xtas::test::measureResponsiveness([&] { return steps.load() > 100; }, 10000);
        QVERIFY(job.progress() > 0);
        QVERIFY(job.statusText().startsWith(QStringLiteral("step")));
        job.cancel();
        const auto cancelling = xtas::test::measureResponsiveness([&] { return !finished.isEmpty(); }, 10000);
        QCOMPARE(finished.count(), 1);
        QCOMPARE(job.state(), Job::State::Cancelled);
        qInfo("GUI-thread event loop while the job ran %lld ms: %d ticks, longest gap %lld ms; while cancelling: longest gap %lld ms",
              running.elapsedMs, running.ticks, running.longestGapMs, cancelling.longestGapMs);
        // The loop kept turning while the work ran (>= 200 ms of 2 ms steps); blocked, it would
        // have seen one tick.
        QVERIFY2(running.ticks >= 5, qPrintable(QString::number(running.ticks)));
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

    void parsesTrainEpochLines()
    {
        auto e = parseTrainEpochLine(QStringLiteral("epoch 3/40 loss 4.2479 train_acc 46.72 lr 4.52e-04 val_loss 3.1 val_acc 51.5 val_edit 40.2 val_f1_50 30.1 seconds 11.0 eta 1301"));
        QVERIFY(e);
        QCOMPARE(e->epoch, 3);
        QCOMPARE(e->epochs, 40);
        QCOMPARE(e->loss, 4.2479);
        QCOMPARE(e->trainAccuracy, 46.72);
        QCOMPARE(*e->valAccuracy, 51.5);
        QCOMPARE(*e->valF1, 30.1);
        QCOMPARE(e->etaSeconds, 1301.0);
        auto noVal = parseTrainEpochLine(QStringLiteral("epoch 1/2 loss 7.7 train_acc 4.6 lr 1e-4 seconds 0.2 eta 1"));
        QVERIFY(noVal && !noVal->valLoss);
        QVERIFY(!parseTrainEpochLine(QStringLiteral("xtas train: mstcnpp on robot_train (2 streams)")));
        QVERIFY(!parseTrainEpochLine(QStringLiteral("epoch x/2 loss 1")));
        QVERIFY(!parseTrainEpochLine(QStringLiteral("epoch 1/2 loss nan? train_acc")));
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
        QVERIFY(loop.ticks >= 5); // the child process never held the loop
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

    void queueRunsOneJobPerLane()
    {
        JobQueue queue;
        std::atomic<int> running{0}, maxRunning{0};
        const auto work = [&](const JobContext &) {
            maxRunning = std::max(maxRunning.load(), ++running);
            QThread::msleep(30);
            --running;
            return QString();
        };
        QList<Job *> jobs;
        for (int i = 0; i < 3; ++i) {
            jobs << new ThreadJob(QStringLiteral("job %1").arg(i), work);
            queue.enqueue(jobs.back());
        }
        QCOMPARE(jobs[0]->state(), Job::State::Running);
        QCOMPARE(jobs[1]->state(), Job::State::Queued);
        jobs[2]->cancel(); // a queued job cancels at once
        QCOMPARE(jobs[2]->state(), Job::State::Cancelled);
        // The other lane is free: a child process starts beside the running compute job.
        auto *child = new ProcessJob(QStringLiteral("version"), QStringLiteral(XTAS_BIN), {QStringLiteral("--version")});
        queue.enqueue(child);
        QCOMPARE(child->state(), Job::State::Running);
        QCOMPARE(jobs[0]->state(), Job::State::Running);
        QTRY_VERIFY_WITH_TIMEOUT(queue.unfinished().isEmpty(), 10000);
        QCOMPARE(maxRunning.load(), 1);
        QCOMPARE(child->state(), Job::State::Succeeded);
        QVERIFY(child->log().join(QLatin1Char('\n')).contains(QStringLiteral("xtas ")));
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
