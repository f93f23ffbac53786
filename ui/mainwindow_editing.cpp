// MainWindow's actions: menus and shortcuts, the editing and navigation gestures, saving,
// import/export, autosave and recovery, and the questions asked before anything could be lost.
#include "mainwindow.h"

#include "datasettreemodel.h"
#include "inspectorpanel.h"
#include "labelpalette.h"
#include "playbackcontroller.h"
#include "timelinewidget.h"

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QStatusBar>
#include <QTableView>
#include <QTimer>
#include <QUndoGroup>

namespace xtas {

QAction *MainWindow::action(const QString &objectName) const { return findChild<QAction *>(objectName); }

QAction *MainWindow::addPlayerAction(QMenu *menu, const QString &name, const QString &text, const QList<QKeySequence> &keys,
                                     std::function<void()> slot)
{
    // Player shortcuts act while the views, the timeline or the inspector have focus, so the
    // arrow keys still move through the dataset browser when it has focus.
    auto *a = new QAction(text, this);
    a->setObjectName(name);
    a->setShortcuts(keys);
    a->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    connect(a, &QAction::triggered, this, std::move(slot));
    if (menu)
        menu->addAction(a);
    m_player->addAction(a);
    m_timeline->addAction(a);
    return a;
}

void MainWindow::createActions()
{
    const auto named = [](QAction *a, const QString &name) {
        a->setObjectName(name);
        return a;
    };
    QMenu *file = menuBar()->addMenu(tr("&File"));
    named(file->addAction(tr("&Open Dataset..."), this, &MainWindow::openDialog), QStringLiteral("open"))->setShortcut(QKeySequence::Open);
    named(file->addAction(tr("Open &Sample"), this, [this] { openDataset(m_sampleFolder); }), QStringLiteral("openSample"))
        ->setEnabled(!m_sampleFolder.isEmpty());
    m_recentMenu = file->addMenu(tr("Open &Recent"));
    m_recentMenu->setObjectName(QStringLiteral("recentMenu"));
    file->addSeparator();
    named(file->addAction(tr("Load &Predictions..."), this, [this] {
        const QString dir = QFileDialog::getExistingDirectory(this, tr("Prediction Folder (xtas predict --out)"), m_session->dataset().root);
        if (!dir.isEmpty())
            loadPredictions(dir);
    }), QStringLiteral("loadPredictions"));
    named(file->addAction(tr("Load &VLM Suggestions..."), this, [this] {
        const QString f = QFileDialog::getOpenFileName(this, tr("VLM Suggestions (xtas vlm --out)"), m_session->dataset().root, tr("suggestions.json (*.json)"));
        if (!f.isEmpty())
            loadSuggestions(f);
    }), QStringLiteral("loadSuggestions"));
    file->addSeparator();
    named(file->addAction(tr("&Save Annotation"), this, &MainWindow::saveCurrent), QStringLiteral("save"))->setShortcut(QKeySequence::Save);
    named(file->addAction(tr("Save &All Annotations"), this, &MainWindow::saveAll), QStringLiteral("saveAll"))
        ->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S));
    named(file->addAction(tr("&Import Ground Truth..."), this, &MainWindow::importGroundTruth), QStringLiteral("import"))
        ->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_I));
    named(file->addAction(tr("&Export Ground Truth..."), this, &MainWindow::exportGroundTruth), QStringLiteral("export"))
        ->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_E));
    createExchangeActions(file);
    file->addSeparator();
    named(file->addAction(tr("&Quit"), qApp, &QApplication::closeAllWindows), QStringLiteral("quit"))->setShortcut(QKeySequence::Quit);

    QMenu *edit = menuBar()->addMenu(tr("&Edit"));
    QAction *undo = named(m_session->undoGroup()->createUndoAction(this, tr("&Undo")), QStringLiteral("undo"));
    undo->setShortcut(QKeySequence::Undo);
    QAction *redo = named(m_session->undoGroup()->createRedoAction(this, tr("&Redo")), QStringLiteral("redo"));
    redo->setShortcuts({QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z), QKeySequence(Qt::CTRL | Qt::Key_Y)});
    edit->addAction(undo);
    edit->addAction(redo);
    // Say what was undone: the group's own slot has run when triggered() reaches us.
    connect(undo, &QAction::triggered, this, [this] {
        if (!m_session->undoGroup()->redoText().isEmpty())
            m_status->setText(tr("Undone: %1").arg(m_session->undoGroup()->redoText()));
    });
    connect(redo, &QAction::triggered, this, [this] {
        if (!m_session->undoGroup()->undoText().isEmpty())
            m_status->setText(tr("Redone: %1").arg(m_session->undoGroup()->undoText()));
    });
    edit->addSeparator();
    addPlayerAction(edit, QStringLiteral("relabel"), tr("Re&label Segment..."), {QKeySequence(Qt::Key_F2), QKeySequence(Qt::Key_Return)},
                    [this] { openLabelPalette(); });
    addPlayerAction(edit, QStringLiteral("split"), tr("&Split at Playhead"), {QKeySequence(Qt::Key_S)}, [this] { splitAtPlayhead(); });
    addPlayerAction(edit, QStringLiteral("mergeNext"), tr("&Merge with Next"), {QKeySequence(Qt::Key_M)}, [this] { mergeCurrent(true); });
    addPlayerAction(edit, QStringLiteral("mergePrevious"), tr("Merge with &Previous"), {QKeySequence(Qt::SHIFT | Qt::Key_M)},
                    [this] { mergeCurrent(false); });
    addPlayerAction(edit, QStringLiteral("delete"), tr("&Delete Segment"), {QKeySequence::Delete, QKeySequence(Qt::Key_Backspace)},
                    [this] { deleteCurrent(); });
    for (int d = 0; d <= 9; ++d) // relabel by class number: "4", or "1" "2" typed quickly for 12
        addPlayerAction(nullptr, QStringLiteral("digit%1").arg(d), tr("Label %1").arg(d), {QKeySequence(Qt::Key_0 + d)}, [this, d] { typeDigit(d); });
    // The segment table edits too: the row under the playhead is the one the keys act on.
    for (const QString &name : {QStringLiteral("relabel"), QStringLiteral("split"), QStringLiteral("mergeNext"),
                                QStringLiteral("mergePrevious"), QStringLiteral("delete")})
        m_inspector->table()->addAction(action(name));
    for (int d = 0; d <= 9; ++d)
        m_inspector->table()->addAction(action(QStringLiteral("digit%1").arg(d)));
    createStatusActions(edit); // Mark Stream Done, Approve Stream (mainwindow_status.cpp)

    QMenu *play = menuBar()->addMenu(tr("&Playback"));
    addPlayerAction(play, QStringLiteral("play"), tr("Play"), {QKeySequence(Qt::Key_Space)}, [this] { togglePlay(); });
    addPlayerAction(play, QStringLiteral("loop"), tr("&Loop Segment"), {QKeySequence(Qt::Key_L)}, [this] {
        m_loop = action(QStringLiteral("loop"))->isChecked();
        if (m_playback->isPlaying())
            togglePlay(), togglePlay(); // restart with the new loop range
    })->setCheckable(true);
    play->addSeparator();
    addPlayerAction(play, QStringLiteral("nextFrame"), tr("Next Frame"), {QKeySequence(Qt::Key_Right)}, [this] { stepFrames(1); });
    addPlayerAction(play, QStringLiteral("previousFrame"), tr("Previous Frame"), {QKeySequence(Qt::Key_Left)}, [this] { stepFrames(-1); });
    addPlayerAction(play, QStringLiteral("forward10"), tr("10 Frames Forward"), {QKeySequence(Qt::SHIFT | Qt::Key_Right)}, [this] { stepFrames(10); });
    addPlayerAction(play, QStringLiteral("back10"), tr("10 Frames Back"), {QKeySequence(Qt::SHIFT | Qt::Key_Left)}, [this] { stepFrames(-10); });
    addPlayerAction(play, QStringLiteral("segmentStart"), tr("Segment Start"), {QKeySequence(Qt::Key_Home)}, [this] { jumpToSegmentEdge(false); });
    addPlayerAction(play, QStringLiteral("segmentEnd"), tr("Segment End"), {QKeySequence(Qt::Key_End)}, [this] { jumpToSegmentEdge(true); });
    addPlayerAction(play, QStringLiteral("nextSegment"), tr("Next Segment"), {QKeySequence(Qt::CTRL | Qt::Key_Right), QKeySequence(Qt::Key_PageDown)},
                    [this] { jumpSegments(1); });
    addPlayerAction(play, QStringLiteral("previousSegment"), tr("Previous Segment"), {QKeySequence(Qt::CTRL | Qt::Key_Left), QKeySequence(Qt::Key_PageUp)},
                    [this] { jumpSegments(-1); });
    play->addSeparator();
    addPlayerAction(play, QStringLiteral("faster"), tr("Faster"), {QKeySequence(Qt::Key_BracketRight)},
                    [this] { setSpeed(PlaybackClock::fasterQuarters(m_playback->speedQuarters())); });
    addPlayerAction(play, QStringLiteral("slower"), tr("Slower"), {QKeySequence(Qt::Key_BracketLeft)},
                    [this] { setSpeed(PlaybackClock::slowerQuarters(m_playback->speedQuarters())); });

    QMenu *view = menuBar()->addMenu(tr("&View"));
    m_viewMenu = view;
    addPlayerAction(view, QStringLiteral("zoomIn"), tr("Zoom &In"), {QKeySequence::ZoomIn, QKeySequence(Qt::Key_Plus), QKeySequence(Qt::Key_Equal)},
                    [this] { m_timeline->zoomIn(); });
    addPlayerAction(view, QStringLiteral("zoomOut"), tr("Zoom &Out"), {QKeySequence::ZoomOut, QKeySequence(Qt::Key_Minus)}, [this] { m_timeline->zoomOut(); });
    addPlayerAction(view, QStringLiteral("zoomFit"), tr("&Fit Timeline"), {QKeySequence(Qt::CTRL | Qt::Key_0)}, [this] { m_timeline->fitAll(); });
    view->addSeparator();
    // Each message overwrites the last; the earlier ones stay here (a click on the line opens it too).
    named(view->addAction(tr("&Messages..."), m_status, &StatusLine::showHistory), QStringLiteral("messages"))
        ->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_M));

    QMenu *help = menuBar()->addMenu(tr("&Help"));
    help->addAction(tr("&Keyboard Shortcuts"), this, [this] {
        QString text = QStringLiteral("<table>");
        for (QAction *a : findChildren<QAction *>())
            if (!a->shortcut().isEmpty() && !a->objectName().startsWith(QLatin1String("digit")))
                text += QStringLiteral("<tr><td>%1&nbsp;&nbsp;</td><td>%2</td></tr>")
                            .arg(a->shortcut().toString(QKeySequence::NativeText).toHtmlEscaped(), a->text().remove(QLatin1Char('&')).toHtmlEscaped());
        text += tr("<tr><td>0-9</td><td>Relabel the segment by class number (two digits typed quickly: 10-21)</td></tr></table>");
        QMessageBox::information(this, tr("Keyboard Shortcuts"), text);
    });
    help->addAction(tr("&About XTAS Workbench"), this, [this] {
        QMessageBox::about(this, tr("About XTAS Workbench"),
                           tr("XTAS Workbench %1\nUncertainty-aware action segmentation of assembly demonstrations.")
                               .arg(QApplication::applicationVersion()));
    });
}

