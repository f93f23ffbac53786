// The model in the loop, driven through the workbench: inference jobs on the sample's bundled
// model become tracks without blocking the GUI; the review queue's accept / reject / relabel are
// undo steps that write the ground truth (provenance vlm) and persist; accept-all shows the Edit
// change; the VLM is asked in the background; fine-tuning runs the real `xtas train` child.
#include "finetunedialog.h"
#include "ml/backboneprobe.h"
#include "jobs/jobqueue.h"
#include "jobs/processjob.h"
#include "jobs/threadjob.h"
#include "jobspanel.h"
#include "mainwindow.h"
#include "ml/modelbundle.h"
#include "reviewpanel.h"
#include "scriptedserver.h"
#include "settingsdialog.h"
#include "testutil.h"
#include "timelinewidget.h"
#include "trainingcurves.h"
#include "inspectorpanel.h"
#include "videopanel.h"

#include <QComboBox>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLineEdit>
#include <QListWidget>
#include <QPlainTextEdit>
#include <QPointer>
#include <QScopeGuard>
#include <QSemaphore>
#include <QSpinBox>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QThread>
#include <QTimer>
#include <QtTest>

#include <atomic>
#include <signal.h>
#include <memory>

using namespace xtas;

namespace {
// A fake `xtas train` for the closing tests: says "started" once its SIGTERM handling (`trap`) is
// set, then runs until the test creates `go` beside it.
QString fakeTrainer(const QTemporaryDir &dir, const QString &trap)
{
    const QString fake = dir.filePath(QStringLiteral("fake-xtas.sh"));
    test::writeFile(fake, QStringLiteral("#!/bin/sh\ntrap %1 TERM\necho started\nwhile [ ! -f '%2' ]; do sleep 0.02; done\n")
                              .arg(trap, dir.filePath(QStringLiteral("go")))
                              .toUtf8());
    QFile::setPermissions(fake, QFileDevice::ReadOwner | QFileDevice::WriteOwner | QFileDevice::ExeOwner);
    return fake;
}
} // namespace

class TestModelLoop : public QObject {
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QString m_sample;
    QMessageBox::StandardButton m_answer = QMessageBox::Yes;
    QString m_asked;

    std::unique_ptr<MainWindow> openWindow(const QString &stream = QStringLiteral("robot_001_left"), const QString &dataset = QString())
    {
        auto w = std::make_unique<MainWindow>(QString(), nullptr, RecoveryStore(m_dir.filePath(QStringLiteral("recovery"))));
        w->setPrompt([this](const QString &, const QString &text, QMessageBox::StandardButtons) {
            m_asked = text;
            return m_answer;
        });
        QString error;
        if (!w->openDataset(dataset.isEmpty() ? m_sample : dataset, &error, true))
            qWarning("%s", qPrintable(error));
        w->selectStream(stream);
        w->show();
        return w;
    }

    // Inference on the selected stream with the bundled model, waited for.
    static void infer(MainWindow &w, const QStringList &streams)
    {
        Job *job = w.runInference(streams);
        QVERIFY(job);
        QTRY_VERIFY_WITH_TIMEOUT(job->isFinished(), 60000);
        QVERIFY2(job->state() == Job::State::Succeeded, qPrintable(job->error()));
    }

private Q_SLOTS:
    void initTestCase()
    {
        QStandardPaths::setTestModeEnabled(true);
        qputenv("XTAS_CLI", XTAS_BIN);
        m_sample = m_dir.filePath(QStringLiteral("sample"));
        QVERIFY(xtas::test::copyTree(QStringLiteral(XTAS_SOURCE_DIR "/samples/toycar"), m_sample));
        // These tests are about the segment review loop: without the sample's task model no mistake
        // items join the queue (test_liveview reviews those).
        QVERIFY(QFile::remove(m_sample + QStringLiteral("/TASK.json")));
    }

    void init()
    {
        QDir(QDir(m_sample).filePath(QStringLiteral("annotations"))).removeRecursively();
        m_answer = QMessageBox::Yes;
        m_asked.clear();
    }

