// Intention and mistakes in the workbench: Live mode draws nothing after the playhead and shows
// what was known at it in the Now / Next panel (scrubbing back shows the past) and the status bar
// names the causal model it runs; the Live action (Ctrl+L) turns it on and off; it refuses an
// offline model with why; detected mistakes become a timeline track and review items that are
// confirmed into the annotation, dismissed or given another span, each undoable and saved.
#include "annotation/annotationeditor.h"
#include "intent/mistake.h"
#include "mainwindow.h"
#include "nownextpanel.h"
#include "reviewpanel.h"
#include "testutil.h"
#include "timelinewidget.h"

#include <QAction>
#include <QJsonArray>
#include <QJsonDocument>
#include <QListWidget>
#include <QTemporaryDir>
#include <QUndoStack>
#include <QtTest>

using namespace xtas;
using xtas::test::Run;
using xtas::test::runXtas;

class TestLiveView : public QObject {
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QString m_sample, m_causal;

    std::unique_ptr<MainWindow> openWindow()
    {
        auto w = std::make_unique<MainWindow>(QString(), nullptr, RecoveryStore(m_dir.filePath(QStringLiteral("recovery"))));
        w->setPrompt([](const QString &, const QString &, QMessageBox::StandardButtons) { return QMessageBox::Yes; });
        QString error;
        if (!w->openDataset(m_sample, &error, true))
            qWarning("%s", qPrintable(error));
        w->selectStream(QStringLiteral("robot_001_left"));
        w->resize(1400, 800);
        w->show();
        return w;
    }

    static const TimelineTrack *track(const MainWindow &w, const QString &name)
    {
        for (const TimelineTrack &t : w.timeline()->tracks())
            if (t.name == name)
                return &t;
        return nullptr;
    }

private Q_SLOTS:
    void initTestCase()
    {
        QStandardPaths::setTestModeEnabled(true);
        m_sample = m_dir.filePath(QStringLiteral("sample"));
        QVERIFY(xtas::test::copyTree(QStringLiteral(XTAS_SOURCE_DIR "/samples/toycar"), m_sample));
        // The sample ships a causal model beside its offline one, and the task model it anticipates with.
        m_causal = m_dir.filePath(QStringLiteral("sample/models/toycar-small-causal"));
        QVERIFY(QFileInfo::exists(m_causal + QStringLiteral("/model.pt")));
        QVERIFY(QFileInfo::exists(m_sample + QStringLiteral("/TASK.json")));
    }

