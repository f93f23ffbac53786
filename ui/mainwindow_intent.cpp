// MainWindow's intention and mistakes: the task model, the Mistakes track and its review items,
// and Live mode (the causal model's view up to the playhead with the Now / Next panel).
#include "mainwindow.h"

#include "annotation/segmenttrackmodel.h"
#include "inspectorpanel.h"
#include "intent/mistakerun.h"
#include "jobs/jobqueue.h"
#include "jobs/threadjob.h"
#include "ml/intentinference.h"
#include "ml/segmenter.h"
#include "nownextpanel.h"
#include "reviewpanel.h"
#include "timelinewidget.h"

#include <QAction>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QLabel>
#include <QMenuBar>
#include <QSpinBox>
#include <QStatusBar>
#include <QTabWidget>
#include <QCoreApplication>
#include <QHBoxLayout>

namespace xtas {

namespace {

// The Spans track of mistakes (stream frames); with `upTo` >= 0 only those raised by then.
TimelineTrack mistakesTrack(const std::vector<Mistake> &mistakes, int offset, int length, int upTo)
{
    TimelineTrack t;
    t.name = MainWindow::tr("Mistakes");
    t.kind = TimelineTrack::Kind::Spans;
    t.offset = offset;
    t.length = length;
    std::vector<Mistake> shown;
    for (const Mistake &m : mistakes)
        if (upTo < 0 || m.detectedAt <= upTo)
            shown.push_back(m);
    for (const Mistake &m : shown) {
        t.segments.push_back({m.start, std::max(m.start + 1, upTo >= 0 ? std::min(m.end, upTo + 1) : m.end), kUnlabelled});
        t.spanTexts << QStringLiteral("%1 %2").arg(WorkbenchSession::mistakeTypeText(m.type)).arg(m.score, 0, 'f', 2);
    }
    t.tooltip = [shown](int frame) {
        QStringList lines;
        for (const Mistake &m : shown)
            if (frame >= m.start && frame < m.end)
                lines << MainWindow::tr("<b>%1</b> (score %2, raised at frame %3)<br>%4")
                             .arg(WorkbenchSession::mistakeTypeText(m.type).toHtmlEscaped()).arg(m.score, 0, 'f', 2).arg(m.detectedAt).arg(m.reason.toHtmlEscaped());
        return lines.join(QStringLiteral("<br>"));
    };
    return t;
}

} // namespace

void MainWindow::createIntentActions()
{
    QMenu *model = m_modelMenu;
    QAction *before = action(QStringLiteral("showJobs"));
    const auto add = [&](const QString &text, const QString &name, std::function<void()> slot) {
        auto *a = new QAction(text, this);
        a->setObjectName(name);
        if (slot) // an empty std::function connected would throw when the action fires
            connect(a, &QAction::triggered, this, std::move(slot));
        model->insertAction(before, a);
        return a;
    };
    add(tr("&Learn Task Model"), QStringLiteral("learnTask"), [this] {
        QString error;
        if (!learnTaskModel(&error))
            QMessageBox::warning(this, tr("Cannot learn the task model"), error);
    });
    add(tr("Choose &Task Model..."), QStringLiteral("chooseTask"), [this] {
        const QString file = QFileDialog::getOpenFileName(this, tr("Task Model"), m_session->dataset().root, tr("Task models (*.json)"));
        if (!file.isEmpty())
            setTaskModel(file);
    });
    add(tr("Load &Mistakes..."), QStringLiteral("loadMistakes"), [this] {
        const QString dir = QFileDialog::getExistingDirectory(this, tr("Mistakes folder (xtas mistakes --out)"), m_session->dataset().root);
        if (!dir.isEmpty())
            loadMistakes(dir);
    });
    QAction *live = add(tr("&Live"), QStringLiteral("live"), {});
    live->setCheckable(true);
    live->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_L));
    live->setToolTip(tr("Live: the causal model's view up to the playhead, with the next action and alerts (Ctrl+L)"));
    connect(live, &QAction::toggled, this, [this](bool on) { setLive(on); });
    model->insertSeparator(before);

    // The Now / Next side tab (the Live button is on the transport row).
    m_nowNext = new NowNextPanel;
    m_nowNext->setObjectName(QStringLiteral("nowNext"));
    m_sideTabs->addTab(m_nowNext, tr("Now / Next"));
}