    void inferenceRunsInTheBackgroundAndBecomesTracks()
    {
        auto w = openWindow();
        QVERIFY(w->modelBundle().endsWith(QStringLiteral("models/toycar-small"))); // the dataset's own model
        // The work is held at its first progress report (model loaded, no stream done) until this
        // thread's event loop has turned 3 times (5 ms timer ticks) beside it: it can only finish if
        // it is computed off the GUI thread, however fast the machine infers.
        struct Gate {
            QSemaphore turns;
            std::atomic<int> state{0}; // 1 held and let go, -1 reported from the GUI thread, -2 the loop never turned
        };
        const auto gate = std::make_shared<Gate>(); // shared: the work may outlive a failed test
        ThreadJob::setProgressHookForTests([gate, gui = QThread::currentThread()] {
            if (gate->state.load() != 0)
                return;
            if (QThread::currentThread() == gui)
                gate->state = -1;
            else
                gate->state = gate->turns.tryAcquire(3, 60000) ? 1 : -2;
        });
        Job *job = w->runInference(w->currentDemonstrationStreams());
        ThreadJob::setProgressHookForTests({}); // for this job only
        QVERIFY(job);
        QCOMPARE(job->state(), Job::State::Running);
        QTimer tick;
        connect(&tick, &QTimer::timeout, [gate] { gate->turns.release(); });
        tick.start(5);
        const auto loop = xtas::test::measureResponsiveness([job] { return job->isFinished(); }, 60000);
        tick.stop();
        QCOMPARE(job->state(), Job::State::Succeeded);
        qInfo("GUI-thread event loop during inference on a demonstration (%lld ms): %d ticks, longest gap %lld ms",
              loop.elapsedMs, loop.ticks, loop.longestGapMs);
        QCOMPARE(gate->state.load(), 1); // computed off the GUI thread, which kept turning meanwhile
        QStringList names;
        for (const TimelineTrack &t : w->timeline()->tracks())
            names << t.name;
        QCOMPARE(names, (QStringList{QStringLiteral("Prediction (left)"), QStringLiteral("Prediction (right)"), QStringLiteral("Confidence"),
                                     QStringLiteral("Set size"), QStringLiteral("Flagged")}));
        w->seek(300);
        QVERIFY2(w->inspector()->summaryText().contains(QStringLiteral("prediction set")), qPrintable(w->inspector()->summaryText()));
        QVERIFY(!w->reviewQueue().items().empty());
        // Cancelling a queued / running inference leaves the GUI responsive and keeps what finished.
        QStringList all;
        for (const StreamRef ref : w->dataset().allStreams())
            all << w->dataset().stream(ref).name;
        Job *many = w->runInference(all);
        many->cancel();
        (void)xtas::test::measureResponsiveness([many] { return many->isFinished(); }, 60000);
        QCOMPARE(many->state(), Job::State::Cancelled);
    }