void MainWindow::updateActions()
{
    const bool editable = currentEditor() != nullptr;
    for (const char *name : {"save", "export", "import", "exportAs", "importFrom", "relabel", "split", "mergeNext", "mergePrevious", "delete"})
        if (QAction *a = action(QString::fromLatin1(name)))
            a->setEnabled(editable);
    if (QAction *a = action(QStringLiteral("saveAll")))
        a->setEnabled(m_session->workspace()->hasUnsavedChanges() || editable);
    for (const char *name : {"loadPredictions", "loadSuggestions", "fineTune", "extractFeatures", "compare"})
        if (QAction *a = action(QString::fromLatin1(name)))
            a->setEnabled(!m_session->dataset().root.isEmpty());
    for (const char *name : {"inferStream", "inferDemo"})
        if (QAction *a = action(QString::fromLatin1(name)))
            a->setEnabled(!m_session->bundle().isEmpty() && !m_stream.isEmpty());
    if (m_splitMenu)
        m_splitMenu->setEnabled(!m_session->bundle().isEmpty());
    if (QAction *a = action(QStringLiteral("closeComparison")))
        a->setEnabled(!m_comparisonDir.isEmpty());
}

void MainWindow::openDialog()
{
    const QString folder = QFileDialog::getExistingDirectory(this, tr("Open Dataset Folder"), m_session->dataset().root);
    if (!folder.isEmpty())
        openDataset(folder);
}

