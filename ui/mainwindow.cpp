#include "mainwindow.h"

#include "annotation/playbackclock.h"
#include "annotation/segmenttrackmodel.h"
#include "datasettreemodel.h"
#include "inspectorpanel.h"
#include "labelpalette.h"
#include "jobs/jobqueue.h"
#include "playbackcontroller.h"
#include "reviewpanel.h"
#include "timelinewidget.h"
#include "videopanel.h"

#include <QAction>
#include <QPushButton>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QFileInfo>
#include <QHeaderView>
#include <QLabel>
#include <QMenu>
#include <QScrollBar>
#include <QSettings>
#include <QSplitter>
#include <QStatusBar>
#include <QTabBar>
#include <QTabWidget>
#include <QTextBrowser>
#include <QTimer>
#include <QToolButton>
#include <QTreeView>
#include <QUndoGroup>
#include <QHBoxLayout>
#include <QVBoxLayout>

#include <cmath>

namespace xtas {

namespace {
// "Save Annotation (Ctrl+S)": the action's text without mnemonic and ellipsis, and its key.
void showShortcutInTooltip(QAction *a)
{
    a->setToolTip(QStringLiteral("%1 (%2)").arg(QString(a->text()).remove(QLatin1Char('&')).remove(QStringLiteral("...")),
                                                 a->shortcut().toString(QKeySequence::NativeText)));
}
} // namespace

MainWindow::MainWindow(QString sampleFolder, QWidget *parent, RecoveryStore recovery)
    : QMainWindow(parent), m_sampleFolder(std::move(sampleFolder)), m_session(new WorkbenchSession(std::move(recovery), this)),
      m_model(new DatasetTreeModel(this))
{
    setWindowTitle(tr("XTAS Workbench"));
    setWindowIcon(QIcon(QStringLiteral(":/xtas/icons/xtas.png")));
    m_prompt = [this](const QString &title, const QString &text, QMessageBox::StandardButtons buttons) {
        return QMessageBox::question(this, title, text, buttons);
    };
    m_choose = [this](const QString &title, const QString &text, const QStringList &answers, const QString &none) {
        QMessageBox box(QMessageBox::Question, title, text, QMessageBox::NoButton, this);
        std::vector<QAbstractButton *> buttons;
        for (const QString &a : answers)
            buttons.push_back(box.addButton(a, QMessageBox::AcceptRole));
        if (!buttons.empty())
            box.setDefaultButton(qobject_cast<QPushButton *>(buttons.front()));
        box.setEscapeButton(none.isEmpty() ? box.addButton(QMessageBox::Cancel) : box.addButton(none, QMessageBox::RejectRole));
        box.exec();
        const auto it = std::find(buttons.begin(), buttons.end(), box.clickedButton());
        return it == buttons.end() ? -1 : int(it - buttons.begin());
    };

    // Left: the dataset browser above the selected stream's details.
    m_tree = new QTreeView;
    m_tree->setModel(m_model);
    m_tree->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_tree->setUniformRowHeights(true);
    // Names and frames whole; the status takes what is left (on a narrow panel the rest is
    // scrolled to, and every cell's tooltip is its whole text).
    m_tree->header()->setStretchLastSection(true);
    m_tree->header()->setSectionResizeMode(DatasetTreeModel::NameColumn, QHeaderView::ResizeToContents);
    m_tree->header()->setSectionResizeMode(DatasetTreeModel::FramesColumn, QHeaderView::ResizeToContents);
    m_tree->setAccessibleName(tr("Dataset browser"));
    m_details = new QTextBrowser;
    m_details->setAccessibleName(tr("Stream details"));
    auto *left = new QSplitter(Qt::Vertical);
    left->addWidget(m_tree);
    left->addWidget(m_details);
    left->setStretchFactor(0, 3);
    left->setStretchFactor(1, 1);

    // Centre: the views, the transport bar and the timeline; the player's shortcuts live here.
    m_player = new QWidget;
    m_video = new VideoPanel;
    m_video->setFocusPolicy(Qt::ClickFocus);
    m_timeline = new TimelineWidget;
    m_playback = new PlaybackController(this);
    m_position = new QLabel;
    m_position->setAccessibleName(tr("Position"));
    m_position->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_speed = new QComboBox;
    for (int q : PlaybackClock::kSpeedQuarters)
        m_speed->addItem(QStringLiteral("%1x").arg(q / 4.0), q);
    m_speed->setCurrentIndex(2);
    m_speed->setToolTip(tr("Playback speed ([ slower, ] faster)"));
    m_speed->setFocusPolicy(Qt::NoFocus);
    auto *playerLayout = new QVBoxLayout(m_player);
    playerLayout->setContentsMargins(4, 4, 4, 0);
    playerLayout->addWidget(m_video, 1);
    auto *transportRow = new QHBoxLayout;
    m_transport = transportRow;
    playerLayout->addLayout(transportRow);
    // The timeline is as tall as its tracks; the views take the rest.
    m_timeline->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    auto *centre = new QWidget;
    auto *centreLayout = new QVBoxLayout(centre);
    centreLayout->setContentsMargins(0, 0, 0, 4);
    centreLayout->addWidget(m_player, 1);
    centreLayout->addWidget(m_timeline);
    m_timelineScroll = new QScrollBar(Qt::Horizontal);
    m_timelineScroll->setAccessibleName(tr("Timeline position"));
    m_timelineScroll->setFocusPolicy(Qt::NoFocus);
    m_timelineScroll->hide();
    centreLayout->addWidget(m_timelineScroll);
    m_inspector = new InspectorPanel;
    m_reviewPanel = new ReviewPanel;
    auto *side = new QTabWidget;
    m_sideTabs = side;
    side->setObjectName(QStringLiteral("sideTabs"));
    side->addTab(m_inspector, tr("Inspector"));
    side->addTab(m_reviewPanel, tr("Review"));

    auto *main = new QSplitter;
    main->addWidget(left);
    main->addWidget(centre);
    main->addWidget(side);
    main->setStretchFactor(0, 0);
    main->setStretchFactor(1, 1);
    main->setStretchFactor(2, 0);
    main->setSizes({360, 900, 340});
    // No panel collapses or is squeezed to nothing on a small screen (1366x768): the side panels
    // keep a usable width and scroll, the views give way.
    main->setChildrenCollapsible(false);
    left->setMinimumWidth(240);
    side->setMinimumWidth(300);
    side->tabBar()->setUsesScrollButtons(true); // long tab names (de) must not widen the panel
    setCentralWidget(main);
    m_status = new StatusLine;
    m_status->setObjectName(QStringLiteral("status"));
    // A long message is cut at the window's edge instead of widening the window past the screen.
    m_status->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    m_status->setMinimumWidth(1);
    statusBar()->addWidget(m_status, 1);

    m_autosave = new QTimer(this);
    m_autosave->setInterval(60 * 1000);
    connect(m_autosave, &QTimer::timeout, this, &MainWindow::autosaveNow);
    m_autosave->start();
    m_digitTimer = new QTimer(this);
    m_digitTimer->setSingleShot(true);
    m_digitTimer->setInterval(700);
    connect(m_digitTimer, &QTimer::timeout, this, &MainWindow::applyPendingDigits);

    createActions();
    createModelActions();
    createIntentActions();
    {
        QSettings store;
        applySettings(WorkbenchSettings::load(store));
    }
    // The transport row: buttons for the player actions (short texts), speed, then the position.
    const std::pair<const char *, QString> buttons[] = {
        {"play", tr("Play")}, {"previousSegment", tr("|< Segment")}, {"previousFrame", tr("< Frame")},
        {"nextFrame", tr("Frame >")}, {"nextSegment", tr("Segment >|")}, {"loop", tr("Loop")}, {"live", tr("Live")}};
    for (const auto &[name, text] : buttons) {
        QAction *a = action(QString::fromLatin1(name));
        a->setIconText(text);
        auto *button = new QToolButton;
        button->setDefaultAction(a);
        button->setToolButtonStyle(Qt::ToolButtonTextOnly);
        button->setFocusPolicy(Qt::NoFocus);
        button->setAutoRaise(true);
        m_transport->addWidget(button);
    }
    m_transport->addWidget(m_speed);
    m_transport->addStretch(1);
    m_modelLabel = new QLabel;
    m_modelLabel->setAccessibleName(tr("Active model"));
    statusBar()->addPermanentWidget(m_modelLabel);
    showActiveModel();
    statusBar()->addPermanentWidget(m_position); // the whole width of the window, never cut
    // Every shortcut in its action's tooltip (menus show them; buttons and toolbars do not).
    for (QAction *a : findChildren<QAction *>())
        if (!a->shortcut().isEmpty())
            showShortcutInTooltip(a);

    connect(m_tree->selectionModel(), &QItemSelectionModel::currentChanged, this, &MainWindow::showSelection);
    connect(m_tree, &QTreeView::activated, this, [this] { m_timeline->setFocus(); }); // Enter: start annotating
    connect(m_timeline, &TimelineWidget::seekRequested, this, &MainWindow::seek);
    connect(m_timeline, &TimelineWidget::viewChanged, this, &MainWindow::syncTimelineScroll);
    connect(m_timelineScroll, &QScrollBar::valueChanged, this, [this](int first) { m_timeline->setFirstFrame(first); });
    connect(m_timeline, &TimelineWidget::boundaryMoved, this, [this](int boundary, int frame) {
        if (AnnotationEditor *e = currentEditor())
            reportEdit(e->moveBoundary(boundary, frame));
    });
    connect(m_inspector, &InspectorPanel::rowActivated, this, [this](int row) {
        if (AnnotationEditor *e = currentEditor(); e && row >= 0 && row < int(e->document().segments.size()))
            seek(e->document().segments[std::size_t(row)].start + streamOffset());
    });
    connect(m_playback, &PlaybackController::frameDue, this, [this](int frame) {
        m_playhead = frame;
        updatePosition();
    });
    connect(m_playback, &PlaybackController::playingChanged, this, [this](bool playing) {
        QAction *play = action(QStringLiteral("play"));
        play->setText(playing ? tr("Pause") : tr("Play"));
        play->setIconText(play->text());
        showShortcutInTooltip(play);
    });
    m_reviewPanel->setGroundTruthLookup([this](const QString &stream, int frame) {
        const AnnotationEditor *e = m_session->workspace()->openEditor(stream);
        if (!e || frame < 0 || frame >= e->document().frameCount)
            return -2;
        const int row = segmentAt(e->document().plainSegments(), frame);
        return row < 0 ? -2 : e->document().segments[std::size_t(row)].label;
    });
    connect(m_reviewPanel, &ReviewPanel::itemSelected, this, &MainWindow::selectReviewItem);
    connect(m_reviewPanel, &ReviewPanel::acceptRequested, this, &MainWindow::acceptSuggestion);
    connect(m_reviewPanel, &ReviewPanel::rejectRequested, this, &MainWindow::rejectSuggestion);
    connect(m_reviewPanel, &ReviewPanel::relabelRequested, this, [this](int index) {
        if (index < 0 || index >= int(m_session->review().items().size()))
            return; // a stale row of a queue rebuilt meanwhile
        const ReviewItem item = m_session->review().items()[std::size_t(index)];
        if (item.kind == ReviewKind::Mistake)
            return editMistakeSpan(index);
        LabelPalette palette(m_session->dataset().vocabulary, item.suggested >= 0 ? item.suggested : item.segment.label, this);
        // The dialog runs an event loop: the queue may be rebuilt meanwhile, so find the item again.
        if (palette.exec() == QDialog::Accepted && palette.chosenLabel() >= 0 && m_session->review().indexOf(item.key()) >= 0)
            relabelReviewItem(m_session->review().indexOf(item.key()), palette.chosenLabel());
    });
    connect(m_reviewPanel, &ReviewPanel::askVlmRequested, this, [this](int index) {
        if (index >= 0 && index < int(m_session->review().items().size()) && m_session->review().items()[std::size_t(index)].kind == ReviewKind::Segment)
            askVlm(m_session->review().items()[std::size_t(index)].stream);
    });
    connect(m_reviewPanel, &ReviewPanel::acceptAllRequested, this, &MainWindow::acceptAll);
    connect(m_reviewPanel, &ReviewPanel::scopeChanged, this, &MainWindow::rebuildReview);
    m_session->setEditorOpener([this](const QString &stream) { return openEditorAsking(stream); });
    connect(m_session, &WorkbenchSession::problem, m_status, &StatusLine::setText);
    connect(m_session, &WorkbenchSession::bundleChanged, this, [this] {
        showActiveModel();
        updateActions();
    });
    connect(m_session, &WorkbenchSession::overlaysChanged, this, [this] {
        m_timeline->setTracks(buildTracks()); // the queue was rebuilt by the session already
        updatePosition();
    });
    connect(m_session, &WorkbenchSession::reviewRebuilt, this, [this] { m_reviewPanel->setQueue(&m_session->review(), &m_session->dataset()); });
    // A decision taken, undone or redone: the queue shows it and the selection follows it.
    connect(m_session, &WorkbenchSession::decisionChanged, this, [this](const QString &key) {
        m_reviewPanel->refresh();
        if (const int index = m_session->review().indexOf(key); !m_acceptingAll && index >= 0 && m_reviewPanel->currentIndex() != index)
            selectReviewItem(index);
    });
    connect(m_speed, &QComboBox::activated, this, [this](int index) { setSpeed(m_speed->itemData(index).toInt()); });
    connect(m_session->workspace(), &AnnotationWorkspace::modifiedChanged, this, [this](const QString &stream, bool) {
        refreshStatus(stream);
        setWindowModified(m_session->workspace()->hasUnsavedChanges());
    });
    connect(m_session->workspace(), &AnnotationWorkspace::documentChanged, this, [this](const QString &stream) {
        if (stream != m_stream)
            return;
        if (!m_comparisonDir.isEmpty())
            m_timeline->setTracks(buildTracks()); // the disagreement follows the edit
        updatePosition();
    });
    resize(1600, 900);
    updateActions();
}

MainWindow::~MainWindow() = default;

QString MainWindow::activeModelText() const { return m_modelLabel->text(); }

void MainWindow::syncTimelineScroll()
{
    // In whole frames; hidden while everything is in view.
    const int visible = int(std::ceil(m_timeline->visibleFrames()));
    const int hidden = std::max(0, m_timeline->length() - visible);
    const QSignalBlocker block(m_timelineScroll);
    m_timelineScroll->setRange(0, hidden);
    m_timelineScroll->setPageStep(std::max(1, visible));
    m_timelineScroll->setSingleStep(std::max(1, visible / 20));
    m_timelineScroll->setValue(int(std::lround(m_timeline->firstFrame())));
    m_timelineScroll->setVisible(hidden > 0);
}

AnnotationEditor *MainWindow::currentEditor() const { return m_session->workspace()->openEditor(m_stream); }

void MainWindow::setAutosaveInterval(int ms)
{
    m_autosave->setInterval(std::max(1000, ms));
}

int MainWindow::autosaveInterval() const { return m_autosave->interval(); }
bool MainWindow::isAutosaveActive() const { return m_autosave->isActive(); }

bool MainWindow::openDataset(const QString &folder, QString *error, bool quiet)
{
    Expected<Dataset> opened = Dataset::open(folder); // said before anything is asked or closed
    if (!opened) {
        if (error)
            *error = opened.error();
        if (!quiet)
            QMessageBox::warning(this, tr("Cannot open the dataset"), opened.error());
        return false;
    }
    if (!askToKeepChanges(tr("Open another dataset")) || !askAboutRunningJobs(tr("Open another dataset")))
        return false;
    m_playback->stop();
    m_traces.clear();
    m_comparisonDir.clear(); // another dataset's streams
    m_comparisonFiles.clear();
    m_comparisonCache = {};
    if (m_live)
        action(QStringLiteral("live"))->setChecked(false);
    m_live = false;
    m_task.reset();
    m_taskPath.clear();
    m_demo = -1;
    m_stream.clear();
    m_video->clear();
    m_timeline->setGroundTruth(nullptr, 0, QString());
    m_timeline->setTracks({});
    m_timeline->setLength(0);
    m_inspector->setModel(nullptr);
    m_inspector->setSummary(QString());
    // What went wrong while opening (a prediction that does not fit, a broken TASK.json) stays in
    // the status line after the dataset's summary rather than under it.
    QStringList problems;
    const QMetaObject::Connection collect = connect(m_session, &WorkbenchSession::problem, this, [&problems](const QString &m) { problems << m; });
    m_session->openDataset(std::move(*opened), m_settings.modelBundle); // nothing of the old one is shown now
    disconnect(collect);
    const Dataset &ds = m_session->dataset();
    m_model->setDataset(ds);
    // The dataset's own task model, once nothing of the old dataset is selected any more.
    if (QString taskProblem; QFileInfo::exists(QDir(ds.root).filePath(QStringLiteral("TASK.json"))) &&
                             !setTaskModel(QDir(ds.root).filePath(QStringLiteral("TASK.json")), &taskProblem, true))
        problems << taskProblem;
    m_tree->expandToDepth(1);
    m_tree->resizeColumnToContents(DatasetTreeModel::FramesColumn);
    setWindowTitle(tr("%1[*] - XTAS Workbench").arg(QDir::toNativeSeparators(ds.root)));
    const QString summary = tr("%1 demonstrations, %2 streams, %3 classes").arg(ds.demonstrations.size()).arg(ds.streamCount()).arg(ds.vocabulary.size());
    m_openProblem = problems.value(0);
    m_status->setText(withOpenProblem(summary));
    m_details->clear();
    m_timeline->setVocabulary(ds.vocabulary);
    m_timeline->setMessage(tr("Select a stream in the dataset browser."));
    m_splitMenu->clear();
    for (const QString &split : ds.splitNames())
        m_splitMenu->addAction(split, this, [this, split] {
            QStringList streams;
            for (const StreamRef ref : m_session->dataset().streamsInSplit(split))
                streams << m_session->dataset().stream(ref).name;
            runInference(streams);
        });
    rebuildReview(); // the old dataset's queue must not stay behind
    updateActions();
    if (m_recordSession) {
        m_settings.rememberDataset(QFileInfo(ds.root).absoluteFilePath());
        saveSettings();
        rebuildRecentMenu();
    }
    return true;
}

QString MainWindow::withOpenProblem(const QString &message) const
{
    // The problem first: a long line is cut at the window's edge.
    return m_openProblem.isEmpty() ? message : tr("%1 — %2").arg(m_openProblem, message);
}

bool MainWindow::loadPredictions(const QString &folder, QString *error, bool quiet)
{
    QStringList problems;
    const int loaded = m_session->loadPredictions(folder, &problems);
    detectStreamMistakes(m_session->overlays().keys());
    m_status->setText(tr("Predictions for %1 streams loaded from %2").arg(loaded).arg(QDir::toNativeSeparators(folder)));
    if (!problems.isEmpty()) {
        if (error)
            *error = problems.join(QLatin1Char('\n'));
        if (!quiet)
            QMessageBox::warning(this, tr("Some predictions were not loaded"), problems.mid(0, 8).join(QLatin1Char('\n')));
    }
    return problems.isEmpty();
}

bool MainWindow::loadSuggestions(const QString &file, QString *error, bool quiet)
{
    if (auto loaded = m_session->loadSuggestions(file); !loaded) {
        if (error)
            *error = loaded.error();
        if (!quiet)
            QMessageBox::warning(this, tr("Cannot load the VLM suggestions"), loaded.error());
        return false;
    }
    return true;
}

bool MainWindow::selectStream(const QString &name)
{
    const QModelIndexList hits = m_model->match(m_model->index(0, 0), DatasetTreeModel::StreamNameRole, name, 1,
                                                Qt::MatchExactly | Qt::MatchRecursive);
    if (hits.isEmpty())
        return false;
    m_tree->scrollTo(hits.front());
    m_tree->setCurrentIndex(hits.front());
    return true;
}

void MainWindow::showSelection()
{
    const QModelIndex current = m_tree->currentIndex().siblingAtColumn(0);
    QString name = current.data(DatasetTreeModel::StreamNameRole).toString();
    if (name.isEmpty()) { // a demonstration row: its first view
        for (const Demonstration &d : m_session->dataset().demonstrations)
            if (d.id == current.data(DatasetTreeModel::DemonstrationRole).toString())
                name = d.streams.front().name;
    }
    const StreamRef ref = m_session->dataset().find(name);
    if (!ref.isValid()) {
        m_details->clear();
        return;
    }
    showDetails(ref);
    activateStream(name);
}

void MainWindow::showDetails(StreamRef ref)
{
    const Demonstration &demo = m_session->dataset().demonstration(ref);
    const StreamInfo &s = m_session->dataset().stream(ref);
    const auto file = [](const QString &rel) { return rel.isEmpty() ? tr("(none)") : rel.toHtmlEscaped(); };
    QString html = QStringLiteral("<h3>%1</h3><table>").arg(s.name.toHtmlEscaped());
    const auto row = [&html](const QString &key, const QString &value) {
        html += QStringLiteral("<tr><td><b>%1</b>&nbsp;&nbsp;</td><td>%2</td></tr>").arg(key, value);
    };
    row(tr("Demonstration"), QStringLiteral("%1 (%2)").arg(demo.id.toHtmlEscaped(), demo.domain == Domain::Hand ? tr("hand") : tr("robot")));
    row(tr("View"), s.view.isEmpty() ? tr("single") : s.view);
    row(tr("Splits"), s.splits.join(QStringLiteral(", ")).toHtmlEscaped());
    row(tr("Frames"), s.frames >= 0 ? QString::number(s.frames) : tr("unknown"));
    row(tr("Frame rate"), QStringLiteral("%1 fps (%2)").arg(s.fps.value(), 0, 'f', 3).arg(s.fps.toString()));
    row(tr("Frame offset"), QString::number(s.frameOffset));
    row(tr("Video"), file(s.video));
    row(tr("Features"), file(s.features));
    row(tr("Labels"), file(s.labels));
    row(tr("Annotation"), DatasetTreeModel::statusText(m_session->dataset().annotationStatus(ref)));
    html += QStringLiteral("</table>");
    m_details->setHtml(html);
}

int MainWindow::streamOffset() const
{
    const StreamRef ref = m_session->dataset().find(m_stream);
    return ref.isValid() ? m_session->dataset().stream(ref).frameOffset : 0;
}

void MainWindow::activateStream(const QString &name)
{
    const StreamRef ref = m_session->dataset().find(name);
    if (!ref.isValid() || name == m_stream)
        return;
    m_playback->stop();
    const bool sameDemo = ref.demo == m_demo;
    m_stream = name;
    if (!sameDemo) {
        m_demo = ref.demo;
        m_video->setDemonstration(m_session->dataset(), m_session->dataset().demonstration(ref), name);
        m_playhead = 0;
    } else {
        for (int i = 0; i < m_video->viewCount(); ++i)
            m_video->view(i)->setActive(m_session->dataset().demonstration(ref).streams[std::size_t(i)].name == name);
    }
    const StreamInfo &s = m_session->dataset().stream(ref);
    Expected<AnnotationEditor *> editor = editorFor(name);
    int length = m_video->length();
    if (editor) {
        m_session->undoGroup()->setActiveStack((*editor)->undoStack());
        m_timeline->setGroundTruth((*editor)->model(), s.frameOffset, s.view.isEmpty() ? tr("Ground truth") : tr("Ground truth (%1)").arg(s.view));
        m_inspector->setModel((*editor)->model());
        length = std::max(length, s.frameOffset + (*editor)->document().frameCount);
    } else {
        m_session->undoGroup()->setActiveStack(nullptr);
        m_timeline->setGroundTruth(nullptr, 0, QString());
        m_timeline->setMessage(editor.error());
        m_inspector->setModel(nullptr);
        m_status->setText(editor.error());
    }
    for (const StreamInfo &view : m_session->dataset().demonstration(ref).streams)
        length = std::max(length, view.frameOffset + std::max(0, view.frames));
    m_playback->setFps(s.fps);
    m_playback->setLength(length);
    m_timeline->setFps(s.fps);
    if (m_timeline->length() != length || !sameDemo)
        m_timeline->setLength(length);
    if (m_live)
        showLiveStream(); // this stream's live view (computed when not known yet)
    rebuildTracks();
    updatePosition();
    updateActions();
}

Expected<AnnotationEditor *> MainWindow::editorFor(const QString &stream) { return m_session->editor(stream); }

Expected<AnnotationEditor *> MainWindow::openEditorAsking(const QString &stream)
{
    Expected<AnnotationEditor *> editor = m_session->workspace()->editor(stream);
    const Dataset &ds = m_session->dataset();
    const StreamRef ref = ds.find(stream);
    // Only the label file can be started over: a broken annotation document is the user's work.
    if (!editor && ref.isValid() && !ds.stream(ref).labels.isEmpty() && !QFileInfo::exists(ds.annotationPath(ref)))
        editor = offerFreshStart(stream, editor.error());
    if (editor)
        offerRecovery(*editor); // an autosave (also of work started over) from before a crash
    return editor;
}

Expected<AnnotationEditor *> MainWindow::offerFreshStart(const QString &stream, const QString &why)
{
    const StreamInfo &info = m_session->dataset().stream(m_session->dataset().find(stream));
    struct Start {
        QString answer;
        AnnotationDocument doc;
        QString step;
    };
    std::vector<Start> starts;
    if (auto readable = m_session->workspace()->readableLabels(stream)) {
        const int frames = readable->frameCount;
        starts.push_back({tr("Start from the readable part (%1 of %2 frames labelled)").arg(frames - readable->unlabelledFrames()).arg(frames),
                          *readable, tr("Start from the readable part of %1").arg(QFileInfo(info.labels).fileName())});
    }
    const auto overlay = m_session->overlays().constFind(stream);
    if (overlay != m_session->overlays().constEnd() && (info.frames < 0 || overlay->frameCount() == info.frames))
        starts.push_back({tr("Start from the prediction"),
                          AnnotationDocument::fromLabels(stream, overlay->prediction, Provenance::Model, QString(), QDateTime::currentDateTimeUtc()),
                          tr("Start from the prediction")});
    const int frames = info.frames >= 0 ? info.frames : !starts.empty() ? starts.front().doc.frameCount : -1;
    if (frames > 0)
        starts.push_back({tr("Start empty"), AnnotationDocument::empty(stream, frames), tr("Start empty")});
    if (starts.empty())
        return makeError(why);
    QStringList answers;
    for (const Start &s : starts)
        answers << s.answer;
    const int chosen = m_choose(tr("The label file cannot be used"),
                                tr("%1\n\nStart the annotation of %2 another way? The label file stays as it is; saving writes "
                                   "annotations/%2.json.").arg(why, stream),
                                answers, QString());
    if (chosen < 0 || chosen >= int(starts.size()))
        return makeError(why);
    // An empty track is no undo step and nothing unsaved: the editor starts on it as it is.
    const Start &start = starts[std::size_t(chosen)];
    return m_session->workspace()->startEditor(stream, start.doc, start.step);
}

void MainWindow::rebuildTracks()
{
    m_timeline->setTracks(buildTracks());
    rebuildReview();
}

std::vector<TimelineTrack> MainWindow::buildTracks() const
{
    std::vector<TimelineTrack> tracks;
    if (m_demo < 0 || m_demo >= int(m_session->dataset().demonstrations.size()))
        return tracks;
    if (m_live) { // what was known at the playhead, nothing later
        appendIntentTracks(tracks);
        return tracks;
    }
    const Demonstration &demo = m_session->dataset().demonstrations[std::size_t(m_demo)];
    const Vocabulary &vocab = m_session->dataset().vocabulary;
    const auto viewName = [](const StreamInfo &s) { return s.view.isEmpty() ? s.name : s.view; };
    // A prediction track per view; the uncertainty tracks of the selected stream.
    for (const StreamInfo &s : demo.streams) {
        const auto it = m_session->overlays().constFind(s.name);
        if (it == m_session->overlays().constEnd())
            continue;
        TimelineTrack t;
        t.name = tr("Prediction (%1)").arg(viewName(s));
        t.offset = s.frameOffset;
        t.segments = segmentsFromLabels(it->prediction);
        tracks.push_back(std::move(t));
    }
    const auto it = m_session->overlays().constFind(m_stream);
    if (it != m_session->overlays().constEnd()) {
        const StreamOverlay *overlay = &*it;
        const int offset = streamOffset();
        if (!overlay->confidence.empty()) {
            TimelineTrack t;
            t.name = tr("Confidence");
            t.kind = TimelineTrack::Kind::Curve;
            t.offset = offset;
            t.values = overlay->confidence;
            tracks.push_back(std::move(t));
        }
        if (!overlay->setSize.empty()) {
            TimelineTrack t;
            t.name = tr("Set size");
            t.kind = TimelineTrack::Kind::Heat;
            t.offset = offset;
            t.values = overlay->setSize;
            t.maxValue = std::max(2.0f, *std::max_element(overlay->setSize.begin(), overlay->setSize.end()));
            // Looked up at hover time: the overlay table may have changed since.
            t.tooltip = [this, stream = m_stream](int frame) {
                const auto found = m_session->overlays().constFind(stream);
                if (found == m_session->overlays().constEnd() || frame >= int(found->setSize.size()))
                    return QString();
                const StreamOverlay *overlay = &*found;
                const Vocabulary &vocab = m_session->dataset().vocabulary;
                QStringList members;
                for (int c : overlay->setMembers(frame)) {
                    const float p = overlay->probability(c, frame);
                    members << (p >= 0 ? QStringLiteral("%1 %2").arg(vocab.displayName(c).toHtmlEscaped()).arg(p, 0, 'f', 2)
                                       : vocab.displayName(c).toHtmlEscaped());
                }
                return tr("<b>Set size %1</b> at frame %2<br>%3")
                    .arg(overlay->setSize[std::size_t(frame)], 0, 'f', 0).arg(frame).arg(members.join(QStringLiteral("<br>")));
            };
            tracks.push_back(std::move(t));
        }
        if (!overlay->flags.empty()) {
            TimelineTrack t;
            t.name = tr("Flagged");
            t.kind = TimelineTrack::Kind::Spans;
            t.offset = offset;
            t.length = overlay->frameCount();
            for (const FlaggedSegment &f : overlay->flags) {
                t.segments.push_back({f.segment.start, f.segment.end, kUnlabelled});
                QStringList why;
                if (f.lowConfidence)
                    why << tr("confidence %1").arg(f.meanConfidence, 0, 'f', 2);
                if (f.tooShort)
                    why << tr("short");
                t.spanTexts << why.join(QStringLiteral(", "));
            }
            tracks.push_back(std::move(t));
        }
        if (!overlay->suggestions.empty()) {
            TimelineTrack t;
            t.name = tr("VLM suggestions");
            t.kind = TimelineTrack::Kind::Spans;
            t.offset = offset;
            t.length = overlay->frameCount();
            for (const VlmSuggestionView &v : overlay->suggestions) {
                t.segments.push_back({v.segment.start, v.segment.end, v.suggested});
                t.spanTexts << (v.suggested >= 0 ? tr("%1%2").arg(vocab.displayName(v.suggested), v.accepted ? tr(" (accepted)") : QString())
                                                 : tr("no answer: %1").arg(v.answer.left(80)));
            }
            tracks.push_back(std::move(t));
        }
    }
    appendComparisonTracks(tracks);
    appendIntentTracks(tracks);
    return tracks;
}

int MainWindow::currentSegment() const
{
    const AnnotationEditor *e = currentEditor();
    return e ? segmentAt(e->document().plainSegments(), m_playhead - streamOffset()) : -1;
}

void MainWindow::seek(int demoFrame)
{
    const int last = std::max(0, m_timeline->length() - 1);
    m_playhead = std::clamp(demoFrame, 0, last);
    if (m_playback->isPlaying())
        m_playback->play(m_playhead); // keep playing from the new place
    updatePosition();
}

void MainWindow::updatePosition()
{
    m_video->showFrame(m_playhead);
    if (m_live)
        updateLiveView();
    m_timeline->setPlayhead(m_playhead);
    const int row = currentSegment();
    m_timeline->setSelectedSegment(row);
    m_inspector->setCurrentRow(row);
    const StreamRef ref = m_session->dataset().find(m_stream);
    if (!ref.isValid()) {
        m_position->clear();
        return;
    }
    const Demonstration &demo = m_session->dataset().demonstration(ref);
    const Rational fps = m_session->dataset().stream(ref).fps;
    QStringList views;
    for (const StreamInfo &s : demo.streams)
        if (demo.streams.size() > 1)
            views << QStringLiteral("%1 %2").arg(s.view.isEmpty() ? s.name : s.view).arg(m_playhead - s.frameOffset);
    m_position->setText(tr("frame %1 / %2   %3   %4").arg(m_playhead).arg(std::max(0, m_timeline->length() - 1))
                            .arg(formatFrameTime(m_playhead, fps), views.join(QStringLiteral("  "))));

    // The inspector: the ground-truth segment, then what each view's model says at this instant.
    // The stream's own frames, as the segment table and the edits count them; the demonstration
    // frame (the ruler's) beside it on a view that starts later.
    const int offset = m_session->dataset().stream(ref).frameOffset;
    const int frame = m_playhead - offset;
    QString html = offset == 0 ? tr("<b>Frame %1</b> (%2)").arg(frame).arg(formatFrameTime(frame, fps))
                               : tr("<b>Frame %1</b> of %2 (%3; demonstration frame %4)")
                                     .arg(frame).arg(m_stream.toHtmlEscaped(), formatFrameTime(frame, fps)).arg(m_playhead);
    const Vocabulary &vocab = m_session->dataset().vocabulary;
    if (const AnnotationEditor *e = currentEditor(); e && row >= 0) {
        const AnnotatedSegment &s = e->document().segments[std::size_t(row)];
        // Half-open as in the segment table ("End (excl.)"): the end is the first frame after it.
        html += tr("<p><b>Ground truth</b>: %1<br>segment %2 of %3, frames %4 to %5 (end excl.; %6 frames, %7 s)<br>%8%9</p>")
                    .arg(e->model()->labelText(s.label).toHtmlEscaped())
                    .arg(row + 1).arg(e->document().segments.size()).arg(s.start).arg(s.end).arg(s.end - s.start)
                    .arg(fps.secondsOf(s.end - s.start), 0, 'f', 2)
                    .arg(SegmentTrackModel::provenanceText(s.source), s.author.isEmpty() ? QString() : tr(" by %1").arg(s.author.toHtmlEscaped()));
    }
    for (const StreamInfo &s : demo.streams) {
        const auto it = m_session->overlays().constFind(s.name);
        const int frame = m_playhead - s.frameOffset;
        if (it == m_session->overlays().constEnd() || frame < 0 || frame >= it->frameCount())
            continue;
        html += tr("<p><b>Prediction (%1)</b>: %2").arg(s.view.isEmpty() ? s.name : s.view, vocab.displayName(it->prediction[std::size_t(frame)]).toHtmlEscaped());
        if (!it->confidence.empty())
            html += tr(", confidence %1").arg(it->confidence[std::size_t(frame)], 0, 'f', 2);
        const std::vector<int> members = it->setMembers(frame);
        if (!members.empty()) {
            html += tr("<br>prediction set (%1):").arg(members.size());
            for (int c : members) {
                const float p = it->probability(c, frame);
                html += QStringLiteral("<br>&nbsp;&nbsp;%1%2").arg(vocab.displayName(c).toHtmlEscaped(), p >= 0 ? QStringLiteral(" %1").arg(p, 0, 'f', 3) : QString());
            }
        }
        html += QStringLiteral("</p>");
    }
    html += streamStateSummary(); // done / approved, mainwindow_status.cpp
    html += comparisonSummary();
    m_inspector->setSummary(html);
}

void MainWindow::refreshStatus(const QString &stream)
{
    const StreamRef ref = m_session->dataset().find(stream);
    if (!ref.isValid())
        return;
    const AnnotationEditor *e = m_session->workspace()->openEditor(stream);
    m_model->setStreamStatus(stream, DatasetTreeModel::statusText(m_session->dataset().annotationStatus(ref)), e && e->isModified());
    if (stream == m_stream)
        showDetails(ref); // its Annotation row says the same as the browser
}

void MainWindow::closeEvent(QCloseEvent *event)
{
    // Closing already (asked and answered): the window stays until its cancelled jobs have ended
    // or had their time; then cancelJobsAndWait closes it again, and it closes without asking.
    if (m_jobsWait == JobsWait::Waiting) {
        event->ignore();
        return;
    }
    const bool answered = m_jobsWait == JobsWait::Over;
    m_jobsWait = JobsWait::None; // shown again, the window asks again when it closes
    // Both questions first; jobs are cancelled only once the window really closes.
    // While either question is open, what a finishing job wants to ask waits for the answers.
    m_askingToQuit = true;
    const bool quit = answered || (askAboutRunningJobs() && askToKeepChanges(tr("Quit")));
    m_askingToQuit = false;
    if (!quit) {
        event->ignore();
        askDeferredQuestions(); // staying: what finished while we asked
        return;
    }
    m_deferredQuestions.clear(); // quitting: nothing more to ask, nothing more to start
    m_closing = true;
    if (!answered) {
        cancelJobsAndWait();
        if (m_jobsWait == JobsWait::Waiting) {
            event->ignore(); // not yet: see above
            return;
        }
    }
    if (m_recordSession) {
        m_settings.lastStream = m_stream;
        m_settings.lastFrame = m_playhead;
        const bool zoomed = m_timeline->visibleFrames() < m_timeline->length() - 0.5; // the whole stream is the default
        m_settings.lastFramesPerPixel = zoomed ? m_timeline->framesPerPixel() : 0.0;
        m_settings.lastFirstFrame = zoomed ? m_timeline->firstFrame() : 0.0;
    }
    saveSettings();
    m_playback->stop();
    event->accept();
}

} // namespace xtas