    void reviewAcceptRejectRelabelAreUndoable()
    {
        auto w = openWindow();
        infer(*w, {QStringLiteral("robot_001_left")});
        ReviewPanel *panel = w->reviewPanel();
        const int n = int(w->reviewQueue().items().size());
        QVERIFY(n >= 3);
        QCOMPARE(panel->list()->count(), n);
        // Most uncertain first.
        for (int i = 1; i < n; ++i)
            QVERIFY(w->reviewQueue().items()[std::size_t(i - 1)].meanSetSize >= w->reviewQueue().items()[std::size_t(i)].meanSetSize);
        // Suggestions as `xtas vlm` writes them, for the first two items.
        const Vocabulary &v = w->dataset().vocabulary;
        QJsonArray suggestions;
        for (int i = 0; i < 2; ++i) {
            const ReviewItem &item = w->reviewQueue().items()[std::size_t(i)];
            suggestions.append(QJsonObject{{QStringLiteral("start"), item.segment.start}, {QStringLiteral("end"), item.segment.end},
                                           {QStringLiteral("current"), v.name(item.segment.label)},
                                           {QStringLiteral("suggested"), v.name((item.segment.label + 1) % v.size())},
                                           {QStringLiteral("accepted"), false}, {QStringLiteral("answer"), QStringLiteral("I see: %1").arg(i)}});
        }
        const QString file = m_dir.filePath(QStringLiteral("suggestions.json"));
        xtas::test::writeFile(file, QJsonDocument(QJsonObject{{QStringLiteral("streams"), QJsonArray{QJsonObject{
                                        {QStringLiteral("stream"), QStringLiteral("robot_001_left")}, {QStringLiteral("suggestions"), suggestions}}}}}).toJson());
        QString error;
        QVERIFY2(w->loadSuggestions(file, &error, true), qPrintable(error));
        const ReviewItem first = w->reviewQueue().items()[0];
        QCOMPARE(first.suggested, (first.segment.label + 1) % v.size());
        panel->setCurrentIndex(0);
        QVERIFY(panel->detailsText().contains(QStringLiteral("VLM suggests")));
        QCOMPARE(panel->answerText(), QStringLiteral("I see: 0"));
        QVERIFY(!panel->thumbnail(1)->image().isNull()); // the flagged frame from the real video

        // Accept from the keyboard: the ground truth takes the suggestion, provenance vlm.
        AnnotationEditor *e = w->currentEditor();
        const FrameLabels before = e->document().labels();
        w->findChild<QTabWidget *>(QStringLiteral("sideTabs"))->setCurrentWidget(panel);
        w->activateWindow();
        panel->list()->setFocus();
        QVERIFY(QTest::qWaitForWindowActive(w.get()));
        QTest::keyClick(panel->list(), Qt::Key_A);
        QCOMPARE(w->reviewQueue().items()[0].decision, ReviewDecision::Accepted);
        const int seg = segmentAt(e->document().plainSegments(), first.segment.start);
        QCOMPARE(e->document().segments[std::size_t(seg)].start, first.segment.start);
        QCOMPARE(e->document().segments[std::size_t(seg)].end, first.segment.end);
        QCOMPARE(e->document().segments[std::size_t(seg)].label, first.suggested);
        QCOMPARE(e->document().segments[std::size_t(seg)].source, Provenance::Vlm);
        QCOMPARE(panel->currentIndex(), 1); // on to the next pending item
        QVERIFY(!QFileInfo::exists(w->reviewPath())); // decisions are written with the annotation save
        // Undo restores the frames and the decision.
        w->action(QStringLiteral("undo"))->trigger();
        QCOMPARE(e->document().labels(), before);
        QCOMPARE(w->reviewQueue().items()[0].decision, ReviewDecision::Pending);
        w->action(QStringLiteral("redo"))->trigger();
        QCOMPARE(w->reviewQueue().items()[0].decision, ReviewDecision::Accepted);
        // Reject: no frames change; undoable too.
        const FrameLabels accepted = e->document().labels();
        QVERIFY(w->rejectSuggestion(1));
        QCOMPARE(w->reviewQueue().items()[1].decision, ReviewDecision::Rejected);
        QCOMPARE(e->document().labels(), accepted);
        w->action(QStringLiteral("undo"))->trigger();
        QCOMPARE(w->reviewQueue().items()[1].decision, ReviewDecision::Pending);
        // An item without a suggestion cannot be accepted, but can be relabelled by hand.
        QVERIFY(!w->acceptSuggestion(2));
        QVERIFY(w->relabelReviewItem(2, 4));
        QCOMPARE(w->reviewQueue().items()[2].decision, ReviewDecision::Relabelled);
        const ReviewItem third = w->reviewQueue().items()[2];
        QCOMPARE(e->document().labels()[std::size_t(third.segment.start)], 4);
        QCOMPARE(e->document().segments[std::size_t(segmentAt(e->document().plainSegments(), third.segment.start))].source, Provenance::Human);
        // Decisions are written with the annotations: a window closed without saving leaves none.
        QVERIFY(!QFileInfo::exists(w->reviewPath()));
        m_answer = QMessageBox::Discard;
        QVERIFY(w->close());
        w.reset();
        {
            auto discarded = openWindow();
            infer(*discarded, {QStringLiteral("robot_001_left")});
            QCOMPARE(discarded->reviewQueue().pendingCount(), n);
            QVERIFY(discarded->acceptSuggestion(discarded->reviewQueue().indexOf(first.key())) == false); // no suggestions loaded here
            QVERIFY(discarded->relabelReviewItem(0, 4));
            QVERIFY(discarded->rejectSuggestion(1));
            m_answer = QMessageBox::Save; // closing saves: the annotations and the decisions
            QVERIFY(discarded->close());
        }
        QVERIFY(QFileInfo::exists(QDir(m_sample).filePath(QStringLiteral("annotations/review.json"))));
        auto again = openWindow();
        infer(*again, {QStringLiteral("robot_001_left")});
        QCOMPARE(again->reviewQueue().items()[0].decision, ReviewDecision::Relabelled);
        QCOMPARE(again->reviewQueue().items()[0].finalLabel, 4);
        QCOMPARE(again->reviewQueue().items()[1].decision, ReviewDecision::Rejected);
        QCOMPARE(again->reviewQueue().pendingCount(), n - 2);
        if (!qEnvironmentVariableIsEmpty("XTAS_SHOT_DIR")) {
            again->findChild<QTabWidget *>(QStringLiteral("sideTabs"))->setCurrentIndex(1);
            again->resize(1600, 900);
            QApplication::processEvents();
            again->grab().save(QDir(qEnvironmentVariable("XTAS_SHOT_DIR")).filePath(QStringLiteral("review.png")));
        }
        // Another dataset: the queue is not carried over.
        const QString other = m_dir.filePath(QStringLiteral("other"));
        QVERIFY(xtas::test::copyTree(m_sample, other));
        QVERIFY(again->openDataset(other, nullptr, true));
        QVERIFY(again->reviewQueue().items().empty());
        m_answer = QMessageBox::Discard;
    }

