// The workbench between sessions and its small courtesies (issue 16): the annotator's name as
// the author of edits, recent datasets, picking up where the last session stopped, status
// messages for undo and redo, shortcuts in tooltips, a stream marked done or approved, and a
// problem met opening a dataset kept in the status line.
// Settings go to a temporary folder.
#include "datasettreemodel.h"
#include "inspectorpanel.h"
#include "jobs/jobqueue.h"
#include "jobs/threadjob.h"
#include "jobspanel.h"
#include "mainwindow.h"
#include "reviewpanel.h"
#include "settingsdialog.h"
#include "testutil.h"
#include "timelinewidget.h"
#include "trainingcurves.h"

#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QPlainTextEdit>
#include <QProcess>
#include <QScrollBar>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTableView>
#include <QToolButton>
#include <QTreeView>
#include <QTemporaryDir>
#include <QtTest>

using namespace xtas;

namespace {

const QString kSample = QStringLiteral(XTAS_SOURCE_DIR "/samples/toycar");

QString statusOf(const MainWindow &w)
{
    const QLabel *l = w.statusBar()->findChild<QLabel *>();
    return l ? l->text() : QString();
}

QStringList recentEntries(const MainWindow &w)
{
    QStringList out;
    const QMenu *menu = w.findChild<QMenu *>(QStringLiteral("recentMenu"));
    if (!menu)
        return {QStringLiteral("<no menu>")};
    for (const QAction *a : menu->actions())
        if (!a->isSeparator() && a->objectName() != QLatin1String("clearRecent"))
            out << a->text() + (a->isEnabled() ? QString() : QStringLiteral(" (gone)"));
    return out;
}

} // namespace

class TestWorkbenchSession : public QObject {
    Q_OBJECT
private:
    QTemporaryDir m_dir;

