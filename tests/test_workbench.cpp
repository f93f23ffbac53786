// The workbench's viewer and annotation editor, driven like a user would: keys, mouse, palette,
// prompts. Runs on a copy of the bundled sample (real H.264 videos of both wrist views).
#include "annotation/playbackclock.h"
#include "datasettreemodel.h"
#include "inspectorpanel.h"
#include "labelpalette.h"
#include "mainwindow.h"
#include "data/labelfile.h"
#include "media/videoframereader.h"
#include "playbackcontroller.h"
#include "testutil.h"
#include "timelinewidget.h"
#include "videopanel.h"

#include <QLineEdit>
#include <QListWidget>
#include <QTableView>
#include <QTemporaryDir>
#include <QTreeView>
#include <QtTest>

using namespace xtas;

namespace {

// Answers every question the window asks with `answer` (a question with named answers with
// `choice`, -1 the button that chooses none), and counts them.
struct ScriptedPrompt {
    QMessageBox::StandardButton answer = QMessageBox::Cancel;
    int choice = -1;
    int asked = 0;
    QString lastText;
    QStringList lastAnswers;
    QString lastNone;
    MainWindow::Prompt fn()
    {
        return [this](const QString &, const QString &text, QMessageBox::StandardButtons) {
            ++asked;
            lastText = text;
            return answer;
        };
    }
    MainWindow::Choice choiceFn()
    {
        return [this](const QString &, const QString &text, const QStringList &answers, const QString &none) {
            ++asked;
            lastText = text;
            lastAnswers = answers;
            lastNone = none;
            return choice;
        };
    }
};

} // namespace

class TestWorkbench : public QObject {
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QString m_sample;
    QString m_recovery;
    ScriptedPrompt m_prompt;

    std::unique_ptr<MainWindow> openWindow(const QString &stream = QStringLiteral("robot_001_right"))
    {
        auto w = std::make_unique<MainWindow>(QString(), nullptr, RecoveryStore(m_recovery));
        w->setPrompt(m_prompt.fn());
        w->setChoice(m_prompt.choiceFn());
        QString error;
        if (!w->openDataset(m_sample, &error, true))
            qWarning("%s", qPrintable(error));
        w->selectStream(stream);
        w->show();
        w->activateWindow();
        w->timeline()->setFocus();
        return w;
    }
    static Segments segmentsOf(const MainWindow &w) { return w.currentEditor()->document().plainSegments(); }

private Q_SLOTS:
    void initTestCase()
    {
        QStandardPaths::setTestModeEnabled(true);
        m_sample = m_dir.filePath(QStringLiteral("sample"));
        m_recovery = m_dir.filePath(QStringLiteral("recovery"));
        QVERIFY(xtas::test::copyTree(QStringLiteral(XTAS_SOURCE_DIR "/samples/toycar"), m_sample));
    }

    void init()
    {
        // A fresh copy of the annotations each time: no test sees another's saves.
        QDir(QDir(m_sample).filePath(QStringLiteral("annotations"))).removeRecursively();
        QDir(m_recovery).removeRecursively();
        m_prompt = ScriptedPrompt();
    }

    void viewsShowTheSameInstantFrameExactly()
    {
        auto w = openWindow();
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        QCOMPARE(w->videoPanel()->viewCount(), 2);
        QCOMPARE(w->timeline()->length(), 699); // max(0 + 699, 3 + 696)
        w->seek(100);
        // The right view starts 3 demonstration frames later: it shows its own frame 97.
        QCOMPARE(w->videoPanel()->view(0)->caption(), QStringLiteral("left  frame 100"));
        QCOMPARE(w->videoPanel()->view(1)->caption(), QStringLiteral("right  frame 97"));
        VideoFrameReader reader;
        QVERIFY(reader.open(QDir(m_sample).filePath(QStringLiteral("videos/robot_001_right.mp4"))).ok());
        auto expected = reader.frame(97);
        QVERIFY(expected.ok());
        QCOMPARE(w->videoPanel()->view(1)->image(), *expected);
        QVERIFY(w->videoPanel()->view(0)->image() != *expected);
        // Before the right view starts there is no frame, and it says so.
        w->seek(1);
        QVERIFY(w->videoPanel()->view(1)->image().isNull());
        QVERIFY(w->videoPanel()->view(1)->message().contains(QStringLiteral("frames 3-698")));
        // grab() captures the drawn frames (a QVideoWidget would be blank).
        w->seek(300);
        const QImage shot = w->videoPanel()->view(0)->grab().toImage();
        QSet<QRgb> colours;
        for (int y = 0; y < shot.height(); y += 7)
            for (int x = 0; x < shot.width(); x += 7)
                colours.insert(shot.pixel(x, y));
        QVERIFY2(colours.size() > 50, qPrintable(QString::number(colours.size())));
        // The inspector counts the selected view's own frames, the demonstration's beside them.
        QVERIFY2(w->inspector()->summaryText().contains(QStringLiteral("Frame 297 of robot_001_right")), qPrintable(w->inspector()->summaryText()));
        QVERIFY(w->inspector()->summaryText().contains(QStringLiteral("demonstration frame 300")));
    }