    void acceptAllShowsTheEditChangeAndIsOneStepPerStream()
    {
        auto w = openWindow();
        infer(*w, {QStringLiteral("robot_001_left")});
        const Vocabulary &v = w->dataset().vocabulary;
        // Suggest the ground truth's own label for every flagged segment: edit-safe keeps them.
        auto truth = w->dataset().loadLabels(w->dataset().find(QStringLiteral("robot_001_left")));
        QVERIFY(truth.ok());
        QJsonArray list;
        for (const ReviewItem &item : w->reviewQueue().items())
            list.append(QJsonObject{{QStringLiteral("start"), item.segment.start}, {QStringLiteral("end"), item.segment.end},
                                    {QStringLiteral("current"), v.name(item.segment.label)},
                                    {QStringLiteral("suggested"), v.name((*truth)[std::size_t((item.segment.start + item.segment.end) / 2)])},
                                    {QStringLiteral("accepted"), false}, {QStringLiteral("answer"), QString()}});
        const QString file = m_dir.filePath(QStringLiteral("all.json"));
        xtas::test::writeFile(file, QJsonDocument(QJsonObject{{QStringLiteral("streams"), QJsonArray{QJsonObject{
                                        {QStringLiteral("stream"), QStringLiteral("robot_001_left")}, {QStringLiteral("suggestions"), list}}}}}).toJson());
        QVERIFY(w->loadSuggestions(file, nullptr, true));
        const int steps = w->currentEditor()->undoStack()->count();
        m_answer = QMessageBox::Yes;
        const int kept = w->acceptAll(AcceptRule::EditSafe);
        QVERIFY2(m_asked.contains(QStringLiteral("Edit of the prediction")), qPrintable(m_asked));
        QVERIFY(kept > 0);
        QCOMPARE(w->currentEditor()->undoStack()->count(), steps + 1);
        QCOMPARE(w->reviewQueue().pendingCount(), int(w->reviewQueue().items().size()) - kept);
        // Saved, every accepted decision is in review.json (only the first one reached it before).
        w->action(QStringLiteral("save"))->trigger();
        const QJsonObject decisions = QJsonDocument::fromJson(xtas::test::readFile(w->reviewPath())).object();
        int accepted = 0;
        for (const QJsonValue &v : decisions.value(QStringLiteral("decisions")).toObject())
            accepted += v.toObject().value(QStringLiteral("decision")).toString() == QLatin1String("accepted");
        QVERIFY2(accepted == kept, qPrintable(QString::fromUtf8(xtas::test::readFile(w->reviewPath()))));
        w->action(QStringLiteral("undo"))->trigger();
        QCOMPARE(w->reviewQueue().pendingCount(), int(w->reviewQueue().items().size()));
        m_answer = QMessageBox::No; // declined: nothing happens
        QCOMPARE(w->acceptAll(AcceptRule::SetSafe), 0);
        QCOMPARE(w->currentEditor()->undoStack()->index(), steps);
        m_answer = QMessageBox::Discard;
    }