    QString freshSample(const QString &name)
    {
        const QString ds = m_dir.filePath(name);
        QDir(ds).removeRecursively();
        return test::copyTree(kSample, ds) ? ds : QString();
    }
    // A window on a fresh copy of the sample with `stream` selected; null (with a warning) when
    // that fails.
    std::unique_ptr<MainWindow> windowOn(const QString &copy, const QString &stream)
    {
        auto w = std::make_unique<MainWindow>(QString());
        QString error;
        const QString ds = freshSample(copy);
        if (ds.isEmpty() || !w->openDataset(ds, &error, true) || !w->selectStream(stream)) {
            qWarning("cannot open %s at %s: %s", qPrintable(ds), qPrintable(stream), qPrintable(error));
            return nullptr;
        }
        return w;
    }
    // Every test starts from no settings at all.
    void clearSettings()
    {
        QSettings store;
        store.clear();
        store.sync();
    }

private Q_SLOTS:
    void initTestCase()
    {
        QStandardPaths::setTestModeEnabled(true);
        QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, m_dir.filePath(QStringLiteral("settings")));
    }
    void init() { clearSettings(); }

    void annotatorNameIsTheAuthorOfEdits()
    {
        auto w = windowOn(QStringLiteral("author"), QStringLiteral("robot_001_left"));
        QVERIFY(w);
        WorkbenchSettings s = w->settings();
        s.annotator = QStringLiteral("Ada Lovelace");
        w->applySettings(s);
        w->seek(200);
        w->action(QStringLiteral("split"))->trigger();
        const auto &segments = w->currentEditor()->document().segments;
        const int row = segmentAt(w->currentEditor()->document().plainSegments(), 200);
        QCOMPARE(segments[std::size_t(row)].author, QStringLiteral("Ada Lovelace"));
        // The dialog edits the name; empty means the login name.
        SettingsDialog dialog(s);
        QCOMPARE(dialog.annotatorEdit()->text(), QStringLiteral("Ada Lovelace"));
        dialog.annotatorEdit()->setText(QStringLiteral("  Grace  "));
        QCOMPARE(dialog.settings().annotator, QStringLiteral("Grace"));
        dialog.annotatorEdit()->clear();
        QCOMPARE(dialog.settings().author(), qEnvironmentVariable("USER", qEnvironmentVariable("USERNAME")));
        // And it survives a restart.
        QSettings store;
        s.save(store);
        QCOMPARE(WorkbenchSettings::load(store).annotator, QStringLiteral("Ada Lovelace"));
    }

    void recentDatasetsAndWhereTheSessionStopped()
    {
        const QString a = freshSample(QStringLiteral("first")), b = freshSample(QStringLiteral("second"));
        double fpp = 0, first = 0;
        {
            MainWindow w{QString()};
            QString error;
            QVERIFY2(w.openDataset(a, &error, true), qPrintable(error));
            QVERIFY2(w.openDataset(b, &error, true), qPrintable(error));
            QVERIFY2(w.openDataset(a, &error, true), qPrintable(error)); // once in the list, first again
            QCOMPARE(recentEntries(w), QStringList({QDir::toNativeSeparators(a), QDir::toNativeSeparators(b)}));
            QVERIFY(w.selectStream(QStringLiteral("robot_002_right")));
            w.seek(123);
            w.timeline()->zoomBy(0.25, 123); // zoomed in around the playhead
            fpp = w.timeline()->framesPerPixel();
            first = w.timeline()->firstFrame();
            QVERIFY(first > 0);
            QVERIFY(w.close());
        }
        {
            MainWindow w{QString()};
            QVERIFY(w.restoreSession());
            QCOMPARE(QFileInfo(w.dataset().root).absoluteFilePath(), QFileInfo(a).absoluteFilePath());
            QCOMPARE(w.currentStream(), QStringLiteral("robot_002_right"));
            QCOMPARE(w.playhead(), 123);
            QCOMPARE(w.timeline()->framesPerPixel(), fpp); // the zoom too
            QCOMPARE(w.timeline()->firstFrame(), first);
            QVERIFY2(statusOf(w).contains(QStringLiteral("where you left it")), qPrintable(statusOf(w)));
        }
        // A folder that is gone: shown disabled in the menu, and no session to pick up.
        QVERIFY(QDir(a).removeRecursively());
        MainWindow w{QString()};
        QCOMPARE(recentEntries(w), QStringList({QDir::toNativeSeparators(a) + QStringLiteral(" (gone)"), QDir::toNativeSeparators(b)}));
        QVERIFY(!w.restoreSession());
        QVERIFY(w.dataset().root.isEmpty());
        // Clearing the list empties the menu and the stored settings.
        w.findChild<QAction *>(QStringLiteral("clearRecent"))->trigger();
        QVERIFY(recentEntries(w).isEmpty());
        QSettings store;
        QVERIFY(WorkbenchSettings::load(store).recentDatasets.isEmpty());
    }

    void aSessionThatStoppedOnAnUnknownStreamStartsAtTheFirst()
    {
        const QString ds = freshSample(QStringLiteral("unknown"));
        WorkbenchSettings s;
        s.rememberDataset(QFileInfo(ds).absoluteFilePath());
        s.lastStream = QStringLiteral("renamed_meanwhile");
        s.lastFrame = 50;
        {
            QSettings store;
            s.save(store);
        }
        MainWindow w{QString()};
        QVERIFY(w.restoreSession());
        QVERIFY(!w.currentStream().isEmpty());
        QCOMPARE(w.currentStream(), w.dataset().stream(w.dataset().allStreams().front()).name);
    }

    void recentListKeepsEightDistinctFolders()
    {
        WorkbenchSettings s;
        for (int i = 0; i < 12; ++i)
            s.rememberDataset(QStringLiteral("/data/%1").arg(i % 10));
        QCOMPARE(s.recentDatasets.size(), WorkbenchSettings::kRecentDatasets);
        QCOMPARE(s.recentDatasets.front(), QStringLiteral("/data/1"));
        QCOMPARE(s.recentDatasets.at(1), QStringLiteral("/data/0"));
        QCOMPARE(s.recentDatasets.removeDuplicates(), qsizetype(0));
    }

    void undoAndRedoSayWhatTheyDid()
    {
        auto w = windowOn(QStringLiteral("undo"), QStringLiteral("robot_001_left"));
        QVERIFY(w);
        w->seek(200);
        w->action(QStringLiteral("split"))->trigger();
        const QString what = w->action(QStringLiteral("undo"))->text().remove(QLatin1Char('&')).section(QLatin1Char(' '), 1);
        QVERIFY(!what.isEmpty());
        w->action(QStringLiteral("undo"))->trigger();
        QVERIFY2(statusOf(*w).startsWith(QStringLiteral("Undone: ")) && statusOf(*w).contains(what), qPrintable(statusOf(*w) + " / " + what));
        w->action(QStringLiteral("redo"))->trigger();
        QVERIFY2(statusOf(*w).startsWith(QStringLiteral("Redone: ")) && statusOf(*w).contains(what), qPrintable(statusOf(*w)));
    }

    // Issue 16: an annotator marks a stream done (Ctrl+D), a reviewer approves it (Ctrl+Shift+D);
    // saved with the annotation, shown in the inspector and, once saved, in the browser.
    void streamMarkedDoneIsDoneInTheBrowserAfterReopening()
    {
        auto w = windowOn(QStringLiteral("done"), QStringLiteral("robot_001_left"));
        QVERIFY(w);
        WorkbenchSettings s = w->settings();
        s.annotator = QStringLiteral("Ada");
        w->applySettings(s);
        QAction *done = w->action(QStringLiteral("markDone"));
        QAction *approve = w->action(QStringLiteral("approveStream"));
        QVERIFY(done && approve);
        QCOMPARE(done->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_D));
        QCOMPARE(approve->shortcut(), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_D));
        for (QAction *a : w->findChildren<QAction *>()) // no other action has these keys
            if (a != done && a != approve)
                for (const QKeySequence &key : a->shortcuts())
                    QVERIFY2(key != done->shortcut() && key != approve->shortcut(), qPrintable(a->objectName()));
        done->trigger();
        QCOMPARE(w->currentEditor()->document().state, AnnotationState::Done);
        QCOMPARE(w->currentEditor()->document().stateAuthor, QStringLiteral("Ada"));
        QVERIFY(done->isChecked());
        QVERIFY(!approve->isChecked());
        QVERIFY2(w->inspector()->summaryText().contains(QStringLiteral("Annotation: done by Ada")), qPrintable(w->inspector()->summaryText()));
        // Approved, then the same action again: back in progress; undo brings the approval back.
        approve->trigger();
        QCOMPARE(w->currentEditor()->document().state, AnnotationState::Approved);
        QVERIFY(approve->isChecked() && !done->isChecked());
        approve->trigger();
        QCOMPARE(w->currentEditor()->document().state, AnnotationState::InProgress);
        QVERIFY(!approve->isChecked());
        w->action(QStringLiteral("undo"))->trigger();
        QCOMPARE(w->currentEditor()->document().state, AnnotationState::Approved);
        QVERIFY(approve->isChecked());
        w->action(QStringLiteral("undo"))->trigger();
        QCOMPARE(w->currentEditor()->document().state, AnnotationState::Done);
        QVERIFY(done->isChecked());
        w->action(QStringLiteral("save"))->trigger();
        QVERIFY(!w->currentEditor()->isModified());
        const auto statusIn = [](const MainWindow &window) {
            const QAbstractItemModel *model = window.browser()->model();
            const QModelIndexList hits = model->match(model->index(0, 0), DatasetTreeModel::StreamNameRole, QStringLiteral("robot_001_left"), 1,
                                                      Qt::MatchRecursive);
            return hits.isEmpty() ? QStringLiteral("<no row>") : hits.front().siblingAtColumn(DatasetTreeModel::StatusColumn).data().toString();
        };
        QCOMPARE(statusIn(*w), QStringLiteral("done"));
        const QString folder = w->dataset().root;
        w.reset();
        MainWindow again{QString()};
        QString error;
        QVERIFY2(again.openDataset(folder, &error, true), qPrintable(error));
        QCOMPARE(statusIn(again), QStringLiteral("done"));
        QVERIFY(again.selectStream(QStringLiteral("robot_001_left")));
        QCOMPARE(again.currentEditor()->document().state, AnnotationState::Done);
        QCOMPARE(again.currentEditor()->document().stateAuthor, QStringLiteral("Ada"));
        QVERIFY2(again.inspector()->summaryText().contains(QStringLiteral("Annotation: done by Ada")), qPrintable(again.inspector()->summaryText()));
        // The menu's check mark is brought up to date when the menu opens.
        QMenu *edit = nullptr;
        for (QObject *o : again.action(QStringLiteral("markDone"))->associatedObjects())
            if (auto *menu = qobject_cast<QMenu *>(o))
                edit = menu;
        QVERIFY(edit);
        Q_EMIT edit->aboutToShow();
        QVERIFY(again.action(QStringLiteral("markDone"))->isChecked());
        // An edit after it: in progress again, and saved so the browser says draft.
        again.seek(200);
        again.action(QStringLiteral("split"))->trigger();
        QCOMPARE(again.currentEditor()->document().state, AnnotationState::InProgress);
        QVERIFY(!again.action(QStringLiteral("markDone"))->isChecked());
        again.action(QStringLiteral("save"))->trigger();
        QCOMPARE(statusIn(again), QStringLiteral("draft"));
    }

    void shortcutsAreInTheTooltips()
    {
        MainWindow w{QString()};
        QCOMPARE(w.action(QStringLiteral("save"))->toolTip(), QStringLiteral("Save Annotation (%1)").arg(QKeySequence(QKeySequence::Save).toString(QKeySequence::NativeText)));
        QCOMPARE(w.action(QStringLiteral("play"))->toolTip(), QStringLiteral("Play (Space)"));
        QCOMPARE(w.action(QStringLiteral("split"))->toolTip(), QStringLiteral("Split at Playhead (S)"));
    }

    // Zoomed in, a scroll bar under the timeline says where the view is and moves it.
    void zoomedTimelineHasAScrollBar()
    {
        auto w = windowOn(QStringLiteral("scroll"), QStringLiteral("robot_001_left"));
        QVERIFY(w);
        w->resize(1400, 800);
        w->show();
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        TimelineWidget *t = w->timeline();
        QScrollBar *bar = w->timelineScrollBar();
        QVERIFY(bar->isHidden()); // everything in view
        t->zoomBy(0.25, 350);
        QVERIFY(!bar->isHidden());
        QCOMPARE(bar->value(), int(std::lround(t->firstFrame())));
        QCOMPARE(bar->maximum(), t->length() - int(std::ceil(t->visibleFrames())));
        QCOMPARE(bar->pageStep(), int(std::ceil(t->visibleFrames())));
        bar->setValue(bar->maximum()); // dragged to the end: the view shows the last frame
        QVERIFY(std::abs(t->firstFrame() + t->visibleFrames() - t->length()) < 1.0);
        t->panBy(-100); // and the bar follows the timeline
        QCOMPARE(bar->value(), int(std::lround(t->firstFrame())));
        w->action(QStringLiteral("zoomFit"))->trigger();
        QVERIFY(bar->isHidden());
    }

    void trainingCurvesHaveALegend()
    {
        TrainingCurves curves;
        QVERIFY(curves.legendEntries().isEmpty());
        TrainEpochLine e;
        e.epoch = 1;
        e.loss = 3.0;
        e.trainAccuracy = 20;
        curves.setHistory({e}, 10);
        QCOMPARE(curves.legendEntries(), QStringList({QStringLiteral("loss"), QStringLiteral("train acc")}));
        e.valLoss = 3.2;
        e.valAccuracy = 18;
        curves.setHistory({e}, 10);
        QCOMPARE(curves.legendEntries(), QStringList({QStringLiteral("loss"), QStringLiteral("val loss"), QStringLiteral("train acc"), QStringLiteral("val acc")}));
        curves.resize(420, 200);
        const QImage shot = curves.grab().toImage();
        QVERIFY(!shot.isNull());
        if (!qEnvironmentVariableIsEmpty("XTAS_SAVE_SHOTS"))
            shot.save(qEnvironmentVariable("XTAS_SAVE_SHOTS") + QStringLiteral("/curves.png"));
    }

    // The segment table edits: moving to a row moves the playhead there, a digit relabels that
    // segment and Delete removes it, as on the timeline.
    void segmentTableEditsTheRowUnderTheKeys()
    {
        auto w = windowOn(QStringLiteral("table"), QStringLiteral("robot_001_left"));
        QVERIFY(w);
        w->show();
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        QTableView *table = w->inspector()->table();
        table->setFocus();
        QVERIFY(table->hasFocus());
        const int rowsBefore = int(w->currentEditor()->document().segments.size());
        QTest::keyClick(table, Qt::Key_Down);
        QTest::keyClick(table, Qt::Key_Down);
        const int row = table->currentIndex().row();
        QVERIFY(row >= 1);
        const AnnotatedSegment target = w->currentEditor()->document().segments[std::size_t(row)];
        QCOMPARE(w->playhead(), target.start); // robot_001_left has no frame offset
        const int label = target.label == 5 ? 6 : 5;
        QTest::keyClick(table, Qt::Key(Qt::Key_0 + label));
        QCOMPARE(w->currentEditor()->document().segments[std::size_t(row)].label, label);
        QTest::keyClick(table, Qt::Key_Delete);
        QCOMPARE(int(w->currentEditor()->document().segments.size()), rowsBefore - 1);
        QVERIFY(table->hasFocus()); // still in the table for the next key
    }

    // Dragging a boundary shows the frame it would start the segment at.
    void draggedBoundaryMovesTheVideo()
    {
        auto w = windowOn(QStringLiteral("drag"), QStringLiteral("robot_001_left"));
        QVERIFY(w);
        w->resize(1400, 800);
        w->show();
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        TimelineWidget *t = w->timeline();
        const auto segments = w->currentEditor()->document().plainSegments();
        const Segment s = segments[5];
        t->zoomBy(0.25, s.start); // wide enough to drag by frames
        const int y = t->trackRect(0).center().y();
        const int x = int(std::lround(t->xOfFrame(s.start)));
        QTest::mousePress(t, Qt::LeftButton, Qt::NoModifier, QPoint(x, y));
        QTest::mouseMove(t, QPoint(x + 20, y));
        const int dragged = int(std::lround(t->frameAtX(x + 20)));
        QVERIFY(dragged > s.start);
        QCOMPARE(w->playhead(), dragged);
        QTest::mouseRelease(t, Qt::LeftButton, Qt::NoModifier, QPoint(x + 20, y));
        QCOMPARE(w->currentEditor()->document().plainSegments()[5].start, dragged);
    }

    // At 1366x768 (the window maximised to about 1366x730) no panel collapses and no transport
    // button is squeezed below its text; the position is in the status bar, whole.
    void smallScreenKeepsEveryPanelUsable()
    {
        auto w = windowOn(QStringLiteral("small"), QStringLiteral("robot_001_right"));
        QVERIFY(w);
        w->resize(1366, 730);
        w->show();
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        QVERIFY2(w->browser()->width() >= 240, qPrintable(QString::number(w->browser()->width())));
        QVERIFY2(w->inspector()->width() >= 280, qPrintable(QString::number(w->inspector()->width())));
        for (const QToolButton *b : w->findChildren<QToolButton *>())
            if (b->isVisible() && b->defaultAction() && !b->defaultAction()->iconText().isEmpty())
                QVERIFY2(b->width() >= b->minimumSizeHint().width(), qPrintable(b->defaultAction()->iconText()));
        bool positionInStatusBar = false;
        for (const QLabel *l : w->statusBar()->findChildren<QLabel *>())
            positionInStatusBar |= l->text().startsWith(QStringLiteral("frame 0 / ")) && l->width() >= l->sizeHint().width();
        QVERIFY(positionInStatusBar);
    }

    // The active model is always in view, said calibrated or not.
    void activeModelIsShown()
    {
        const QString ds = freshSample(QStringLiteral("model"));
        MainWindow w{QString()};
        QCOMPARE(w.activeModelText(), QStringLiteral("No model"));
        QString error;
        QVERIFY2(w.openDataset(ds, &error, true), qPrintable(error));
        QCOMPARE(w.activeModelText(), QStringLiteral("Model: %1").arg(QFileInfo(w.modelBundle()).fileName()));
        // Its sets make set-safe the Accept All rule (it was left at edit-safe from the window's start without a model).
        QCOMPARE(w.reviewPanel()->acceptAllRule(), AcceptRule::SetSafe);
        // A bundle without calibration says so.
        const QString plain = m_dir.filePath(QStringLiteral("uncalibrated"));
        QVERIFY(test::copyTree(w.modelBundle(), plain));
        QFile json(QDir(plain).filePath(QStringLiteral("model.json")));
        QVERIFY(json.open(QIODevice::ReadOnly));
        QJsonObject o = QJsonDocument::fromJson(json.readAll()).object();
        json.close();
        QVERIFY(o.contains(QStringLiteral("calibration"))); // the sample's model is calibrated
        o.remove(QStringLiteral("calibration"));
        test::writeFile(json.fileName(), QJsonDocument(o).toJson());
        w.setModelBundle(plain);
        QCOMPARE(w.activeModelText(), QStringLiteral("Model: uncalibrated (not calibrated)"));
        QCOMPARE(w.reviewPanel()->acceptAllRule(), AcceptRule::EditSafe); // no sets to check against
    }

    // A problem met while opening the dataset (here a broken TASK.json) leads the status line's
    // summary and first steps instead of being overwritten by them; a long message is cut at the
    // window's edge rather than widening the window.
    void problemsOpeningADatasetStayInTheStatusLine()
    {
        const QString ds = freshSample(QStringLiteral("a-dataset-whose-folder-name-is-long-enough-to-make-any-message-naming-it-wider-than-a-window-"
                                                      "on-a-small-screen"));
        QVERIFY(!ds.isEmpty());
        test::writeFile(QDir(ds).filePath(QStringLiteral("TASK.json")), "{");
        MainWindow w{QString()};
        QString error;
        QVERIFY2(w.openDataset(ds, &error, true), qPrintable(error));
        QVERIFY(!w.taskModel());
        QString status = statusOf(w);
        QVERIFY2(status.contains(QStringLiteral("TASK.json: ")) && status.contains(QStringLiteral(" demonstrations, ")), qPrintable(status));
        QVERIFY2(status.indexOf(QStringLiteral("TASK.json")) < status.indexOf(QStringLiteral(" demonstrations, ")), qPrintable(status)); // seen first
        QVERIFY(w.selectFirstStream());
        w.showFirstSteps();
        status = statusOf(w);
        QVERIFY2(status.contains(QStringLiteral("TASK.json: ")) && status.endsWith(QStringLiteral("browser on the left.")), qPrintable(status));
        QVERIFY(w.statusBar()->fontMetrics().horizontalAdvance(status) > 1200);
        QVERIFY2(w.minimumSizeHint().width() < 1200, qPrintable(QString::number(w.minimumSizeHint().width())));
        // A dataset that opens cleanly leaves no problem behind.
        QVERIFY(w.openDataset(freshSample(QStringLiteral("clean")), &error, true));
        QVERIFY2(!statusOf(w).contains(QStringLiteral("TASK.json")), qPrintable(statusOf(w)));
    }

    // Each message overwrites the last; the status line keeps them, with their time, for View >
    // Messages (Ctrl+Shift+M) and a click on the line, and an open Messages window follows.
    void earlierMessagesStayInTheMessagesWindow()
    {
        QDateTime now(QDate(2026, 12, 21), QTime(9, 30, 0)); // outlives the window whose clock it is
        auto w = windowOn(QStringLiteral("messages"), QStringLiteral("robot_001_left"));
        QVERIFY(w);
        StatusLine *line = w->statusLine();
        line->setClock([&now] { return now; });
        const std::size_t before = line->history().size();
        QVERIFY(before >= 1); // the dataset's summary
        w->seek(200);
        w->action(QStringLiteral("split"))->trigger();
        now = now.addSecs(65);
        w->action(QStringLiteral("undo"))->trigger();
        const QString undone = statusOf(*w);
        QVERIFY2(undone.startsWith(QStringLiteral("Undone: ")), qPrintable(undone));
        now = now.addSecs(1);
        QString error;
        QVERIFY(!w->loadSuggestions(m_dir.filePath(QStringLiteral("no-such-suggestions.json")), &error, true));
        now = now.addSecs(1);
        w->action(QStringLiteral("save"))->trigger();
        QVERIFY2(statusOf(*w) != undone, qPrintable(statusOf(*w)));
        const std::deque<StatusLine::Entry> &h = line->history();
        QVERIFY(h.size() >= before + 2);
        const auto found = std::find_if(h.begin(), h.end(), [&](const StatusLine::Entry &e) { return e.text == undone; });
        QVERIFY(found != h.end());
        QCOMPARE(found->time, QDateTime(QDate(2026, 12, 21), QTime(9, 31, 5)));
        const QString saved = statusOf(*w);
        QCOMPARE(h.back().text, saved);
        // The same message twice in a row is one line; an empty one clears the line and adds none.
        const std::size_t n = h.size();
        line->setText(saved);
        line->setText(QString());
        QCOMPARE(line->history().size(), n);
        QCOMPARE(statusOf(*w), QString());

        // View > Messages lists them, oldest first; an open window takes the new ones.
        QAction *messages = w->action(QStringLiteral("messages"));
        QVERIFY(messages);
        QCOMPARE(messages->shortcut(), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_M));
        messages->trigger();
        QVERIFY(line->historyView() && line->historyView()->window()->isVisible());
        QString text = line->historyView()->toPlainText();
        QVERIFY2(text.contains(QStringLiteral("2026-12-21 09:31:05  ") + undone), qPrintable(text));
        QVERIFY2(text.indexOf(undone) >= 0 && text.indexOf(undone) < text.lastIndexOf(saved), qPrintable(text));
        now = now.addSecs(1);
        line->setText(QStringLiteral("one more"));
        QVERIFY(line->historyView()->toPlainText().endsWith(QStringLiteral("2026-12-21 09:31:08  one more")));
        line->historyView()->window()->close();
        // A click on the line opens it too.
        QTest::mouseClick(line, Qt::LeftButton);
        QVERIFY(line->historyView()->window()->isVisible());
        // The oldest go once 500 are kept; the open window drops them too.
        for (int i = 0; i < 600; ++i)
            line->setText(QStringLiteral("message %1").arg(i));
        QCOMPARE(line->history().size(), StatusLine::kKept);
        QCOMPARE(line->history().front().text, QStringLiteral("message 100"));
        QCOMPARE(line->historyView()->document()->blockCount(), int(StatusLine::kKept));
        QVERIFY(line->historyView()->toPlainText().endsWith(QStringLiteral("message 599")));
    }

    // A job just started is the one the jobs panel shows.
    void newJobsAreSelected()
    {
        JobQueue queue;
        JobsPanel panel(&queue);
        auto *first = new ThreadJob(QStringLiteral("first"), [](const JobContext &) { return QString(); });
        auto *second = new ThreadJob(QStringLiteral("second"), [](const JobContext &) { return QString(); });
        queue.enqueue(first);
        QCOMPARE(panel.selectedJob(), first);
        queue.enqueue(second);
        QCOMPARE(panel.selectedJob(), second);
        QTRY_VERIFY_WITH_TIMEOUT(queue.unfinished().isEmpty(), 60000); // let them end before the queue goes
    }

    // A screenshot run reads and writes no session: the user's recent list stays as it was.
    // What the model said stays with the dataset: the next session shows it without running it.
    void inferenceResultsComeBackAfterARestart()
    {
        const QString ds = freshSample(QStringLiteral("kept"));
        const QString stream = QStringLiteral("robot_001_left");
        const auto hasPrediction = [](const MainWindow &w) {
            const auto &tracks = w.timeline()->tracks();
            return std::any_of(tracks.begin(), tracks.end(), [](const TimelineTrack &t) { return t.name.startsWith(QStringLiteral("Prediction")); });
        };
        FrameLabels predicted;
        {
            MainWindow w{QString()};
            QString error;
            QVERIFY2(w.openDataset(ds, &error, true), qPrintable(error));
            QVERIFY(w.selectStream(stream));
            QVERIFY(!hasPrediction(w));
            QVERIFY2(w.runInferenceNow({stream}, &error), qPrintable(error));
            QVERIFY(hasPrediction(w));
            predicted = w.session()->overlay(stream)->prediction;
            QVERIFY(w.close());
        }
        MainWindow w{QString()};
        QString error;
        QVERIFY2(w.openDataset(ds, &error, true), qPrintable(error));
        QVERIFY(w.selectStream(stream));
        QVERIFY(hasPrediction(w));
        QCOMPARE(w.session()->overlay(stream)->prediction, predicted);
        QVERIFY(!w.session()->overlay(QStringLiteral("robot_001_right"))); // only what was inferred
        QVERIFY(!w.reviewQueue().items().empty());
    }

    // Undo of a review decision selects the item it took back, so the reviewer sees what changed.
    void reviewSelectionFollowsUndo()
    {
        auto w = windowOn(QStringLiteral("review-undo"), QStringLiteral("robot_001_left"));
        QVERIFY(w);
        QString error;
        QVERIFY2(w->runInferenceNow({QStringLiteral("robot_001_left")}, &error), qPrintable(error));
        const ReviewQueue &queue = w->reviewQueue();
        QVERIFY(queue.items().size() >= 2);
        const QString key = queue.items()[0].key();
        QVERIFY(w->rejectSuggestion(0));
        QVERIFY(w->reviewPanel()->currentIndex() != queue.indexOf(key)); // on to the next pending one
        w->action(QStringLiteral("undo"))->trigger();
        QCOMPARE(queue.items()[std::size_t(queue.indexOf(key))].decision, ReviewDecision::Pending);
        QCOMPARE(w->reviewPanel()->currentIndex(), queue.indexOf(key));
        const StreamRef ref = w->dataset().find(QStringLiteral("robot_001_left"));
        QCOMPARE(w->playhead(), queue.items()[std::size_t(queue.indexOf(key))].segment.start + w->dataset().stream(ref).frameOffset);
    }

    void screenshotsRecordNoSession()
    {
        QTemporaryDir config;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert(QStringLiteral("XDG_CONFIG_HOME"), config.path());
        env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
        QProcess p;
        p.setProcessEnvironment(env);
        p.start(QStringLiteral(XTAS_WORKBENCH_BIN), {kSample, QStringLiteral("--stream"), QStringLiteral("robot_001_left"),
                                                     QStringLiteral("--screenshot"), config.filePath(QStringLiteral("shot.png"))});
        QVERIFY(p.waitForFinished(120000));
        QCOMPARE(p.exitCode(), 0);
        QSettings written(config.filePath(QStringLiteral("XTAS/XTAS Workbench.conf")), QSettings::NativeFormat);
        QVERIFY2(written.value(QStringLiteral("recentDatasets")).toStringList().isEmpty(),
                 qPrintable(written.value(QStringLiteral("recentDatasets")).toStringList().join(QLatin1Char(','))));
    }
};

QTEST_MAIN(TestWorkbenchSession)
#include "test_workbench_session.moc"