    void keyboardNavigation()
    {
        auto w = openWindow(QStringLiteral("robot_001_left"));
        QVERIFY(QTest::qWaitForWindowActive(w.get()));
        TimelineWidget *t = w->timeline();
        w->seek(50);
        QTest::keyClick(t, Qt::Key_Right);
        QCOMPARE(w->playhead(), 51);
        QTest::keyClick(t, Qt::Key_Right, Qt::ShiftModifier);
        QCOMPARE(w->playhead(), 61);
        QTest::keyClick(t, Qt::Key_Left, Qt::ShiftModifier);
        QTest::keyClick(t, Qt::Key_Left);
        QCOMPARE(w->playhead(), 50);
        const Segments segs = segmentsOf(*w);
        const int row = segmentAt(segs, 50);
        QCOMPARE(w->currentSegment(), row);
        QTest::keyClick(t, Qt::Key_Home);
        QCOMPARE(w->playhead(), segs[std::size_t(row)].start);
        QTest::keyClick(t, Qt::Key_End);
        QCOMPARE(w->playhead(), segs[std::size_t(row)].end - 1);
        QTest::keyClick(t, Qt::Key_Right, Qt::ControlModifier);
        QCOMPARE(w->playhead(), segs[std::size_t(row + 1)].start);
        QTest::keyClick(t, Qt::Key_PageDown);
        QCOMPARE(w->playhead(), segs[std::size_t(row + 2)].start);
        QTest::keyClick(t, Qt::Key_Left, Qt::ControlModifier);
        QCOMPARE(w->playhead(), segs[std::size_t(row + 1)].start);
        QCOMPARE(t->playhead(), w->playhead());
        QCOMPARE(w->inspector()->table()->currentIndex().row(), row + 1);
        w->seek(0);
        QTest::keyClick(t, Qt::Key_Left); // clamped at the ends
        QCOMPARE(w->playhead(), 0);
        w->seek(100000);
        QCOMPARE(w->playhead(), 698);
        // Speed keys step through 0.25x..4x.
        QTest::keyClick(t, Qt::Key_BracketRight);
        QCOMPARE(w->playback()->speedQuarters(), 8);
        for (int i = 0; i < 5; ++i)
            QTest::keyClick(t, Qt::Key_BracketLeft);
        QCOMPARE(w->playback()->speedQuarters(), 1);
        // The browser keeps its arrow keys: they move the selection, not the playhead.
        w->browser()->setFocus();
        const int before = w->playhead();
        QTest::keyClick(w->browser(), Qt::Key_Down);
        QCOMPARE(w->playhead(), before);
    }