    void asksTheVlmInTheBackground()
    {
        auto w = openWindow();
        infer(*w, {QStringLiteral("robot_001_left")});
        WorkbenchSettings s = w->settings();
        s.vlm.endpoint = QString();
        w->applySettings(s);
        QVERIFY(!w->askVlm(QStringLiteral("robot_001_left"))); // no endpoint: says so
        s.vlm.endpoint = QStringLiteral("simulate:accuracy=1,seed=3");
        w->applySettings(s);
        Job *job = w->askVlm(QStringLiteral("robot_001_left"));
        QVERIFY(job);
        QTRY_VERIFY_WITH_TIMEOUT(job->isFinished(), 60000);
        QVERIFY2(job->state() == Job::State::Succeeded, qPrintable(job->error()));
        // A perfect simulated VLM: every answer it gives is the ground truth of the segment.
        auto truth = w->dataset().loadLabels(w->dataset().find(QStringLiteral("robot_001_left")));
        QVERIFY(truth.ok());
        int suggested = 0;
        for (const ReviewItem &item : w->reviewQueue().items()) {
            if (item.suggested < 0)
                continue;
            ++suggested;
            const int middle = (item.segment.start + item.segment.end) / 2;
            QCOMPARE(item.suggested, (*truth)[std::size_t(middle)]);
        }
        QVERIFY(suggested > 0);
        QStringList names;
        for (const TimelineTrack &t : w->timeline()->tracks())
            names << t.name;
        QVERIFY(names.contains(QStringLiteral("VLM suggestions")));
        m_answer = QMessageBox::Discard;
    }

    // Cancelling the VLM job aborts its open request at once: the server takes the request and
    // never answers, the client would wait 10 minutes; the job ends Cancelled long before, shows
    // no suggestions, and the GUI thread (where the server lives) kept turning meanwhile.
    void askingTheVlmCanBeCancelled()
    {
        QTemporaryDir dir;
        const QString fresh = dir.filePath(QStringLiteral("sample"));
        QVERIFY(xtas::test::copyTree(QStringLiteral(XTAS_SOURCE_DIR "/samples/toycar"), fresh));
        auto w = openWindow(QStringLiteral("robot_001_left"), fresh);
        infer(*w, {QStringLiteral("robot_001_left")});
        QVERIFY(!w->reviewQueue().items().empty());
        test::ScriptedServer server; // in this (the GUI) thread: it only hears the request while this thread turns
        test::Reply hang;
        hang.hang = true;
        server.script = {hang};
        WorkbenchSettings s = w->settings();
        s.vlm.endpoint = server.endpoint();
        s.vlm.model = QStringLiteral("scripted");
        s.vlm.timeoutMs = 10 * 60 * 1000; // a cancel that does not abort waits this long: the QTRY below fails first
        s.vlm.retries = 0;
        s.vlm.cacheDir.clear();
        w->applySettings(s);
        Job *job = w->askVlm(QStringLiteral("robot_001_left"));
        QVERIFY(job);
        QPointer<Job> alive(job);
        const auto asked = xtas::test::measureResponsiveness([&] { return job->isFinished() || (job->state() == Job::State::Running && !server.requests.empty()); }, 60000);
        QVERIFY2(job->state() == Job::State::Running, qPrintable(job->error()));
        QVERIFY2(!server.requests.empty(), "the VLM request never reached the server");
        QVERIFY(server.requests.front().startsWith("POST "));
        QVERIFY(asked.ticks > 0);
        job->cancel();
        const auto cancelling = xtas::test::measureResponsiveness([&] { return !alive || job->isFinished(); }, 60000);
        QVERIFY(alive);
        QVERIFY2(job->isFinished(), "cancelling did not abort the open VLM request");
        QCOMPARE(job->state(), Job::State::Cancelled);
        QVERIFY(cancelling.ticks > 0); // the event loop turned while the job wound down
        qInfo("GUI-thread event loop while the VLM job was cancelled (%lld ms): %d ticks, longest gap %lld ms", cancelling.elapsedMs,
              cancelling.ticks, cancelling.longestGapMs);
        QApplication::processEvents();
        const StreamOverlay *overlay = w->session()->overlay(QStringLiteral("robot_001_left"));
        QVERIFY(overlay);
        QVERIFY(overlay->suggestions.empty());
        for (const ReviewItem &item : w->reviewQueue().items())
            QCOMPARE(item.suggested, -1);
        m_answer = QMessageBox::Discard;
    }