    void liveShowsOnlyWhatWasKnown()
    {
        auto w = openWindow();
        QVERIFY(w->taskModel()); // <dataset>/TASK.json is picked up
        QVERIFY(w->timeline()->hasGroundTruth());
        QString error;
        QVERIFY2(w->setLiveNow(true, &error), qPrintable(error));
        QVERIFY(w->isLive());
        QCOMPARE(w->liveBundle(), m_causal); // the chosen bundle is offline: the dataset's causal one runs
        QCOMPARE(w->activeModelText(), QStringLiteral("Live model: toycar-small-causal")); // the one running, not the chosen one
        QVERIFY(!w->timeline()->hasGroundTruth()); // nothing from the future, the ground truth neither
        const StreamTrace *trace = w->liveTrace(QStringLiteral("robot_001_left"));
        QVERIFY(trace && !trace->frames.empty());
        const int offset = w->dataset().stream(w->dataset().find(QStringLiteral("robot_001_left"))).frameOffset;
        for (int frame : {120, 300, 40}) { // scrubbing back shows the past
            w->seek(frame + offset);
            const TimelineTrack *live = track(*w, QStringLiteral("Live action"));
            QVERIFY(live);
            QCOMPARE(live->segments.back().end, frame + 1); // drawn up to the playhead, not a frame more
            QVERIFY(!track(*w, QStringLiteral("Prediction (left)")));
            const LiveFrame &f = trace->frames[std::size_t(frame)];
            const QString now = w->nowNextPanel()->nowText();
            QVERIFY2(now.contains(QStringLiteral("frame %1").arg(frame)) && now.contains(w->dataset().vocabulary.displayName(f.action)), qPrintable(now));
            QVERIFY2(w->nowNextPanel()->nextText().contains(w->dataset().vocabulary.displayName(f.nextAction)), qPrintable(w->nowNextPanel()->nextText()));
            const TimelineTrack *alerts = track(*w, QStringLiteral("Mistakes"));
            QVERIFY(alerts);
            const std::vector<Mistake> shown = alertsUpTo(*trace, frame);
            QCOMPARE(int(alerts->segments.size()), int(shown.size()));
            for (const Mistake &m : shown)
                QVERIFY(m.detectedAt <= frame);
            QCOMPARE(w->nowNextPanel()->alerts()->count(), int(shown.size()));
        }
        QVERIFY(!alertsUpTo(*trace, int(trace->frames.size()) - 1).empty()); // the sample's test demonstration skips a step
        const QImage shot = w->grab().toImage();
        QVERIFY(!shot.isNull());
        // Another view while Live is on: its own live view, the ground truth still hidden.
        QVERIFY(w->selectStream(QStringLiteral("robot_001_right")));
        QVERIFY(!w->timeline()->hasGroundTruth());
        QTRY_VERIFY_WITH_TIMEOUT(w->liveTrace(QStringLiteral("robot_001_right")) != nullptr, 60000);
        QTRY_VERIFY(track(*w, QStringLiteral("Live action")) != nullptr);
        w->seek(200);
        const int rightOffset = w->dataset().stream(w->dataset().find(QStringLiteral("robot_001_right"))).frameOffset;
        QVERIFY2(w->nowNextPanel()->nowText().contains(QStringLiteral("frame %1").arg(200 - rightOffset)), qPrintable(w->nowNextPanel()->nowText()));
        QVERIFY(!w->timeline()->hasGroundTruth());
        QVERIFY(w->selectStream(QStringLiteral("robot_001_left")));
        // Off again: the ground truth comes back.
        QVERIFY(!w->timeline()->hasGroundTruth());
        QVERIFY(w->setLiveNow(false, &error));
        QVERIFY(!w->isLive());
        QVERIFY(w->timeline()->hasGroundTruth());
        QVERIFY(!track(*w, QStringLiteral("Live action")));
        QCOMPARE(w->activeModelText(), QStringLiteral("Model: toycar-small"));
    }

    // The Live action as a user fires it (Ctrl+L, the menu, the transport button) turns Live on
    // and off; it once crashed the workbench (an empty slot connected to it).
    void liveActionTurnsLiveOnAndOff()
    {
        auto w = openWindow();
        QAction *live = w->action(QStringLiteral("live"));
        QVERIFY(live && live->shortcut() == QKeySequence(Qt::CTRL | Qt::Key_L));
        live->trigger();
        QVERIFY(w->isLive());
        QVERIFY(live->isChecked());
        QVERIFY(!w->timeline()->hasGroundTruth());
        live->trigger();
        QVERIFY(!w->isLive());
        QVERIFY(w->timeline()->hasGroundTruth());
    }

    void liveRefusesWithoutACausalModel()
    {
        const QString away = m_dir.filePath(QStringLiteral("causal-away"));
        QVERIFY(QDir().rename(m_causal, away)); // out of the dataset's models/
        auto w = openWindow();
        QString error;
        QVERIFY(!w->setLiveNow(true, &error));
        QVERIFY2(error.contains(QStringLiteral("not causal")), qPrintable(error));
        QVERIFY(!w->isLive());
        QVERIFY(w->setLive(true) == nullptr);
        QVERIFY(!w->isLive());
        QVERIFY(!w->action(QStringLiteral("live"))->isChecked());
        QVERIFY(QDir().rename(away, m_causal));
    }