bool MainWindow::setTaskModel(const QString &path, QString *error, bool quiet)
{
    auto task = TaskModel::read(path);
    QString problem = task ? task->vocabularyMismatch(m_session->dataset().vocabulary, path) : task.error();
    if (!problem.isEmpty()) {
        if (error)
            *error = problem;
        if (!quiet)
            QMessageBox::warning(this, tr("Cannot use the task model"), problem);
        return false;
    }
    m_task = std::make_shared<const TaskModel>(std::move(*task));
    m_taskPath = path;
    m_traces.clear(); // computed with the old task model
    m_status->setText(tr("Task model %1: %2 steps from %3 correct demonstrations").arg(QDir::toNativeSeparators(path)).arg(m_task->stepCount()).arg(m_task->demonstrations));
    // Mistakes of the streams that already have predictions.
    detectStreamMistakes(m_session->overlays().keys());
    rebuildTracks();
    updatePosition();
    return true;
}

bool MainWindow::learnTaskModel(QString *error)
{
    QStringList splits;
    for (const QString &s : m_session->dataset().splitNames())
        if (s == QLatin1String("train") || s.endsWith(QLatin1String("_train")))
            splits << s;
    if (splits.isEmpty())
        splits = m_session->dataset().splitNames();
    auto task = xtas::learnTaskModel(m_session->dataset(), splits);
    if (!task) {
        if (error)
            *error = task.error();
        return false;
    }
    const QString path = QDir(m_session->dataset().root).filePath(QStringLiteral("TASK.json"));
    if (QFileInfo::exists(path) &&
        m_prompt(tr("Learn Task Model"), tr("Replace %1?").arg(QDir::toNativeSeparators(path)), QMessageBox::Yes | QMessageBox::No) != QMessageBox::Yes)
        return true;
    if (auto ok = task->write(path); !ok) {
        if (error)
            *error = ok.error();
        return false;
    }
    return setTaskModel(path, error, true);
}

void MainWindow::detectStreamMistakes(const QStringList &streams)
{
    if (!m_task)
        return;
    QHash<QString, std::vector<Mistake>> detected;
    for (const QString &stream : streams) {
        const auto overlay = m_session->overlays().constFind(stream);
        const StreamRef ref = m_session->dataset().find(stream);
        if (overlay == m_session->overlays().constEnd() || !ref.isValid())
            continue;
        detected.insert(stream, detectMistakesInOverlay(*m_task, m_session->dataset().vocabulary, *overlay, m_session->dataset().stream(ref).fps.value()));
    }
    m_session->setMistakes(detected);
}

bool MainWindow::loadMistakes(const QString &folder, QString *error, bool quiet)
{
    QHash<QString, std::vector<Mistake>> loaded;
    QStringList problems;
    for (const StreamRef &ref : m_session->dataset().allStreams()) {
        const QString file = QDir(folder).filePath(m_session->dataset().stream(ref).name + QStringLiteral(".mistakes.json"));
        if (!QFileInfo::exists(file))
            continue;
        QString scope;
        auto m = readMistakesFile(file, &scope);
        if (!m)
            problems << m.error();
        else if (scope != QLatin1String("stream"))
            problems << tr("%1: its frames are not the stream's (\"frames\" must be \"stream\")").arg(QDir::toNativeSeparators(file));
        else
            loaded.insert(m_session->dataset().stream(ref).name, *m);
    }
    if (loaded.isEmpty() && problems.isEmpty())
        problems << tr("%1: no <stream>.mistakes.json of this dataset's streams").arg(QDir::toNativeSeparators(folder));
    if (!problems.isEmpty()) {
        if (error)
            *error = problems.join(QLatin1Char('\n'));
        if (!quiet)
            QMessageBox::warning(this, tr("Some mistakes were not loaded"), problems.mid(0, 8).join(QLatin1Char('\n')));
    }
    m_session->setMistakes(loaded);
    rebuildTracks();
    updatePosition();
    if (!loaded.isEmpty())
        m_status->setText(tr("Mistakes of %n stream(s) loaded from %1", nullptr, int(loaded.size())).arg(QDir::toNativeSeparators(folder)));
    return problems.isEmpty();
}

const StreamTrace *MainWindow::liveTrace(const QString &stream) const
{
    const auto it = m_traces.constFind(stream);
    return it == m_traces.constEnd() ? nullptr : it->get();
}