    void fineTuningRunsXtasTrainAndOffersTheBundle()
    {
        auto w = openWindow();
        FineTuneDialog dialog(w->dataset(), w->modelBundle(), 1);
        QCOMPARE(dialog.splitBox()->currentText(), QStringLiteral("robot_train"));
        dialog.epochsBox()->setValue(2);
        const QString out = m_dir.filePath(QStringLiteral("ft"));
        dialog.outputEdit()->setText(out);
        QCOMPARE(dialog.validate(), QString());
        QStringList args = dialog.arguments();
        QVERIFY(args.contains(QStringLiteral("--init")) && args.contains(w->modelBundle()));
        QCOMPARE(args.mid(args.indexOf(QStringLiteral("--epochs")), 2), (QStringList{QStringLiteral("--epochs"), QStringLiteral("2")}));
        QVERIFY(!args.contains(QStringLiteral("--dropout-masks"))); // by default as the source drew them
        dialog.dropoutMasksBox()->setCurrentIndex(dialog.dropoutMasksBox()->findData(QStringLiteral("fast")));
        args = dialog.arguments();
        QCOMPARE(args.mid(args.indexOf(QStringLiteral("--dropout-masks")), 2), (QStringList{QStringLiteral("--dropout-masks"), QStringLiteral("fast")}));
        m_answer = QMessageBox::Yes; // "use the new bundle?"
        Job *job = w->startTraining(args, out);
        const auto loop = xtas::test::measureResponsiveness([job] { return job->isFinished(); }, 180000);
        QVERIFY2(job->state() == Job::State::Succeeded, qPrintable(job->log().join(QLatin1Char('\n'))));
        qInfo("GUI-thread event loop during fine-tuning (%lld ms): %d ticks, longest gap %lld ms", loop.elapsedMs, loop.ticks, loop.longestGapMs);
        QApplication::processEvents(); // the "use it?" question comes right after the job
        QCOMPARE(int(qobject_cast<TrainJob *>(job)->history().size()), 2);
        QCOMPARE(w->modelBundle(), out);
        auto trained = ModelBundle::read(out);
        QVERIFY2(trained.ok(), qPrintable(trained.error()));
        QCOMPARE(trained->config.dropoutMasks, QStringLiteral("fast"));
        w->jobsPanel()->select(job);
        QCOMPARE(w->jobsPanel()->curves()->pointCount(), 2);
        QVERIFY(w->jobsPanel()->logView()->toPlainText().contains(QStringLiteral("epoch 2/2")));
        QVERIFY(dialog.validate().isEmpty() == false); // the output now holds a model: refused
        // A job that fails shows its error.
        Job *bad = w->startTraining({QStringLiteral("train"), QStringLiteral("--data"), m_sample, QStringLiteral("--split"), QStringLiteral("nope"),
                                     QStringLiteral("--out"), m_dir.filePath(QStringLiteral("bad"))}, m_dir.filePath(QStringLiteral("bad")));
        QTRY_VERIFY_WITH_TIMEOUT(bad->isFinished(), 60000);
        QCOMPARE(bad->state(), Job::State::Failed);
        QVERIFY2(bad->error().contains(QStringLiteral("nope")), qPrintable(bad->error()));
    }

    void closingAsksAboutRunningJobs()
    {
        auto w = openWindow();
        Job *job = w->startTraining({QStringLiteral("train"), QStringLiteral("--data"), m_sample, QStringLiteral("--domain"), QStringLiteral("robot"),
                                     QStringLiteral("--split"), QStringLiteral("train"), QStringLiteral("--epochs"), QStringLiteral("100000"),
                                     QStringLiteral("--stages"), QStringLiteral("1"), QStringLiteral("--layers"), QStringLiteral("2"),
                                     QStringLiteral("--threads"), QStringLiteral("1"), QStringLiteral("--out"), m_dir.filePath(QStringLiteral("long"))},
                                    m_dir.filePath(QStringLiteral("long")));
        QTRY_VERIFY_WITH_TIMEOUT(!qobject_cast<TrainJob *>(job)->history().empty(), 60000);
        MainWindow::setCloseGraceMsForTests(24 * 3600 * 1000); // only the run's end closes the window
        const auto restoreGrace = qScopeGuard([] { MainWindow::setCloseGraceMsForTests(15000); });
        m_answer = QMessageBox::No;
        QVERIFY(!w->close());
        QVERIFY(m_asked.contains(job->title()));
        QCOMPARE(job->state(), Job::State::Running);
        m_answer = QMessageBox::Yes;
        QVERIFY(!w->close()); // cancelled: the window closes itself once the run has saved and exited
        QVERIFY(w->isVisible());
        QTRY_VERIFY_WITH_TIMEOUT(!w->isVisible(), 60000);
        QCOMPARE(job->state(), Job::State::Cancelled);
    }

