// The workbench's exchange with other annotation tools: the current stream's tracks to ELAN, CSV
// or Label Studio and a track from such a file into the editor (one undo step), and another
// annotator's folder as a comparison track with the frames where the two disagree.
#include "mainwindow.h"

#include "common/atomicfile.h"
#include "eval/agreement.h"
#include "interchange/streamtracks.h"
#include "timelinewidget.h"

#include <QAction>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QLabel>
#include <QMenu>
#include <QMessageBox>

namespace xtas {

namespace {

const char *const kTrackFilters = QT_TRANSLATE_NOOP("xtas::MainWindow", "ELAN (*.eaf);;CSV (*.csv);;Label Studio (*.json)");

} // namespace

void MainWindow::createExchangeActions(QMenu *file)
{
    QAction *exportAs = file->addAction(tr("Export Annotation &As..."), this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Export Annotation (ELAN, CSV, Label Studio)"),
                                                          QDir(m_session->dataset().root).filePath(m_stream + QStringLiteral(".eaf")), tr(kTrackFilters));
        QString error;
        if (!path.isEmpty() && !exportAnnotation(path, &error))
            QMessageBox::critical(this, tr("Not exported"), error);
    });
    exportAs->setObjectName(QStringLiteral("exportAs"));
    exportAs->setShortcut(QKeySequence(Qt::CTRL | Qt::ALT | Qt::Key_E));
    QAction *importFrom = file->addAction(tr("Import Annotation &From..."), this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, tr("Import Annotation (ELAN, CSV, Label Studio)"), m_session->dataset().root,
                                                          tr("Annotation files (*.eaf *.csv *.json);;") + tr(kTrackFilters));
        if (path.isEmpty())
            return;
        QString tier;
        if (trackFormatOfFile(path) == TrackFormat::Eaf) {
            auto tiers = eafTierNames(path);
            if (!tiers) {
                QMessageBox::critical(this, tr("Not imported"), tiers.error());
                return;
            }
            if (tiers->isEmpty()) {
                QMessageBox::critical(this, tr("Not imported"), tr("%1 has no tier with times to import.").arg(QDir::toNativeSeparators(path)));
                return;
            }
            bool ok = tiers->size() == 1;
            tier = tiers->front();
            if (!ok)
                tier = QInputDialog::getItem(this, tr("Import Annotation"), tr("Tier of %1:").arg(QFileInfo(path).fileName()), *tiers, 0, false, &ok);
            if (!ok)
                return;
        }
        QString error;
        if (!importAnnotation(path, tier, &error))
            QMessageBox::critical(this, tr("Not imported"), error);
    });
    importFrom->setObjectName(QStringLiteral("importFrom"));
    importFrom->setShortcut(QKeySequence(Qt::CTRL | Qt::ALT | Qt::Key_I));
    file->addSeparator();
    QAction *compare = file->addAction(tr("&Compare with Annotations..."), this, [this] {
        const QString dir = QFileDialog::getExistingDirectory(this, tr("Another Annotator's Folder (label files or annotations/)"), m_session->dataset().root);
        if (!dir.isEmpty())
            loadComparison(dir);
    });
    compare->setObjectName(QStringLiteral("compare"));
    QAction *close = file->addAction(tr("Close Comparison"), this, &MainWindow::closeComparison);
    close->setObjectName(QStringLiteral("closeComparison"));
}

StreamTracks MainWindow::currentStreamTracks() const
{
    StreamTracks tracks;
    const AnnotationEditor *e = currentEditor();
    const StreamRef ref = m_session->dataset().find(m_stream);
    if (!e || !ref.isValid())
        return tracks;
    // What the window shows, unsaved edits included.
    tracks.classTiers.push_back(trackFromLabels(QStringLiteral("ground truth"), e->document().labels(), m_session->dataset().vocabulary));
    const auto overlay = m_session->overlays().constFind(m_stream);
    if (overlay != m_session->overlays().constEnd()) {
        tracks.classTiers.push_back(trackFromLabels(QStringLiteral("prediction"), overlay->prediction, m_session->dataset().vocabulary));
        if (!overlay->suggestions.empty())
            tracks.noteTiers.push_back(suggestionTrack(overlay->suggestions, m_session->dataset().vocabulary));
    }
    const int frames = e->document().frameCount;
    if (auto truth = truthMistakes(m_session->dataset(), ref.demo); truth && !truth->empty())
        tracks.noteTiers.push_back(mistakeTrack(QStringLiteral("mistakes"), *truth, m_session->dataset().stream(ref).frameOffset, frames));
    if (const auto found = m_session->mistakes().constFind(m_stream); found != m_session->mistakes().constEnd() && !found->empty())
        tracks.noteTiers.push_back(mistakeTrack(QStringLiteral("mistakes detected"), *found, 0, frames));
    return tracks;
}