    void mistakesAreReviewedIntoTheAnnotation()
    {
        // An `xtas mistakes` folder with two detections on the stream.
        const QString folder = m_dir.filePath(QStringLiteral("mistakes"));
        Mistake a;
        a.type = mistaketype::skippedStep;
        a.step = QStringLiteral("axles");
        a.otherStep = QStringLiteral("wheels");
        a.start = 100;
        a.end = 160;
        a.detectedAt = 107;
        a.reason = QStringLiteral("axles needed before wheels");
        Mistake b = a;
        b.type = mistaketype::repeatedAction;
        b.start = 400;
        b.end = 460;
        b.detectedAt = 430;
        b.reason = QStringLiteral("pick_wheel repeated 5 times");
        QVERIFY(writeMistakesFile(folder + QStringLiteral("/robot_001_left.mistakes.json"), QStringLiteral("stream"), QStringLiteral("robot_001_left"), {a, b}).ok());
        auto w = openWindow();
        QString error;
        QVERIFY2(w->loadMistakes(folder, &error, true), qPrintable(error));
        const TimelineTrack *t = track(*w, QStringLiteral("Mistakes"));
        QVERIFY(t);
        QCOMPARE(int(t->segments.size()), 2);
        QVERIFY(t->tooltip(130).contains(QStringLiteral("axles needed before wheels")));
        // Mistakes come first in the queue.
        QVERIFY(w->reviewQueue().items().size() >= 2);
        QCOMPARE(w->reviewQueue().items()[0].kind, ReviewKind::Mistake);
        QCOMPARE(w->reviewQueue().items()[1].kind, ReviewKind::Mistake);
        w->reviewPanel()->setCurrentIndex(0);
        QVERIFY(w->reviewPanel()->detailsText().contains(QStringLiteral("axles needed before wheels")));
        AnnotationEditor *e = w->currentEditor();
        QVERIFY(e);
        // Confirm: a truth entry in the annotation; undo takes it and the decision back.
        QVERIFY(w->confirmMistake(0));
        QCOMPARE(int(e->document().mistakes.size()), 1);
        QCOMPARE(e->document().mistakes[0].type, mistaketype::skippedStep);
        QCOMPARE(e->document().mistakes[0].start, 100);
        QCOMPARE(w->reviewQueue().items()[0].decision, ReviewDecision::Accepted);
        e->undoStack()->undo();
        QVERIFY(e->document().mistakes.empty());
        QCOMPARE(w->reviewQueue().items()[0].decision, ReviewDecision::Pending);
        // Another span, and a dismissal.
        QVERIFY(w->confirmMistake(0, std::make_pair(90, 150)));
        QCOMPARE(e->document().mistakes[0].start, 90);
        QCOMPARE(e->document().mistakes[0].end, 150);
        QCOMPARE(w->reviewQueue().items()[0].decision, ReviewDecision::Edited);
        QVERIFY(w->dismissMistake(1));
        QCOMPARE(w->reviewQueue().items()[1].decision, ReviewDecision::Rejected);
        QCOMPARE(int(e->document().mistakes.size()), 1);
        // Saved with the annotation, and read back as the demonstration's truth.
        w->action(QStringLiteral("save"))->trigger();
        QVERIFY(!e->isModified());
        auto ds = Dataset::open(m_sample);
        QVERIFY(ds.ok());
        const StreamRef ref = ds->find(QStringLiteral("robot_001_left"));
        auto truth = truthMistakes(*ds, ref.demo);
        QVERIFY2(truth.ok(), qPrintable(truth.error()));
        bool found = false;
        for (const Mistake &m : *truth)
            found = found || (m.type == mistaketype::skippedStep && m.start == 90 + ds->stream(ref).frameOffset);
        QVERIFY(found);
        // The review file holds both decisions.
        const QJsonObject review = QJsonDocument::fromJson(xtas::test::readFile(w->reviewPath())).object();
        QCOMPARE(review.value(QStringLiteral("decisions")).toObject().size(), 2);
        QFile::remove(ds->annotationPath(ref));
        QFile::remove(w->reviewPath());
    }
};

QTEST_MAIN(TestLiveView)
#include "test_liveview.moc"