    // Closing with a running job cancels it and waits for it without a nested event loop: close()
    // returns at once, the window stays (and asks nothing more when closed again meanwhile), and
    // closes itself when the job has ended.
    void closingWaitsForCancelledJobsWithoutBlocking()
    {
        QTemporaryDir dir;
        const QByteArray cli = qgetenv("XTAS_CLI"); // the real one (initTestCase), for the other tests
        qputenv("XTAS_CLI", fakeTrainer(dir, QStringLiteral("'echo saved; exit 130'")).toUtf8());
        MainWindow::setCloseGraceMsForTests(24 * 3600 * 1000); // only the job's end closes the window
        const auto restore = qScopeGuard([cli] {
            qputenv("XTAS_CLI", cli);
            MainWindow::setCloseGraceMsForTests(15000);
        });
        auto w = openWindow();
        Job *job = w->startTraining({QStringLiteral("train")}, dir.filePath(QStringLiteral("out")));
        QTRY_VERIFY_WITH_TIMEOUT(job->log().contains(QStringLiteral("started")), 60000);
        m_answer = QMessageBox::Yes;
        m_asked.clear();
        QVERIFY(!w->close());
        QVERIFY(m_asked.contains(job->title()));
        QVERIFY(w->isVisible());
        QCOMPARE(job->state(), Job::State::Running); // SIGTERM sent; its end is not waited for here
        m_asked.clear();
        QVERIFY(!w->close()); // closing already: nothing asked, nothing changes
        QVERIFY(m_asked.isEmpty());
        QTRY_VERIFY_WITH_TIMEOUT(!w->isVisible(), 60000);
        QCOMPARE(job->state(), Job::State::Cancelled);
        QVERIFY(job->log().contains(QStringLiteral("saved")));
        QVERIFY(m_asked.isEmpty());
    }

    // A job that does not end when cancelled (its child ignores SIGTERM) holds the window only
    // for the grace (here none): then it closes, and destroying it does not wait for the child.
    void closingGivesUpOnJobsAfterTheGrace()
    {
        QTemporaryDir dir;
        const QByteArray cli = qgetenv("XTAS_CLI"); // the real one (initTestCase), for the other tests
        qputenv("XTAS_CLI", fakeTrainer(dir, QStringLiteral("''")).toUtf8());
        MainWindow::setCloseGraceMsForTests(0);
        const auto restore = qScopeGuard([cli] {
            qputenv("XTAS_CLI", cli);
            MainWindow::setCloseGraceMsForTests(15000);
        });
        auto w = openWindow();
        auto *job = qobject_cast<ProcessJob *>(w->startTraining({QStringLiteral("train")}, dir.filePath(QStringLiteral("out"))));
        QVERIFY(job);
        job->setKillAfterMs(24 * 3600 * 1000); // no SIGKILL while the test runs: the child ends when told
        QTRY_VERIFY_WITH_TIMEOUT(job->log().contains(QStringLiteral("started")), 60000);
        const QProcess *child = job->findChild<QProcess *>();
        QVERIFY(child && child->processId() > 0);
        const pid_t pid = pid_t(child->processId());
        m_answer = QMessageBox::Yes;
        QVERIFY(!w->close());
        QVERIFY(w->isVisible());
        QTRY_VERIFY_WITH_TIMEOUT(!w->isVisible(), 60000); // the grace has passed
        QCOMPARE(job->state(), Job::State::Running);      // still: it ignores SIGTERM
        w.reset();                                        // returns; the child still runs
        QCOMPARE(::kill(pid, 0), 0);
        test::writeFile(dir.filePath(QStringLiteral("go")), "");
        QTRY_VERIFY_WITH_TIMEOUT(::kill(pid, 0) != 0, 60000); // ended and reaped in the background
    }