bool MainWindow::exportAnnotation(const QString &path, QString *error)
{
    const auto fail = [&](const QString &message) {
        if (error)
            *error = message;
        return false;
    };
    const StreamRef ref = m_session->dataset().find(m_stream);
    if (!currentEditor() || !ref.isValid())
        return fail(tr("Open a stream first."));
    const std::optional<TrackFormat> format = trackFormatOfFile(path);
    if (!format)
        return fail(tr("%1: unknown format; the file name must end in .eaf (ELAN), .csv or .json (Label Studio)").arg(path));
    TrackFileOptions options;
    options.author = currentEditor()->author();
    options.date = QDateTime::currentDateTimeUtc();
    if (auto written = writeFileAtomically(path, formatStreamTracks(m_session->dataset(), ref, currentStreamTracks(), *format, path, options)); !written)
        return fail(written.error());
    m_status->setText(tr("Exported %1").arg(QDir::toNativeSeparators(path)));
    return true;
}

bool MainWindow::importAnnotation(const QString &path, const QString &tier, QString *error)
{
    const auto fail = [&](const QString &message) {
        if (error)
            *error = message;
        return false;
    };
    AnnotationEditor *e = currentEditor();
    const StreamRef ref = m_session->dataset().find(m_stream);
    if (!e || !ref.isValid())
        return fail(tr("Open a stream first."));
    const std::optional<TrackFormat> format = trackFormatOfFile(path);
    if (!format)
        return fail(tr("%1: unknown format; the file name must end in .eaf (ELAN), .csv or .json (Label Studio)").arg(path));
    TrackReadOptions read;
    read.tier = tier;
    read.choice.media = {QFileInfo(m_session->dataset().stream(ref).video).fileName(), m_stream};
    auto track = readTrackFile(path, *format, m_session->dataset().stream(ref).fps, read);
    if (!track)
        return fail(track.error());
    TrackImportOptions options;
    options.author = e->author();
    options.time = QDateTime::currentDateTimeUtc();
    TrackImportReport report;
    auto doc = documentFromTrack(*track, path, m_stream, e->document().frameCount, m_session->dataset().vocabulary, options, &report);
    if (!doc)
        return fail(doc.error());
    doc->mistakes = e->document().mistakes; // confirmed in review: not part of a label track
    if (auto replaced = e->replace(*doc, tr("Import %1").arg(QFileInfo(path).fileName())); !replaced)
        return fail(replaced.error());
    m_status->setText(tr("Imported %1: %2").arg(QFileInfo(path).fileName(), report.toText(tr("unlabelled frames"))));
    return true;
}

bool MainWindow::loadComparison(const QString &folder, QString *error, bool quiet)
{
    auto files = agreementLabelFiles(folder);
    QString problem = files ? QString() : files.error();
    if (files && files->empty())
        problem = tr("%1: no label files or annotation documents").arg(folder);
    if (!problem.isEmpty()) {
        if (error)
            *error = problem;
        if (!quiet)
            QMessageBox::warning(this, tr("Cannot compare"), problem);
        return false;
    }
    m_comparisonDir = folder;
    m_comparisonFiles = std::move(*files);
    m_comparisonCache = {};
    rebuildTracks();
    updatePosition();
    updateActions();
    m_status->setText(tr("Comparing with %1 (%n stream(s))", nullptr, int(m_comparisonFiles.size())).arg(QDir::toNativeSeparators(folder)));
    return true;
}