void MainWindow::reportEdit(const Expected<void> &result)
{
    if (!result) {
        m_status->setText(result.error());
        QApplication::beep();
    } else if (AnnotationEditor *e = currentEditor()) {
        m_status->setText(e->undoStack()->undoText());
    }
    updatePosition();
    updateActions();
}

void MainWindow::relabelCurrent(int label)
{
    if (AnnotationEditor *e = currentEditor())
        reportEdit(e->relabel(currentSegment(), label));
}

void MainWindow::openLabelPalette()
{
    m_playback->stop(); // the segment shown when the palette opens is the one relabelled
    AnnotationEditor *e = currentEditor();
    const int row = currentSegment();
    if (!e || row < 0)
        return;
    const QString stream = m_stream;
    LabelPalette palette(m_session->dataset().vocabulary, e->document().segments[std::size_t(row)].label, this);
    if (palette.exec() == QDialog::Accepted && palette.chosenLabel() != LabelPalette::kNone && stream == m_stream && currentEditor() == e)
        reportEdit(e->relabel(row, palette.chosenLabel()));
}

void MainWindow::typeDigit(int digit)
{
    m_digits += QString::number(digit);
    // Apply as soon as no further digit could make a valid class number.
    if (m_digits.toInt() * 10 >= m_session->dataset().vocabulary.size())
        applyPendingDigits();
    else
        m_digitTimer->start();
}