    // Streams without features get them from a background `xtas extract`, then run inference.
    void extractsMissingFeaturesThenInfers()
    {
        const QString ds = m_dir.filePath(QStringLiteral("nofeatures"));
        QVERIFY(xtas::test::copyTree(m_sample, ds));
        QVERIFY(QFile::remove(QDir(ds).filePath(QStringLiteral("features/robot_001_left.npy"))));
        const QString manifest = QDir(ds).filePath(QStringLiteral("dataset.json"));
        QJsonObject root = QJsonDocument::fromJson(xtas::test::readFile(manifest)).object();
        QJsonArray demos = root.value(QStringLiteral("demonstrations")).toArray();
        for (int d = 0; d < demos.size(); ++d) {
            QJsonObject demo = demos[d].toObject();
            QJsonArray streams = demo.value(QStringLiteral("streams")).toArray();
            for (int i = 0; i < streams.size(); ++i) {
                QJsonObject st = streams[i].toObject();
                if (st.value(QStringLiteral("name")).toString() == QLatin1String("robot_001_left"))
                    st.remove(QStringLiteral("features"));
                streams[i] = st;
            }
            demo.insert(QStringLiteral("streams"), streams);
            demos[d] = demo;
        }
        root.insert(QStringLiteral("demonstrations"), demos);
        xtas::test::writeFile(manifest, QJsonDocument(root).toJson());
        // A stand-in backbone: 192 numbers per clip (the channel means, repeated).
        const QString backbone = m_dir.filePath(QStringLiteral("standin.pt"));
        QVERIFY(probe::saveScriptModule(backbone, QStringLiteral("def forward(self, x):\n    return x.mean(dim=[2, 3, 4]).repeat(1, 64)\n")).ok());

        auto w = std::make_unique<MainWindow>(QString(), nullptr, RecoveryStore(m_dir.filePath(QStringLiteral("recovery"))));
        w->setPrompt([](const QString &, const QString &, QMessageBox::StandardButtons) { return QMessageBox::Discard; });
        QString error;
        QVERIFY2(w->openDataset(ds, &error, true), qPrintable(error));
        QVERIFY(w->selectStream(QStringLiteral("robot_001_left")));
        Job *before = w->runInference({QStringLiteral("robot_001_left")});
        QTRY_VERIFY_WITH_TIMEOUT(before->isFinished(), 60000);
        QCOMPARE(before->state(), Job::State::Failed);
        QVERIFY2(before->error().contains(QStringLiteral("no features")), qPrintable(before->error()));

        Job *extract = w->startFeatureExtraction(backbone);
        QTRY_VERIFY_WITH_TIMEOUT(extract->isFinished(), 300000);
        QVERIFY2(extract->state() == Job::State::Succeeded, qPrintable(extract->log().join(QLatin1Char('\n'))));
        const StreamInfo &s = w->dataset().stream(w->dataset().find(QStringLiteral("robot_001_left")));
        QVERIFY(!s.features.isEmpty());
        auto features = w->dataset().loadFeatures(w->dataset().find(QStringLiteral("robot_001_left")));
        QVERIFY2(features.ok(), qPrintable(features.error()));
        QCOMPARE(features->rows(), 192);
        QCOMPARE(features->cols(), 699); // the frame count the labels use
        QCOMPARE(w->currentStream(), QStringLiteral("robot_001_left"));
        infer(*w, {QStringLiteral("robot_001_left")});
    }

    void settingsDialogEditsEverySetting()
    {
        WorkbenchSettings s;
        s.vlm.endpoint = QStringLiteral("http://a/v1");
        s.language = QStringLiteral("de");
        s.autosaveSeconds = 30;
        SettingsDialog dialog(s);
        QCOMPARE(dialog.settings().vlm.endpoint, s.vlm.endpoint);
        QVERIFY(dialog.settings() == s);
        dialog.endpointEdit()->setText(QStringLiteral(" http://b/v1 "));
        dialog.languageBox()->setCurrentIndex(dialog.languageBox()->findData(QStringLiteral("zh_CN")));
        dialog.autosaveBox()->setValue(0);
        const WorkbenchSettings edited = dialog.settings();
        QCOMPARE(edited.vlm.endpoint, QStringLiteral("http://b/v1"));
        QCOMPARE(edited.language, QStringLiteral("zh_CN"));
        QCOMPARE(edited.autosaveSeconds, 0);
        auto w = openWindow();
        QVERIFY(w->isAutosaveActive());
        w->applySettings(edited);
        QVERIFY(!w->isAutosaveActive()); // 0: off
        s.autosaveSeconds = 20;
        w->applySettings(s);
        QCOMPARE(w->autosaveInterval(), 20000);
    }
};

QTEST_MAIN(TestModelLoop)
#include "test_modelloop.moc"