void MainWindow::closeComparison()
{
    m_comparisonDir.clear();
    m_comparisonFiles.clear();
    m_comparisonCache = {};
    rebuildTracks();
    updatePosition();
    updateActions();
}

const MainWindow::Comparison &MainWindow::comparisonOfCurrentStream() const
{
    const AnnotationEditor *e = currentEditor();
    const quint64 revision = e ? e->revision() : 0;
    Comparison &c = m_comparisonCache;
    if (c.stream == m_stream && c.editor == e && c.revision == revision && c.folder == m_comparisonDir)
        return c;
    c = Comparison{m_comparisonDir, m_stream, e, revision, {}, {}, {}};
    const auto file = m_comparisonFiles.find(m_stream);
    if (!e || file == m_comparisonFiles.end())
        return c;
    auto labels = readAgreementLabels(file->second, m_session->dataset().vocabulary);
    if (!labels) {
        c.summary = tr("<p><b>Comparison</b>: %1</p>").arg(labels.error().toHtmlEscaped());
        return c;
    }
    c.labels = *labels;
    const FrameLabels mine = e->document().labels();
    if (mine.size() != labels->size()) {
        c.summary = tr("<p><b>Comparison</b>: %1 has %2 frames, this stream %3</p>").arg(file->second.toHtmlEscaped()).arg(labels->size()).arg(mine.size());
        return c;
    }
    FrameLabels fullyLabelled = mine;
    int unlabelled = 0;
    for (size_t t = 0; t < mine.size(); ++t) {
        if (mine[t] != (*labels)[t])
            c.disagreement.push_back(Segment{int(t), int(t) + 1, kUnlabelled});
        if (mine[t] == kUnlabelled)
            ++unlabelled;
    }
    // Neighbouring frames of disagreement as one span.
    Segments merged;
    for (const Segment &s : c.disagreement) {
        if (!merged.empty() && merged.back().end == s.start)
            merged.back().end = s.end;
        else
            merged.push_back(s);
    }
    c.disagreement = merged;
    const QString folderName = QDir(m_comparisonDir).dirName().toHtmlEscaped();
    if (unlabelled > 0) {
        c.summary = tr("<p><b>Agreement with %1</b>: %2 frames are unlabelled here; the measures need every frame labelled</p>")
                        .arg(folderName).arg(unlabelled);
        return c;
    }
    AgreementCounter counter(m_session->dataset().vocabulary.size(), m_session->dataset().vocabulary.backgroundMask());
    if (auto added = counter.add(*labels, mine, m_stream); !added) {
        c.summary = tr("<p><b>Comparison</b>: %1</p>").arg(added.error().toHtmlEscaped());
        return c;
    }
    const AgreementScores s = counter.scores();
    c.summary = tr("<p><b>Agreement with %1</b>: Acc %2, kappa %3, Edit %4, F1@50 %5<br>%n disagreeing span(s)</p>", nullptr,
                   int(c.disagreement.size()))
                    .arg(folderName).arg(s.accuracy, 0, 'f', 2).arg(s.kappa ? QString::number(*s.kappa, 'f', 3) : tr("n/a"))
                    .arg(s.edit, 0, 'f', 2).arg(s.f1[2], 0, 'f', 2);
    return c;
}

void MainWindow::appendComparisonTracks(std::vector<TimelineTrack> &tracks) const
{
    if (m_comparisonDir.isEmpty())
        return;
    const Comparison &c = comparisonOfCurrentStream();
    if (c.labels.empty())
        return;
    TimelineTrack labels;
    labels.name = tr("Compared (%1)").arg(QDir(m_comparisonDir).dirName());
    labels.offset = streamOffset();
    labels.segments = segmentsFromLabels(c.labels);
    tracks.push_back(std::move(labels));
    TimelineTrack spans;
    spans.name = tr("Disagreement");
    spans.kind = TimelineTrack::Kind::Spans;
    spans.offset = streamOffset();
    spans.length = int(c.labels.size());
    spans.segments = c.disagreement;
    tracks.push_back(std::move(spans));
}

QString MainWindow::comparisonSummary() const { return m_comparisonDir.isEmpty() ? QString() : comparisonOfCurrentStream().summary; }

} // namespace xtas