    void editsFromTheKeyboardAreUndoable()
    {
        auto w = openWindow(QStringLiteral("robot_001_left"));
        QVERIFY(QTest::qWaitForWindowActive(w.get()));
        TimelineWidget *t = w->timeline();
        AnnotationEditor *e = w->currentEditor();
        QVERIFY(e);
        const Segments original = segmentsOf(*w);
        const int row = segmentAt(original, 240);
        w->seek(original[std::size_t(row)].start + 5);
        QTest::keyClick(t, Qt::Key_S); // split at the playhead
        QCOMPARE(int(segmentsOf(*w).size()), int(original.size()) + 1);
        QCOMPARE(segmentsOf(*w)[std::size_t(row + 1)].start, original[std::size_t(row)].start + 5);
        QTest::keyClick(t, Qt::Key_1);
        QTest::keyClick(t, Qt::Key_2); // "12" typed quickly: class 12
        QCOMPARE(segmentsOf(*w)[std::size_t(row + 1)].label, 12);
        QTest::keyClick(t, Qt::Key_3); // no class 30 or more: applies at once
        QCOMPARE(segmentsOf(*w)[std::size_t(row + 1)].label, 3);
        QTest::keyClick(t, Qt::Key_1); // could become 10-19: waits
        QCOMPARE(segmentsOf(*w)[std::size_t(row + 1)].label, 3);
        QVERIFY(w->pendingDigitsTimer()->isActive()); // then it applies by itself (the test does not wait for it)
        QCOMPARE(w->pendingDigitsTimer()->interval(), 700);
        w->applyPendingDigits();
        QVERIFY(!w->pendingDigitsTimer()->isActive());
        QCOMPARE(segmentsOf(*w)[std::size_t(row + 1)].label, 1);
        QTest::keyClick(t, Qt::Key_M, Qt::ShiftModifier); // merge with the previous: keeps label 1
        QCOMPARE(segmentsOf(*w)[std::size_t(row)].label, 1);
        QCOMPARE(int(segmentsOf(*w).size()), int(original.size()));
        QTest::keyClick(t, Qt::Key_Delete); // absorbed by the previous segment
        QCOMPARE(int(segmentsOf(*w).size()), int(original.size()) - 1);
        QCOMPARE(segmentsOf(*w)[std::size_t(row - 1)].end, original[std::size_t(row)].end);
        QCOMPARE(e->document().checkConsistency(), QString());
        QCOMPARE(e->undoStack()->count(), 6);
        QVERIFY(w->isWindowModified());
        for (int i = 0; i < 6; ++i)
            QTest::keyClick(t, Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(segmentsOf(*w), original);
        QVERIFY(!w->isWindowModified());
        QTest::keyClick(t, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
        QCOMPARE(int(segmentsOf(*w).size()), int(original.size()) + 1);
        w->action(QStringLiteral("redo"))->trigger();
        QCOMPARE(segmentsOf(*w)[std::size_t(row + 1)].label, 12);
        // The dataset browser marks the stream as modified.
        const QModelIndexList hits = w->browser()->model()->match(w->browser()->model()->index(0, 0), DatasetTreeModel::StreamNameRole,
                                                                  QStringLiteral("robot_001_left"), 1, Qt::MatchRecursive);
        QVERIFY(hits.front().siblingAtColumn(DatasetTreeModel::StatusColumn).data().toString().contains(QStringLiteral("modified")));
        m_prompt.answer = QMessageBox::Discard;
    }

    void draggingABoundaryIsOneUndoStep()
    {
        auto w = openWindow(QStringLiteral("robot_001_right")); // offset 3: drawn shifted
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        TimelineWidget *t = w->timeline();
        t->zoomBy(0.25, 150); // 4x zoom so a few frames are several pixels
        const Segments original = segmentsOf(*w);
        const int b = segmentAt(original, 150);
        const int start = original[std::size_t(b)].start;
        const int y = t->trackRect(0).center().y();
        const int x0 = int(std::lround(t->xOfFrame(start + 3)));
        QTest::mousePress(t, Qt::LeftButton, {}, QPoint(x0, y));
        for (int dx = 1; dx <= 4; ++dx) // several moves, one gesture
            QTest::mouseMove(t, QPoint(int(std::lround(t->xOfFrame(start + 3 + dx))), y));
        QTest::mouseRelease(t, Qt::LeftButton, {}, QPoint(int(std::lround(t->xOfFrame(start + 3 + 4))), y));
        const Segments moved = segmentsOf(*w);
        QCOMPARE(moved[std::size_t(b)].start, start + 4);
        QCOMPARE(moved[std::size_t(b - 1)].end, start + 4);
        QCOMPARE(w->currentEditor()->undoStack()->count(), 1);
        // Dragging past the neighbour stops one frame short of emptying it.
        const int x1 = int(std::lround(t->xOfFrame(start + 7)));
        QTest::mousePress(t, Qt::LeftButton, {}, QPoint(x1, y));
        QTest::mouseMove(t, QPoint(t->plotLeft() + 1, y));
        QTest::mouseRelease(t, Qt::LeftButton, {}, QPoint(t->plotLeft() + 1, y));
        QCOMPARE(segmentsOf(*w)[std::size_t(b)].start, std::max(original[std::size_t(b - 1)].start + 1, int(std::lround(t->frameAtX(t->plotLeft() + 1))) - 3));
        QCOMPARE(w->currentEditor()->document().checkConsistency(), QString());
        w->action(QStringLiteral("undo"))->trigger();
        w->action(QStringLiteral("undo"))->trigger();
        QCOMPARE(segmentsOf(*w), original);
        // An edit in the middle of a drag (Delete shrinks the track) ends the drag: nothing breaks.
        const int steps = w->currentEditor()->undoStack()->index();
        const int last = int(segmentsOf(*w).size()) - 1;
        const int xl = int(std::lround(t->xOfFrame(segmentsOf(*w)[std::size_t(last)].start + 3)));
        t->fitAll();
        const int xLast = int(std::lround(t->xOfFrame(segmentsOf(*w)[std::size_t(last)].start + 3)));
        Q_UNUSED(xl);
        QTest::mousePress(t, Qt::LeftButton, {}, QPoint(xLast, y));
        w->seek(segmentsOf(*w)[std::size_t(last)].start + 3);
        w->action(QStringLiteral("delete"))->trigger();
        QTest::mouseMove(t, QPoint(xLast - 20, y));
        QTest::mouseRelease(t, Qt::LeftButton, {}, QPoint(xLast - 20, y));
        QCOMPARE(w->currentEditor()->undoStack()->index(), steps + 1); // the delete, no drag step
        QCOMPARE(w->currentEditor()->document().checkConsistency(), QString());
        w->action(QStringLiteral("undo"))->trigger();
        t->zoomBy(0.25, 150);
        // A click that is not on a boundary seeks there.
        const int mid = (original[std::size_t(b)].start + original[std::size_t(b)].end) / 2;
        QTest::mouseClick(t, Qt::LeftButton, {}, QPoint(int(t->xOfFrame(mid + 3 + 0.5)), y));
        QCOMPARE(w->playhead(), mid + 3);
        QCOMPARE(w->currentSegment(), b);
    }

    void paletteFindsLabelsByNameAndNumber()
    {
        const Vocabulary v = Vocabulary::toyCarAssembly();
        LabelPalette palette(v, 4);
        QCOMPARE(palette.chosenLabel(), 4);
        QTest::keyClicks(palette.filterEdit(), QStringLiteral("wheel"));
        std::vector<int> wheel;
        for (int c = 0; c < v.size(); ++c)
            if (v.name(c).contains(QStringLiteral("wheel")))
                wheel.push_back(c);
        QCOMPARE(palette.visibleLabels(), wheel);
        QCOMPARE(palette.chosenLabel(), wheel.front());
        QTest::keyClick(palette.filterEdit(), Qt::Key_Down);
        QCOMPARE(palette.chosenLabel(), wheel[1]);
        palette.filterEdit()->clear();
        QTest::keyClicks(palette.filterEdit(), QStringLiteral("12"));
        QCOMPARE(palette.visibleLabels(), std::vector<int>{12});
        palette.filterEdit()->setText(QStringLiteral("unlabelled"));
        QCOMPARE(palette.chosenLabel(), kUnlabelled);
        palette.filterEdit()->setText(QStringLiteral("no such thing"));
        QCOMPARE(palette.chosenLabel(), LabelPalette::kNone);
        QTest::keyClick(palette.filterEdit(), Qt::Key_Return); // nothing to pick: stays open
        QCOMPARE(palette.result(), int(QDialog::Rejected));
    }

    void closingAsksAndSavesAtomically()
    {
        auto w = openWindow(QStringLiteral("robot_001_left"));
        w->seek(10);
        w->action(QStringLiteral("digit7"))->trigger();
        w->applyPendingDigits();
        QVERIFY(w->currentEditor()->isModified());
        m_prompt.answer = QMessageBox::Cancel;
        QVERIFY(!w->close()); // cancelled: still open, still modified
        QCOMPARE(m_prompt.asked, 1);
        QVERIFY(m_prompt.lastText.contains(QStringLiteral("robot_001_left")));
        QVERIFY(w->currentEditor()->isModified());
        const QString path = QDir(m_sample).filePath(QStringLiteral("annotations/robot_001_left.json"));
        QVERIFY(!QFileInfo::exists(path));
        m_prompt.answer = QMessageBox::Save;
        QVERIFY(w->close());
        auto saved = AnnotationDocument::load(path, w->dataset().vocabulary);
        QVERIFY2(saved.ok(), qPrintable(saved.error()));
        QCOMPARE(saved->segments[0].label, 7);
        QCOMPARE(saved->segments[0].source, Provenance::Human);
        QCOMPARE(QDir(QFileInfo(path).absolutePath()).entryList(QDir::Files), QStringList{QStringLiteral("robot_001_left.json")});
        // Reopened, the saved draft is what the editor starts from, and the browser says so.
        auto again = openWindow(QStringLiteral("robot_001_left"));
        QCOMPARE(again->currentEditor()->document().segments[0].label, 7);
        QVERIFY(!again->currentEditor()->isModified());
        const QModelIndexList hits = again->browser()->model()->match(again->browser()->model()->index(0, 0), DatasetTreeModel::StreamNameRole,
                                                                      QStringLiteral("robot_001_left"), 1, Qt::MatchRecursive);
        QCOMPARE(hits.front().siblingAtColumn(DatasetTreeModel::StatusColumn).data().toString(), QStringLiteral("draft"));
    }

    void autosaveIsOfferedBackAfterACrash()
    {
        QString recoveryFile;
        Segments edited;
        {
            auto w = openWindow(QStringLiteral("robot_002_left"));
            QCOMPARE(w->autosaveInterval(), 60000); // on by default, about a minute
            w->seek(200);
            w->action(QStringLiteral("split"))->trigger();
            edited = segmentsOf(*w);
            w->autosaveNow();
            recoveryFile = RecoveryStore(m_recovery).pathFor(m_sample, QStringLiteral("robot_002_left"));
            QVERIFY(QFileInfo::exists(recoveryFile));
            w->setPrompt([](const QString &, const QString &, QMessageBox::StandardButtons) { return QMessageBox::Cancel; });
            w->hide(); // destroyed without closeEvent: as a crash would leave it
        }
        QVERIFY(QFileInfo::exists(recoveryFile));
        m_prompt.choice = 0;
        auto w = openWindow(QStringLiteral("robot_002_left"));
        QCOMPARE(m_prompt.asked, 1);
        QVERIFY(m_prompt.lastText.contains(QStringLiteral("robot_002_left")));
        // Buttons that say what they do.
        QCOMPARE(m_prompt.lastAnswers, QStringList({QStringLiteral("Recover"), QStringLiteral("Discard")}));
        QCOMPARE(m_prompt.lastNone, QStringLiteral("Later"));
        QCOMPARE(segmentsOf(*w), edited);
        QVERIFY(w->currentEditor()->isModified()); // recovered, not yet saved
        w->action(QStringLiteral("undo"))->trigger(); // recovery is one undo step
        QCOMPARE(int(segmentsOf(*w).size()), int(edited.size()) - 1);
        w->action(QStringLiteral("redo"))->trigger();
        w->action(QStringLiteral("save"))->trigger();
        QVERIFY(!QFileInfo::exists(recoveryFile)); // saved: nothing left to recover
        // "Later" keeps an autosave from an earlier session, even through autosaves.
        w->seek(300);
        w->action(QStringLiteral("split"))->trigger();
        w->autosaveNow();
        const QByteArray pending = xtas::test::readFile(recoveryFile);
        w->setPrompt([](const QString &, const QString &, QMessageBox::StandardButtons) { return QMessageBox::Discard; });
        w->hide();
        w.reset(); // another crash
        {
            m_prompt = ScriptedPrompt();
            m_prompt.choice = -1; // Later
            auto later = openWindow(QStringLiteral("robot_002_left"));
            QCOMPARE(m_prompt.asked, 1);
            later->autosaveNow(); // clean editor: the earlier session's file is not its to remove
            QCOMPARE(xtas::test::readFile(recoveryFile), pending);
        }
        m_prompt = ScriptedPrompt();
        m_prompt.choice = 0; // Recover
        w = openWindow(QStringLiteral("robot_002_left"));
        QCOMPARE(m_prompt.asked, 1);
        w->action(QStringLiteral("save"))->trigger();
        edited = segmentsOf(*w); // what is saved now
        // Declining a recovery discards it.
        w->seek(400);
        w->action(QStringLiteral("split"))->trigger();
        w->autosaveNow();
        QVERIFY(QFileInfo::exists(recoveryFile));
        w->setPrompt([](const QString &, const QString &, QMessageBox::StandardButtons) { return QMessageBox::Cancel; });
        w.reset();
        m_prompt = ScriptedPrompt();
        m_prompt.choice = 1; // Discard
        auto w2 = openWindow(QStringLiteral("robot_002_left"));
        QCOMPARE(m_prompt.asked, 1);
        QCOMPARE(segmentsOf(*w2), edited);
        QVERIFY(!QFileInfo::exists(recoveryFile));
    }

    void autosaveOfAStateChangeAloneIsOfferedBack()
    {
        // Marked done (no label changed), autosaved, then a crash: the autosave is work the saved
        // file lacks and must be offered back, not deleted because the segments are the same.
        const QString stream = QStringLiteral("robot_002_right");
        const QString recoveryFile = RecoveryStore(m_recovery).pathFor(m_sample, stream);
        m_prompt = ScriptedPrompt();
        {
            auto w = openWindow(stream);
            QCOMPARE(w->currentEditor()->document().state, AnnotationState::InProgress);
            w->action(QStringLiteral("markDone"))->trigger();
            QCOMPARE(w->currentEditor()->document().state, AnnotationState::Done);
            w->autosaveNow();
            QVERIFY(QFileInfo::exists(recoveryFile));
            w->setPrompt([](const QString &, const QString &, QMessageBox::StandardButtons) { return QMessageBox::Cancel; });
            w->hide(); // destroyed without closeEvent: as a crash would leave it
        }
        m_prompt.choice = 0; // Recover
        auto w = openWindow(stream);
        QCOMPARE(m_prompt.asked, 1);
        QCOMPARE(w->currentEditor()->document().state, AnnotationState::Done);
        QVERIFY(w->currentEditor()->isModified()); // recovered, not yet saved
        w->action(QStringLiteral("save"))->trigger();
        QVERIFY(!QFileInfo::exists(recoveryFile));
    }

    void undoneEditLeavesNoRecovery()
    {
        // Relabel, autosave, undo back to the saved state, quit (no question: nothing changed):
        // the next start must not offer the undone edit back as "closed unexpectedly".
        const QString stream = QStringLiteral("hand_001");
        const QString recoveryFile = RecoveryStore(m_recovery).pathFor(m_sample, stream);
        m_prompt = ScriptedPrompt();
        {
            auto w = openWindow(stream);
            const Segments saved = segmentsOf(*w);
            w->seek(100);
            w->action(QStringLiteral("split"))->trigger();
            w->autosaveNow();
            QVERIFY(QFileInfo::exists(recoveryFile));
            w->action(QStringLiteral("undo"))->trigger();
            QVERIFY(!w->currentEditor()->isModified());
            QCOMPARE(segmentsOf(*w), saved);
            QVERIFY(!QFileInfo::exists(recoveryFile)); // gone with the undo, not at the next tick
            w->seek(150);
            w->action(QStringLiteral("split"))->trigger();
            w->autosaveNow();
            w->action(QStringLiteral("undo"))->trigger();
            QVERIFY(w->close());
        }
        QCOMPARE(m_prompt.asked, 0);
        QVERIFY(!QFileInfo::exists(recoveryFile));
        auto again = openWindow(stream);
        QCOMPARE(m_prompt.asked, 0); // no recovery offered
    }

    void timelineDrawsTracksAndTooltips()
    {
        // A prediction folder for both views: labels shifted from the truth, confidence, sets.
        const QString pred = m_dir.filePath(QStringLiteral("pred"));
        const Vocabulary vocab = Vocabulary::toyCarAssembly();
        for (const QString &stream : {QStringLiteral("robot_001_left"), QStringLiteral("robot_001_right")}) {
            auto truth = readLabelFile(QDir(m_sample).filePath(QStringLiteral("groundTruth/%1.txt").arg(stream)), vocab);
            QVERIFY(truth.ok());
            const int T = int(truth->size()), C = vocab.size();
            FloatMatrix logits(C, T, 0.0f);
            ByteMatrix sets{C, T, std::vector<std::uint8_t>(std::size_t(C) * T, 0)};
            for (int t = 0; t < T; ++t) {
                const int label = (*truth)[std::size_t(t)];
                logits.mutableData()[std::size_t(label) * T + std::size_t(t)] = 3.0f;
                sets.data[std::size_t(label) * T + std::size_t(t)] = 1;
                if (t >= 300 && t < 340) // an uncertain stretch: three labels in the set
                    sets.data[std::size_t((label + 1) % C) * T + std::size_t(t)] = sets.data[std::size_t((label + 2) % C) * T + std::size_t(t)] = 1;
            }
            QVERIFY(writeNpy(QDir(pred).filePath(stream + QStringLiteral(".logits.npy")), logits).ok());
            QVERIFY(writeNpy(QDir(pred).filePath(stream + QStringLiteral(".sets.npy")), sets).ok());
        }
        auto w = openWindow(QStringLiteral("robot_001_left"));
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        QString error;
        QVERIFY2(w->loadPredictions(pred, &error, true), qPrintable(error));
        TimelineWidget *t = w->timeline();
        QStringList names;
        for (const TimelineTrack &track : t->tracks())
            names << track.name;
        // The sample ships a task model (TASK.json): mistakes are looked for in every prediction.
        QCOMPARE(names, (QStringList{QStringLiteral("Prediction (left)"), QStringLiteral("Prediction (right)"), QStringLiteral("Confidence"),
                                     QStringLiteral("Set size"), QStringLiteral("Flagged"), QStringLiteral("Mistakes")}));
        QApplication::processEvents(); // the timeline grows to fit its tracks
        const QImage img = t->grab().toImage();
        // Ground truth and prediction draw the label colour in the middle of a segment.
        const Segments segs = segmentsOf(*w);
        const Segment &s = segs[segs.size() / 2];
        const int x = int(t->xOfFrame((s.start + s.end) / 2.0));
        QCOMPARE(img.pixel(x, t->trackRect(0).center().y()), vocab.color(s.label).rgb());
        QCOMPARE(img.pixel(x, t->trackRect(1).center().y()), vocab.color(s.label).rgb());
        // The set-size strip is darker where the sets are larger.
        const QColor small(img.pixel(int(t->xOfFrame(100)), t->trackRect(4).center().y()));
        const QColor large(img.pixel(int(t->xOfFrame(320)), t->trackRect(4).center().y()));
        QVERIFY2(large.lightness() < small.lightness() - 60, qPrintable(QStringLiteral("%1 %2").arg(small.name(), large.name())));
        // Hover texts: label and frames; set members with probabilities.
        const QString gtTip = t->tooltipAt(QPoint(x, t->trackRect(0).center().y()));
        QVERIFY2(gtTip.contains(vocab.displayName(s.label)) && gtTip.contains(QStringLiteral("frames %1-%2").arg(s.start).arg(s.end - 1)), qPrintable(gtTip));
        const QString setTip = t->tooltipAt(QPoint(int(t->xOfFrame(320.5)), t->trackRect(4).center().y()));
        QVERIFY2(setTip.contains(QStringLiteral("Set size 3")), qPrintable(setTip));
        // The inspector lists the set members under the playhead.
        w->seek(320);
        QVERIFY2(w->inspector()->summaryText().contains(QStringLiteral("prediction set (3)")), qPrintable(w->inspector()->summaryText()));
        // A prediction folder that does not fit is refused with the file named.
        const QString bad = m_dir.filePath(QStringLiteral("bad"));
        QVERIFY(writeNpy(QDir(bad).filePath(QStringLiteral("robot_001_left.logits.npy")), FloatMatrix(vocab.size(), 10)).ok());
        QVERIFY(!w->loadPredictions(bad, &error, true));
        QVERIFY2(error.contains(QStringLiteral("robot_001_left.logits.npy")) && error.contains(QStringLiteral("699")), qPrintable(error));
    }

    void zoomKeepsTheAnchorAndPans()
    {
        auto w = openWindow(QStringLiteral("robot_001_left"));
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        TimelineWidget *t = w->timeline();
        const double fitted = t->framesPerPixel();
        QVERIFY(std::abs(fitted * (t->width() - t->plotLeft()) - 699) < 1.0);
        const double x = t->xOfFrame(400);
        QWheelEvent wheel(QPointF(x, 30), t->mapToGlobal(QPointF(x, 30)), QPoint(), QPoint(0, 240), Qt::NoButton, Qt::NoModifier,
                          Qt::NoScrollPhase, false);
        QApplication::sendEvent(t, &wheel);
        QVERIFY(t->framesPerPixel() < fitted * 0.7);
        QVERIFY(std::abs(t->xOfFrame(400) - x) < 1.0); // the frame under the cursor stays there
        const double first = t->firstFrame();
        t->panBy(50);
        QVERIFY(t->firstFrame() > first);
        w->action(QStringLiteral("zoomFit"))->trigger();
        QCOMPARE(t->firstFrame(), 0.0);
        QCOMPARE(t->framesPerPixel(), fitted);
    }

    // Playback runs on a fake clock the test steps (5 ms a tick, as the timer would at 4x), so
    // what it sees does not depend on how fast the machine decodes.
    void playsAndLoopsInsideTheSegment()
    {
        qint64 now = 0; // before the window: its controller reads it until the end
        auto w = openWindow(QStringLiteral("robot_001_left"));
        PlaybackController *p = w->playback();
        p->setClock([&now] { return now; });
        const StreamInfo &stream = w->dataset().stream(w->dataset().find(QStringLiteral("robot_001_left")));
        const int offset = stream.frameOffset;
        const Segments segs = segmentsOf(*w);
        const Segment s = segs[4];
        QVERIFY(s.end - s.start >= 2);
        w->seek(s.start + offset);
        w->action(QStringLiteral("loop"))->trigger();
        p->setSpeedQuarters(16);
        w->action(QStringLiteral("play"))->trigger();
        QVERIFY(p->isPlaying());
        // Three times round the segment, and a bit: it stays inside and starts over at its start.
        const qint64 loopMs = qint64(s.end - s.start) * 1000 * stream.fps.den / (stream.fps.num * 4);
        int previous = w->playhead(), highest = previous, wraps = 0;
        for (; now < 3 * loopMs + 50; now += 5) {
            p->tick();
            const int frame = w->playhead();
            QVERIFY2(frame >= s.start + offset && frame < s.end + offset, qPrintable(QStringLiteral("frame %1 at %2 ms").arg(frame).arg(now)));
            if (frame < previous) {
                QCOMPARE(previous, s.end + offset - 1); // wrapped from the segment's last frame
                QCOMPARE(frame, s.start + offset);      // to its first
                ++wraps;
            }
            highest = std::max(highest, frame);
            previous = frame;
        }
        QCOMPARE(wraps, 3);
        QCOMPARE(highest, s.end + offset - 1);
        QVERIFY(p->isPlaying());
        w->action(QStringLiteral("play"))->trigger();
        QVERIFY(!p->isPlaying());
        now += 1000; // paused: the clock moves on, the playhead does not
        p->tick();
        QCOMPARE(w->playhead(), previous);

        // Loop off: from 600 to the end (698), where it stops, on the first tick past the end.
        w->action(QStringLiteral("loop"))->trigger();
        w->seek(600);
        w->action(QStringLiteral("play"))->trigger();
        QVERIFY(p->isPlaying());
        const int length = w->timeline()->length();
        QCOMPARE(length, 699);
        const qint64 started = now;
        // Frame 699 (one past the end) is due after 99 frames at 4x.
        const qint64 endMs = started + (qint64(length - 600) * 1000 * stream.fps.den + stream.fps.num * 4 - 1) / (stream.fps.num * 4);
        previous = w->playhead();
        for (; now < endMs; ++now) {
            p->tick();
            QVERIFY2(p->isPlaying(), qPrintable(QStringLiteral("stopped at frame %1 after %2 ms").arg(w->playhead()).arg(now - started)));
            QVERIFY(w->playhead() >= previous && w->playhead() <= 698);
            previous = w->playhead();
        }
        QCOMPARE(w->playhead(), 698); // the last frame was shown while playing
        p->tick();
        QVERIFY(!p->isPlaying()); // stops at the end
        QCOMPARE(w->playhead(), 698);
        now += 1000;
        p->tick();
        QCOMPARE(w->playhead(), 698);
    }

    void screenshotOptionRendersTheWindow()
    {
        const QString png = m_dir.filePath(QStringLiteral("shot.png"));
        QProcess p;
        p.start(QStringLiteral(XTAS_WORKBENCH_BIN), {m_sample, QStringLiteral("--stream"), QStringLiteral("robot_001_left"), QStringLiteral("--screenshot"), png});
        QVERIFY(p.waitForFinished(60000));
        QCOMPARE(p.exitCode(), 0);
        QImage shot(png);
        QCOMPARE(shot.size(), QSize(1600, 900));
        QProcess bad;
        bad.start(QStringLiteral(XTAS_WORKBENCH_BIN), {m_sample, QStringLiteral("--stream"), QStringLiteral("nope"), QStringLiteral("--screenshot"), png});
        QVERIFY(bad.waitForFinished(60000));
        QCOMPARE(bad.exitCode(), 1);
        QVERIFY(QString::fromUtf8(bad.readAllStandardError()).contains(QStringLiteral("no stream named \"nope\"")));
    }
};

QTEST_MAIN(TestWorkbench)
#include "test_workbench.moc"