void MainWindow::applyPendingDigits()
{
    m_digitTimer->stop();
    if (m_digits.isEmpty())
        return;
    const int label = m_digits.toInt();
    m_digits.clear();
    if (label >= m_session->dataset().vocabulary.size()) {
        m_status->setText(tr("There is no class %1 (the vocabulary has %2)").arg(label).arg(m_session->dataset().vocabulary.size()));
        return;
    }
    relabelCurrent(label);
}

void MainWindow::splitAtPlayhead()
{
    if (AnnotationEditor *e = currentEditor())
        reportEdit(e->split(m_playhead - streamOffset()));
}

void MainWindow::mergeCurrent(bool withNext)
{
    if (AnnotationEditor *e = currentEditor())
        reportEdit(e->merge(currentSegment(), withNext));
}

void MainWindow::deleteCurrent()
{
    if (AnnotationEditor *e = currentEditor())
        reportEdit(e->remove(currentSegment()));
}

void MainWindow::stepFrames(int frames)
{
    m_playback->stop();
    seek(m_playhead + frames);
}

void MainWindow::jumpToSegmentEdge(bool end)
{
    const AnnotationEditor *e = currentEditor();
    const int row = currentSegment();
    if (!e || row < 0)
        return;
    const AnnotatedSegment &s = e->document().segments[std::size_t(row)];
    seek((end ? s.end - 1 : s.start) + streamOffset());
}

void MainWindow::jumpSegments(int delta)
{
    const AnnotationEditor *e = currentEditor();
    const int row = currentSegment();
    if (!e || row < 0)
        return;
    const auto &segs = e->document().segments;
    int target = row + delta;
    // "Previous" from inside a segment goes to its own start first, as media players do.
    if (delta < 0 && m_playhead - streamOffset() > segs[std::size_t(row)].start)
        target = row;
    target = std::clamp(target, 0, int(segs.size()) - 1);
    seek(segs[std::size_t(target)].start + streamOffset());
}

void MainWindow::togglePlay()
{
    if (m_playback->isPlaying()) {
        m_playback->stop();
        return;
    }
    const AnnotationEditor *e = currentEditor();
    const int row = currentSegment();
    if (m_loop && e && row >= 0) {
        const AnnotatedSegment &s = e->document().segments[std::size_t(row)];
        m_playback->setLoop(s.start + streamOffset(), s.end + streamOffset());
    } else {
        m_playback->setLoop(0, 0);
    }
    m_playback->play(m_playhead);
}