void MainWindow::appendIntentTracks(std::vector<TimelineTrack> &tracks) const
{
    const StreamRef ref = m_session->dataset().find(m_stream);
    if (!ref.isValid())
        return;
    const int offset = m_session->dataset().stream(ref).frameOffset;
    if (!m_live) {
        const auto it = m_session->mistakes().constFind(m_stream);
        if (it != m_session->mistakes().constEnd())
            tracks.push_back(mistakesTrack(*it, offset, std::max(0, m_session->dataset().stream(ref).frames), -1));
        return;
    }
    const StreamTrace *trace = liveTrace(m_stream);
    if (!trace)
        return;
    const int T = int(trace->frames.size());
    const int now = std::clamp(m_playhead - offset, -1, T - 1);
    TimelineTrack action;
    action.name = tr("Live action");
    action.offset = offset;
    FrameLabels known;
    for (int t = 0; t <= now; ++t)
        known.push_back(trace->frames[std::size_t(t)].action);
    action.segments = segmentsFromLabels(known);
    action.length = T;
    tracks.push_back(std::move(action));
    TimelineTrack confidence;
    confidence.name = tr("Live confidence");
    confidence.kind = TimelineTrack::Kind::Curve;
    confidence.offset = offset;
    for (int t = 0; t <= now; ++t)
        confidence.values.push_back(trace->frames[std::size_t(t)].confidence);
    confidence.length = T;
    tracks.push_back(std::move(confidence));
    tracks.push_back(mistakesTrack(alertsUpTo(*trace, now), offset, T, now));
}

void MainWindow::updateLiveView()
{
    const StreamRef ref = m_session->dataset().find(m_stream);
    const StreamTrace *trace = liveTrace(m_stream);
    if (!ref.isValid() || !trace)
        return;
    m_timeline->setTracks(buildTracks());
    m_nowNext->showFrame(m_playhead - m_session->dataset().stream(ref).frameOffset);
}

bool MainWindow::startLive(QString *error)
{
    // The chosen bundle when it is causal, else the first causal one of the dataset's models/.
    QString live;
    const auto causal = [](const QString &folder) {
        auto bundle = ModelBundle::read(folder);
        return bundle && bundle->config.causal;
    };
    if (!m_session->bundle().isEmpty() && causal(m_session->bundle())) {
        live = m_session->bundle();
    } else {
        const QDir models(QDir(m_session->dataset().root).filePath(QStringLiteral("models")));
        for (const QString &name : models.entryList(QDir::Dirs | QDir::NoDotAndDotDot, QDir::Name))
            if (live.isEmpty() && causal(models.filePath(name)))
                live = models.filePath(name);
    }
    QString why;
    if (!m_task)
        why = tr("Live mode needs a task model: Model > Learn Task Model, or Choose Task Model.");
    else if (live.isEmpty())
        why = tr("Live mode needs a causal model: %1 is not causal (its output at a frame uses later frames, so it cannot show what "
                 "was known at the playhead) and the dataset's models/ holds none. Train one with `xtas train --causal`.")
                  .arg(m_session->bundle().isEmpty() ? tr("no bundle is chosen, and it") : QDir::toNativeSeparators(m_session->bundle()));
    if (!why.isEmpty()) {
        if (error)
            *error = why;
        return false;
    }
    if (m_tracesBundle != live) {
        m_traces.clear();
        m_tracesBundle = live;
    }
    return true;
}

Job *MainWindow::setLive(bool on)
{
    QAction *toggle = action(QStringLiteral("live"));
    if (on == m_live) {
        if (toggle->isChecked() != on)
            toggle->setChecked(on);
        return nullptr;
    }
    if (on) {
        QString error;
        if (!startLive(&error)) {
            m_status->setText(error);
            const QSignalBlocker block(toggle);
            toggle->setChecked(false);
            return nullptr;
        }
    }
    m_live = on;
    {
        const QSignalBlocker block(toggle);
        toggle->setChecked(on);
    }
    showActiveModel();
    if (!on) {
        // The ground truth and the offline tracks come back.
        m_timeline->setMessage(QString());
        const StreamRef ref = m_session->dataset().find(m_stream);
        if (AnnotationEditor *e = currentEditor(); e && ref.isValid()) {
            m_timeline->setGroundTruth(e->model(), m_session->dataset().stream(ref).frameOffset,
                                       m_session->dataset().stream(ref).view.isEmpty() ? tr("Ground truth") : tr("Ground truth (%1)").arg(m_session->dataset().stream(ref).view));
            m_inspector->setModel(e->model());
        }
        m_nowNext->setTrace(nullptr, nullptr, m_session->dataset().vocabulary, Rational(), tr("Turn on Live (Ctrl+L) to see the intention as it happens."));
        rebuildTracks();
        updatePosition();
        return nullptr;
    }
    m_sideTabs->setCurrentWidget(m_nowNext);
    return showLiveStream();
}

