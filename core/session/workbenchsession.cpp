#include "session/workbenchsession.h"

#include "annotation/segmentedits.h"
#include "jobs/jobqueue.h"
#include "review/predictionsinfo.h"

#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QUndoGroup>
#include <QUndoStack>

#include <algorithm>

namespace xtas {

namespace {

bool bundleHasCalibration(const QString &bundle)
{
    QFile f(QDir(bundle).filePath(QStringLiteral("model.json")));
    return f.open(QIODevice::ReadOnly) && QJsonDocument::fromJson(f.read(16 << 20)).object().value(QStringLiteral("calibration")).isObject();
}

bool isBundle(const QString &folder)
{
    return !folder.isEmpty() && QFileInfo::exists(QDir(folder).filePath(QStringLiteral("model.json")));
}

} // namespace

QString WorkbenchSession::mistakeTypeText(const QString &type)
{
    if (type == mistaketype::skippedStep)
        return tr("skipped step");
    if (type == mistaketype::repeatedAction)
        return tr("repeated");
    if (type == mistaketype::outOfOrder)
        return tr("out of order");
    if (type == mistaketype::unusualDuration)
        return tr("unusual duration");
    if (type == mistaketype::unexpectedAction)
        return tr("unexpected");
    return type;
}

WorkbenchSession::WorkbenchSession(RecoveryStore recovery, QObject *parent)
    : QObject(parent), m_workspace(new AnnotationWorkspace(std::move(recovery), this)), m_undoGroup(new QUndoGroup(this)),
      m_jobs(new JobQueue(this))
{
}

WorkbenchSession::~WorkbenchSession() = default;

// ---- The dataset

Expected<void> WorkbenchSession::openDataset(const QString &folder, const QString &preferredBundle)
{
    Expected<Dataset> ds = Dataset::open(folder);
    if (!ds)
        return makeError(ds.error());
    openDataset(std::move(*ds), preferredBundle);
    return {};
}

void WorkbenchSession::openDataset(Dataset dataset, const QString &preferredBundle)
{
    m_jobs->cancelAll(); // their results belong to the old dataset (and are dropped by generation)
    ++m_generation;
    for (QUndoStack *stack : m_undoGroup->stacks())
        m_undoGroup->removeStack(stack);
    m_dataset = std::move(dataset);
    m_workspace->setDataset(m_dataset);
    m_overlays.clear();
    m_suggestions.clear();
    m_mistakes.clear();
    m_unsavedDecisions.clear();
    m_scope.clear();
    m_review = ReviewQueue();
    chooseBundle(preferredBundle);
    // The dataset's predictions (xtas predict --out predictions) and what the workbench kept from
    // its own inference runs: per stream the newer of the two.
    QStringList problems;
    const QString predictions = QDir(m_dataset.root).filePath(QStringLiteral("predictions"));
    const QString kept = keptPredictionsFolder(m_dataset.root);
    std::vector<StreamOverlay> overlays = QFileInfo(predictions).isDir() ? collectPredictions(predictions, &problems) : std::vector<StreamOverlay>();
    if (QFileInfo(kept).isDir())
        for (StreamOverlay &o : collectPredictions(kept, &problems)) {
            const auto newest = [&](const QString &dir) {
                QDateTime t;
                for (const char *suffix : {".txt", ".logits.npy"})
                    t = std::max(t, QFileInfo(QDir(dir).filePath(o.stream + QLatin1String(suffix))).lastModified());
                return t;
            };
            const auto same = std::find_if(overlays.begin(), overlays.end(), [&](const StreamOverlay &x) { return x.stream == o.stream; });
            if (same == overlays.end())
                overlays.push_back(std::move(o));
            else if (newest(kept) >= newest(predictions))
                *same = std::move(o);
        }
    setOverlays(std::move(overlays));
    if (!problems.isEmpty())
        Q_EMIT problem(problems.front());
}

Expected<void> WorkbenchSession::reloadDatasetFiles()
{
    Expected<Dataset> ds = Dataset::open(m_dataset.root);
    if (!ds)
        return makeError(ds.error());
    m_dataset = std::move(*ds);
    m_workspace->replaceDataset(m_dataset);
    return {};
}

void WorkbenchSession::chooseBundle(const QString &preferred)
{
    // The one used last if it still exists, else the dataset's own (models/*/, by name).
    if (!isBundle(m_bundle)) {
        m_bundle.clear();
        if (isBundle(preferred))
            m_bundle = QDir::cleanPath(preferred);
        const QDir models(QDir(m_dataset.root).filePath(QStringLiteral("models")));
        for (const QString &name : models.entryList(QDir::Dirs | QDir::NoDotAndDotDot, QDir::Name))
            if (m_bundle.isEmpty() && isBundle(models.filePath(name)))
                m_bundle = models.filePath(name);
    }
    m_bundleCalibrated = isBundle(m_bundle) && bundleHasCalibration(m_bundle);
    Q_EMIT bundleChanged();
}

Expected<void> WorkbenchSession::setBundle(const QString &folder)
{
    if (!isBundle(folder))
        return makeError(tr("%1 is not a model bundle (no model.json)").arg(QDir::toNativeSeparators(folder)));
    m_bundle = QDir::cleanPath(folder);
    m_bundleCalibrated = bundleHasCalibration(m_bundle);
    Q_EMIT bundleChanged();
    return {};
}

// ---- Annotation

Expected<AnnotationEditor *> WorkbenchSession::editor(const QString &stream)
{
    const bool wasOpen = m_workspace->openEditor(stream) != nullptr;
    Expected<AnnotationEditor *> e = m_opener && !wasOpen ? m_opener(stream) : m_workspace->editor(stream);
    if (e && !m_undoGroup->stacks().contains((*e)->undoStack()))
        m_undoGroup->addStack((*e)->undoStack());
    return e;
}

Expected<void> WorkbenchSession::save(const QString &stream)
{
    if (auto ok = m_workspace->save(stream); !ok)
        return ok;
    writeReviewDecisions({stream});
    return {};
}

QStringList WorkbenchSession::saveAll()
{
    const QStringList streams = m_workspace->modifiedStreams();
    const QStringList errors = m_workspace->saveAll();
    QStringList saved;
    for (const QString &s : streams)
        if (const AnnotationEditor *e = m_workspace->openEditor(s); e && !e->isModified())
            saved << s;
    writeReviewDecisions(saved);
    return errors;
}

void WorkbenchSession::writeReviewDecisions(const QStringList &savedStreams)
{
    ReviewQueue::DecisionChanges changes;
    for (auto it = m_unsavedDecisions.begin(); it != m_unsavedDecisions.end();) {
        if (savedStreams.contains(ReviewQueue::streamOfKey(it.key()))) {
            changes.insert(it.key(), *it);
            it = m_unsavedDecisions.erase(it);
        } else {
            ++it;
        }
    }
    if (changes.isEmpty())
        return;
    if (auto ok = ReviewQueue::updateDecisionsFile(reviewPath(), m_dataset.vocabulary, changes); !ok) {
        Q_EMIT problem(ok.error());
        for (auto it = changes.constBegin(); it != changes.constEnd(); ++it) // tried again with the next save
            m_unsavedDecisions.insert(it.key(), *it);
    }
}

// ---- What the models said

QString WorkbenchSession::keptPredictionsFolder(const QString &datasetRoot)
{
    return QDir(datasetRoot).filePath(QStringLiteral("workbench/predictions"));
}

const StreamOverlay *WorkbenchSession::overlay(const QString &stream) const
{
    const auto it = m_overlays.constFind(stream);
    return it == m_overlays.constEnd() ? nullptr : &*it;
}

void WorkbenchSession::setOverlays(std::vector<StreamOverlay> overlays, bool keep)
{
    if (overlays.empty())
        return;
    QStringList streams, kept;
    bool keepable = keep;
    if (keep) { // no old record may pass for files rewritten below should the writing stop halfway
        QStringList replaced;
        for (const StreamOverlay &o : overlays)
            replaced << o.stream;
        if (auto ok = forgetPredictions(keptPredictionsFolder(m_dataset.root), replaced); !ok) {
            Q_EMIT problem(tr("The predictions are shown but not kept: %1").arg(ok.error()));
            keepable = false;
        }
    }
    for (StreamOverlay &o : overlays) {
        if (keepable) {
            if (auto ok = saveStreamOverlay(keptPredictionsFolder(m_dataset.root), o, m_dataset.vocabulary); !ok)
                Q_EMIT problem(tr("The prediction of %1 is shown but not kept: %2").arg(o.stream, ok.error()));
            else
                kept << o.stream;
        }
        o.attachSuggestions(m_suggestions.value(o.stream));
        streams << o.stream;
        m_overlays.insert(o.stream, std::move(o));
    }
    if (!kept.isEmpty()) // which bundle made them, temperature 1; the folder's other streams keep theirs
        if (auto ok = saveOverlayFolderInfo(keptPredictionsFolder(m_dataset.root), m_bundle, kept); !ok)
            Q_EMIT problem(ok.error());
    rebuildReview();
    Q_EMIT overlaysChanged(streams);
}

std::vector<StreamOverlay> WorkbenchSession::collectPredictions(const QString &folder, QStringList *problems) const
{
    // predictions.json once for all streams; read again should a writer (xtas predict into the
    // same folder) have replaced streams while they were read, so no stream's logits meet an
    // older record's temperature.
    std::vector<StreamOverlay> loaded;
    QStringList found;
    for (int attempt = 0; attempt < 3; ++attempt) {
        loaded.clear();
        found.clear();
        const PredictionRecords records = PredictionRecords::read(folder);
        for (const StreamRef ref : m_dataset.allStreams()) {
            const StreamInfo &s = m_dataset.stream(ref);
            int frames = s.frames;
            if (frames < 0)
                if (AnnotationEditor *e = m_workspace->openEditor(s.name))
                    frames = e->document().frameCount;
            auto overlay = loadStreamOverlay(folder, s.name, m_dataset.vocabulary, frames, {}, &records);
            if (!overlay)
                found << overlay.error();
            else if (overlay->has_value())
                loaded.push_back(std::move(**overlay));
        }
        if (!records.error().isEmpty())
            found << tr("%1 (its streams are shown with temperature 1)").arg(records.error());
        if (records.isCurrent())
            break;
    }
    if (problems)
        *problems << found;
    return loaded;
}

int WorkbenchSession::loadPredictions(const QString &folder, QStringList *problems)
{
    QStringList found;
    std::vector<StreamOverlay> loaded = collectPredictions(folder, &found);
    if (loaded.empty() && found.isEmpty())
        found << tr("%1: no predictions for any stream of this dataset (expected <stream>.txt or <stream>.logits.npy)").arg(folder);
    if (problems)
        *problems << found;
    const int n = int(loaded.size());
    setOverlays(std::move(loaded));
    return n;
}

Expected<void> WorkbenchSession::loadSuggestions(const QString &file)
{
    auto loaded = loadVlmSuggestions(file, m_dataset.vocabulary);
    if (!loaded)
        return makeError(loaded.error());
    m_suggestions = std::move(*loaded);
    for (auto it = m_overlays.begin(); it != m_overlays.end(); ++it)
        it->attachSuggestions(m_suggestions.value(it.key()));
    rebuildReview();
    Q_EMIT overlaysChanged(m_overlays.keys());
    return {};
}

void WorkbenchSession::setSuggestions(const QString &stream, std::vector<VlmSuggestionView> suggestions)
{
    m_suggestions[stream] = std::move(suggestions);
    if (auto found = m_overlays.find(stream); found != m_overlays.end())
        found->attachSuggestions(m_suggestions.value(stream));
    rebuildReview();
    Q_EMIT overlaysChanged({stream});
}

void WorkbenchSession::setMistakes(const QHash<QString, std::vector<Mistake>> &byStream)
{
    for (auto it = byStream.constBegin(); it != byStream.constEnd(); ++it)
        m_mistakes.insert(it.key(), it.value());
    rebuildReview();
    Q_EMIT overlaysChanged(byStream.keys());
}

// ---- Review

QString WorkbenchSession::reviewPath() const
{
    return QDir(m_dataset.root).filePath(QStringLiteral("annotations/review.json"));
}

void WorkbenchSession::setReviewScope(const QStringList &streams)
{
    m_scope = streams;
    rebuildReview();
}

void WorkbenchSession::rebuildReview()
{
    m_review = ReviewQueue::build(m_overlays, m_scope, m_mistakes);
    if (hasDataset())
        if (auto ok = m_review.loadDecisions(reviewPath(), m_dataset.vocabulary); !ok)
            Q_EMIT problem(ok.error());
    for (auto it = m_unsavedDecisions.constBegin(); it != m_unsavedDecisions.constEnd(); ++it) // not saved yet
        m_review.setDecision(it.key(), it->first, it->second, m_dataset.vocabulary);
    Q_EMIT reviewRebuilt();
}

void WorkbenchSession::setDecision(const QString &key, ReviewDecision decision, int label)
{
    m_review.setDecision(key, decision, label, m_dataset.vocabulary);
    m_unsavedDecisions.insert(key, {decision, label});
    Q_EMIT decisionChanged(key);
}

Expected<void> WorkbenchSession::checkIndex(int index) const
{
    if (index < 0 || index >= int(m_review.items().size()))
        return makeError(tr("There is no review item %1 (the queue has %2)").arg(index).arg(m_review.items().size()));
    return {};
}

Expected<void> WorkbenchSession::pushReviewStep(int index, std::optional<int> label, Provenance source, ReviewDecision decision, const QString &text)
{
    const ReviewItem item = m_review.items()[std::size_t(index)];
    Expected<AnnotationEditor *> e = editor(item.stream);
    if (!e)
        return makeError(e.error());
    std::optional<AnnotationDocument> next;
    if (label) {
        const EditStamp stamp{source, (*e)->author(), QDateTime::currentDateTimeUtc()};
        Expected<AnnotationDocument> assigned = assignRange((*e)->document(), item.segment.start, item.segment.end, *label, stamp);
        if (!assigned)
            return makeError(assigned.error());
        next = std::move(*assigned);
    }
    const QString key = item.key();
    const int finalLabel = label.value_or(-1);
    return (*e)->pushStep(std::move(next), text, [this, key, decision, finalLabel](bool done) {
        setDecision(key, done ? decision : ReviewDecision::Pending, finalLabel);
    });
}

Expected<void> WorkbenchSession::accept(int index)
{
    if (auto ok = checkIndex(index); !ok)
        return ok;
    const ReviewItem &item = m_review.items()[std::size_t(index)];
    if (item.kind == ReviewKind::Mistake)
        return confirmMistake(index);
    if (item.suggested < 0)
        return makeError(tr("No VLM suggestion for this segment: Q asks the VLM, E relabels by hand."));
    return pushReviewStep(index, item.suggested, Provenance::Vlm, ReviewDecision::Accepted,
                          tr("Accept VLM suggestion %1 for frames %2-%3").arg(m_dataset.vocabulary.displayName(item.suggested))
                              .arg(item.segment.start).arg(item.segment.end - 1));
}

Expected<void> WorkbenchSession::reject(int index)
{
    if (auto ok = checkIndex(index); !ok)
        return ok;
    const ReviewItem &item = m_review.items()[std::size_t(index)];
    if (item.kind == ReviewKind::Mistake)
        return dismissMistake(index);
    return pushReviewStep(index, std::nullopt, Provenance::Human, ReviewDecision::Rejected,
                          tr("Reject the suggestion for frames %1-%2").arg(item.segment.start).arg(item.segment.end - 1));
}

Expected<void> WorkbenchSession::relabel(int index, int label)
{
    if (auto ok = checkIndex(index); !ok)
        return ok;
    if (label < 0 || label >= m_dataset.vocabulary.size())
        return makeError(tr("There is no class %1 (the vocabulary has %2)").arg(label).arg(m_dataset.vocabulary.size()));
    const ReviewItem &item = m_review.items()[std::size_t(index)];
    return pushReviewStep(index, label, Provenance::Human, ReviewDecision::Relabelled,
                          tr("Relabel frames %1-%2 as %3").arg(item.segment.start).arg(item.segment.end - 1).arg(m_dataset.vocabulary.displayName(label)));
}

Expected<void> WorkbenchSession::confirmMistake(int index, std::optional<std::pair<int, int>> span)
{
    if (auto ok = checkIndex(index); !ok)
        return ok;
    const ReviewItem item = m_review.items()[std::size_t(index)];
    if (item.kind != ReviewKind::Mistake)
        return makeError(tr("Review item %1 is not a mistake").arg(index));
    if (item.decision == ReviewDecision::Accepted || item.decision == ReviewDecision::Edited)
        return makeError(tr("This mistake is confirmed already (Undo takes it back)."));
    Expected<AnnotationEditor *> e = editor(item.stream);
    if (!e)
        return makeError(e.error());
    AnnotationDocument next = (*e)->document();
    AnnotatedMistake m;
    m.type = item.mistake.type;
    m.step = item.mistake.step;
    m.start = std::clamp(span ? span->first : item.mistake.start, 0, std::max(0, next.frameCount - 1));
    m.end = std::clamp(span ? span->second : item.mistake.end, m.start + 1, std::max(1, next.frameCount));
    m.reason = item.mistake.reason;
    m.author = (*e)->author();
    m.time = QDateTime::currentDateTimeUtc();
    next.mistakes.push_back(m);
    const ReviewDecision decision = span ? ReviewDecision::Edited : ReviewDecision::Accepted;
    const QString key = item.key();
    return (*e)->pushStep(std::move(next), tr("Confirm %1 at frames %2-%3").arg(mistakeTypeText(m.type)).arg(m.start).arg(m.end - 1),
                          [this, key, decision](bool done) { setDecision(key, done ? decision : ReviewDecision::Pending, -1); });
}

Expected<void> WorkbenchSession::dismissMistake(int index)
{
    if (auto ok = checkIndex(index); !ok)
        return ok;
    const ReviewItem &item = m_review.items()[std::size_t(index)];
    if (item.kind != ReviewKind::Mistake)
        return makeError(tr("Review item %1 is not a mistake").arg(index));
    return pushReviewStep(index, std::nullopt, Provenance::Human, ReviewDecision::Rejected,
                          tr("Dismiss %1 at frames %2-%3").arg(mistakeTypeText(item.mistake.type)).arg(item.mistake.start).arg(item.mistake.end - 1));
}

std::optional<FrameLabels> WorkbenchSession::groundTruthOf(const QString &stream, int frames) const
{
    const StreamRef ref = m_dataset.find(stream);
    if (!ref.isValid() || m_dataset.stream(ref).labels.isEmpty())
        return std::nullopt;
    auto labels = m_dataset.loadLabels(ref);
    if (!labels || int(labels->size()) != frames)
        return std::nullopt;
    return std::move(*labels);
}

QString WorkbenchSession::AcceptAllPlan::summary() const
{
    QStringList lines, skipped;
    for (const Stream &s : streams) {
        if (s.skipped) {
            skipped << s.stream;
            continue;
        }
        const int n = int(std::count_if(s.suggestions.begin(), s.suggestions.end(), [](const Suggestion &x) { return x.accepted; }));
        lines << (s.editBefore ? tr("%1: %2 of %3 kept, Edit of the prediction %4 -> %5")
                                     .arg(s.stream).arg(n).arg(s.suggestions.size()).arg(*s.editBefore, 0, 'f', 2).arg(*s.editAfter, 0, 'f', 2)
                               : tr("%1: %2 of %3 kept (no ground truth: Edit unknown)").arg(s.stream).arg(n).arg(s.suggestions.size()));
    }
    if (!skipped.isEmpty())
        lines << tr("edit-safe needs ground truth; skipped: %1").arg(skipped.join(QStringLiteral(", ")));
    return lines.join(QLatin1Char('\n'));
}

WorkbenchSession::AcceptAllPlan WorkbenchSession::planAcceptAll(AcceptRule rule) const
{
    AcceptAllPlan plan;
    plan.rule = rule;
    for (const ReviewItem &item : m_review.items()) { // the pending suggestions, per stream in queue order
        if (item.decision != ReviewDecision::Pending || item.suggested < 0 || item.kind != ReviewKind::Segment)
            continue;
        auto s = std::find_if(plan.streams.begin(), plan.streams.end(), [&](const AcceptAllPlan::Stream &p) { return p.stream == item.stream; });
        if (s == plan.streams.end())
            s = plan.streams.insert(plan.streams.end(), AcceptAllPlan::Stream{item.stream, {}, {}, {}, {}, false});
        s->keys << item.key();
        s->suggestions.push_back({item.segment, item.suggested, false});
    }
    for (AcceptAllPlan::Stream &s : plan.streams) {
        const StreamOverlay &o = m_overlays[s.stream];
        const std::optional<FrameLabels> truth = groundTruthOf(s.stream, o.frameCount());
        plan.total += int(s.suggestions.size());
        if (rule == AcceptRule::EditSafe && !truth) {
            s.skipped = true;
            continue;
        }
        const AcceptanceResult result = applyAcceptanceRule(rule, o.prediction, s.suggestions, o.sets ? &*o.sets : nullptr,
                                                            truth ? &*truth : nullptr, m_dataset.vocabulary.backgroundMask());
        s.editBefore = result.editBefore;
        s.editAfter = result.editAfter;
        plan.kept += int(std::count_if(s.suggestions.begin(), s.suggestions.end(), [](const Suggestion &x) { return x.accepted; }));
    }
    return plan;
}

Expected<int> WorkbenchSession::applyAcceptAll(const AcceptAllPlan &plan)
{
    // First every stream's new document, then the steps: a suggestion that no longer fits (its
    // item gone, the annotation changed under it) stops the whole request before anything changed.
    struct Step {
        AnnotationEditor *editor;
        AnnotationDocument doc;
        QStringList keys;
        std::vector<int> labels;
    };
    std::vector<Step> steps;
    for (const AcceptAllPlan::Stream &s : plan.streams) {
        if (s.skipped)
            continue;
        Step step{nullptr, {}, {}, {}};
        for (std::size_t k = 0; k < s.suggestions.size(); ++k) {
            if (!s.suggestions[k].accepted)
                continue;
            if (m_review.indexOf(s.keys[int(k)]) < 0)
                return makeError(tr("The review queue changed (%1 is gone): nothing was written; plan Accept All again").arg(s.keys[int(k)]));
            if (!step.editor) {
                Expected<AnnotationEditor *> e = editor(s.stream);
                if (!e)
                    return makeError(tr("Nothing was written: %1").arg(e.error()));
                step.editor = *e;
                step.doc = (*e)->document();
            }
            const Segment &segment = s.suggestions[k].segment;
            const EditStamp stamp{Provenance::Vlm, step.editor->author(), QDateTime::currentDateTimeUtc()};
            auto next = assignRange(step.doc, segment.start, segment.end, s.suggestions[k].suggested, stamp);
            if (!next)
                return makeError(tr("Nothing was written: %1 frames %2-%3: %4").arg(s.stream).arg(segment.start).arg(segment.end - 1).arg(next.error()));
            step.doc = std::move(*next);
            step.keys << s.keys[int(k)];
            step.labels.push_back(s.suggestions[k].suggested);
        }
        if (step.editor)
            steps.push_back(std::move(step));
    }
    int written = 0;
    std::vector<AnnotationEditor *> pushed;
    for (Step &step : steps) {
        const QStringList keys = step.keys;
        const std::vector<int> labels = step.labels;
        auto ok = step.editor->pushStep(step.doc, tr("Accept %n VLM suggestion(s) (%1)", nullptr, int(keys.size())).arg(acceptRuleName(plan.rule)),
                                        [this, keys, labels](bool done) {
                                            for (int k = 0; k < keys.size(); ++k)
                                                setDecision(keys[k], done ? ReviewDecision::Accepted : ReviewDecision::Pending, labels[std::size_t(k)]);
                                        });
        if (!ok) { // take back the streams written so far: all or nothing
            for (auto it = pushed.rbegin(); it != pushed.rend(); ++it)
                (*it)->undoStack()->undo(); // the step stays only as Redo
            return makeError(tr("Nothing was written: %1").arg(ok.error()));
        }
        pushed.push_back(step.editor);
        written += int(keys.size());
    }
    return written;
}

} // namespace xtas