void MainWindow::setSpeed(int quarters)
{
    m_playback->setSpeedQuarters(quarters);
    const int index = m_speed->findData(quarters);
    if (index >= 0)
        m_speed->setCurrentIndex(index);
    m_status->setText(tr("Playback speed %1x").arg(quarters / 4.0));
}

void MainWindow::saveCurrent()
{
    if (m_stream.isEmpty())
        return;
    if (auto ok = m_session->save(m_stream); !ok) {
        QMessageBox::critical(this, tr("Not saved"), ok.error());
        return;
    }
    refreshStatus(m_stream);
    m_status->setText(tr("Saved %1").arg(QDir::toNativeSeparators(m_session->dataset().annotationPath(m_session->dataset().find(m_stream)))));
}

void MainWindow::saveAll()
{
    const QStringList streams = m_session->workspace()->modifiedStreams();
    const QStringList errors = m_session->saveAll();
    for (const QString &s : streams)
        refreshStatus(s);
    if (!errors.isEmpty())
        QMessageBox::critical(this, tr("Some annotations were not saved"), errors.join(QLatin1Char('\n')));
    else
        m_status->setText(tr("Saved %n annotation(s)", nullptr, int(streams.size())));
}

void MainWindow::exportGroundTruth()
{
    AnnotationEditor *e = currentEditor();
    if (!e)
        return;
    const QString path = QFileDialog::getSaveFileName(this, tr("Export Ground Truth"),
                                                      QDir(m_session->dataset().root).filePath(m_stream + QStringLiteral(".txt")), tr("Label files (*.txt)"));
    if (path.isEmpty())
        return;
    if (auto ok = e->exportGroundTruth(path); !ok)
        QMessageBox::critical(this, tr("Not exported"), ok.error());
    else
        m_status->setText(tr("Exported %1").arg(QDir::toNativeSeparators(path)));
}

void MainWindow::importGroundTruth()
{
    AnnotationEditor *e = currentEditor();
    if (!e)
        return;
    const QString path = QFileDialog::getOpenFileName(this, tr("Import Ground Truth"), m_session->dataset().root, tr("Label files (*.txt)"));
    if (!path.isEmpty())
        reportEdit(e->importGroundTruth(path));
}

bool MainWindow::askToKeepChanges(const QString &why)
{
    const QStringList modified = m_session->workspace()->modifiedStreams();
    if (modified.isEmpty()) {
        m_session->workspace()->discardAllRecovery(); // a clean exit leaves no autosave of this session behind
        return true;
    }
    const QMessageBox::StandardButton answer =
        m_prompt(why, tr("Unsaved annotation changes in: %1.\nSave them?").arg(modified.join(QStringLiteral(", "))),
                 QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
    if (answer == QMessageBox::Cancel)
        return false;
    if (answer == QMessageBox::Save) {
        const QStringList errors = m_session->saveAll();
        if (!errors.isEmpty()) {
            QMessageBox::critical(this, tr("Not saved"), errors.join(QLatin1Char('\n')));
            return false; // keep the window: the changes are still only here
        }
        return true;
    }
    m_session->workspace()->discardAllRecovery();
    return true;
}

void MainWindow::offerRecovery(AnnotationEditor *editor)
{
    auto found = m_session->workspace()->recovery(editor->stream());
    if (!found) {
        m_status->setText(found.error());
        return;
    }
    if (!found->has_value())
        return;
    const RecoveredDocument &r = **found;
    // Buttons that say what they do; Later (and Escape) keeps the autosave for the next open.
    const int answer = m_choose(tr("Recover unsaved changes"),
                                tr("Unsaved changes to %1 were autosaved at %2 but never saved (the workbench closed unexpectedly).")
                                    .arg(editor->stream(), QLocale().toString(r.written.toLocalTime(), QLocale::ShortFormat)),
                                {tr("Recover"), tr("Discard")}, tr("Later"));
    if (answer == 0)
        reportEdit(editor->replace(r.document, tr("Recover autosaved changes")));
    else if (answer == 1)
        m_session->workspace()->discardRecovery(editor->stream());
}

void MainWindow::autosaveNow()
{
    const QStringList errors = m_session->workspace()->autosave();
    if (!errors.isEmpty())
        m_status->setText(tr("Autosave failed: %1").arg(errors.front()));
}

} // namespace xtas