Job *MainWindow::showLiveStream()
{
    // Nothing from the future: the ground truth and its segment list are hidden while Live is on.
    m_timeline->setGroundTruth(nullptr, 0, QString());
    m_timeline->setMessage(tr("Live: the ground truth and everything after the playhead are hidden (Ctrl+L ends Live)"));
    m_inspector->setModel(nullptr);
    const StreamRef ref = m_session->dataset().find(m_stream);
    if (!ref.isValid())
        return nullptr;
    if (const auto trace = m_traces.value(m_stream)) {
        m_nowNext->setTrace(trace, m_task, m_session->dataset().vocabulary, m_session->dataset().stream(ref).fps);
        rebuildTracks();
        updatePosition();
        return nullptr;
    }
    m_nowNext->setTrace(nullptr, nullptr, m_session->dataset().vocabulary, Rational(), tr("Computing the live view of %1...").arg(m_stream));
    rebuildTracks();
    auto result = std::make_shared<StreamTrace>();
    auto *job = new ThreadJob(tr("Live view of %1").arg(m_stream),
                              [dataset = m_session->dataset(), bundle = m_tracesBundle, task = m_task, stream = m_stream, result](const JobContext &context) -> QString {
        context.progress(-1, QCoreApplication::translate("xtas::MainWindow", "running %1 frame by frame").arg(stream));
        auto trace = liveStreamTrace(dataset, bundle, *task, stream);
        if (!trace)
            return trace.error();
        *result = std::move(*trace);
        return QString();
    });
    // The trace belongs to the dataset, bundle and task model it was computed with.
    connect(job, &Job::finished, this, [this, result, root = m_session->dataset().root, bundle = m_tracesBundle, task = m_task](bool ok) {
        if (!ok || root != m_session->dataset().root || bundle != m_tracesBundle || task != m_task)
            return;
        const QString stream = result->stream;
        m_traces.insert(stream, std::shared_ptr<const StreamTrace>(result));
        if (m_live && stream == m_stream)
            showLiveStream();
    });
    m_session->jobs()->enqueue(job);
    return job;
}

bool MainWindow::setLiveNow(bool on, QString *error)
{
    if (on) {
        if (!startLive(error))
            return false;
    }
    if (on && !m_traces.contains(m_stream)) {
        auto trace = liveStreamTrace(m_session->dataset(), m_tracesBundle, *m_task, m_stream);
        if (!trace) {
            if (error)
                *error = trace.error();
            return false;
        }
        m_traces.insert(m_stream, std::make_shared<const StreamTrace>(std::move(*trace)));
    }
    return setLive(on) == nullptr && m_live == on;
}

bool MainWindow::confirmMistake(int index, std::optional<std::pair<int, int>> span) { return reviewDone(m_session->confirmMistake(index, span)); }
bool MainWindow::dismissMistake(int index) { return reviewDone(m_session->dismissMistake(index)); }

void MainWindow::editMistakeSpan(int index)
{
    if (index < 0 || index >= int(m_session->review().items().size()))
        return;
    const ReviewItem item = m_session->review().items()[std::size_t(index)];
    const AnnotationEditor *e = m_session->workspace()->openEditor(item.stream);
    const int frames = e ? e->document().frameCount : std::max(item.mistake.end, 1);
    QDialog dialog(this);
    dialog.setWindowTitle(tr("Mistake span"));
    auto *from = new QSpinBox, *to = new QSpinBox;
    from->setRange(0, std::max(0, frames - 1));
    to->setRange(1, std::max(1, frames));
    from->setValue(item.mistake.start);
    to->setValue(item.mistake.end);
    auto *form = new QFormLayout(&dialog);
    form->addRow(new QLabel(tr("%1: %2").arg(WorkbenchSession::mistakeTypeText(item.mistake.type), item.mistake.reason)));
    form->addRow(tr("First frame"), from);
    form->addRow(tr("End frame (exclusive)"), to);
    auto *buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    form->addRow(buttons);
    connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
    // The dialog runs an event loop: the queue may be rebuilt meanwhile, so find the item again.
    if (dialog.exec() == QDialog::Accepted && to->value() > from->value() && m_session->review().indexOf(item.key()) >= 0)
        confirmMistake(m_session->review().indexOf(item.key()), std::make_pair(from->value(), to->value()));
}

} // namespace xtas
