#pragma once
// WorkbenchSession: the state of one workbench session, without widgets. It owns the one open
// dataset, the annotation workspace and the undo group of its editors, what the models and the
// VLM said about its streams (prediction overlays with their suggestions, detected mistakes),
// the review queue and the reviewer's decisions, the active model bundle, and the jobs started
// for the dataset. The window observes it (signals) and calls it; no widget keeps a copy.
//
// Every request either succeeds whole or changes nothing: a review decision is written into the
// ground truth as one undo step, Accept All writes all its streams or none, and undoing a step
// takes its decision back (decisionChanged says which, so the view can follow it).

#include "annotation/annotationworkspace.h"
#include "data/dataset.h"
#include "intent/mistake.h"
#include "review/reviewqueue.h"
#include "review/streamoverlay.h"
#include "vlm/acceptance.h"

#include <QHash>
#include <QObject>

#include <functional>
#include <optional>
#include <vector>

class QUndoGroup;

namespace xtas {

class Job;
class JobQueue;

class WorkbenchSession : public QObject {
    Q_OBJECT
public:
    explicit WorkbenchSession(RecoveryStore recovery = RecoveryStore(), QObject *parent = nullptr);
    ~WorkbenchSession() override;

    // ---- The dataset
    // Opens `folder` (the caller asked about unsaved changes and running jobs): the old dataset's
    // editors, overlays, suggestions, decisions and mistakes go, its jobs are cancelled, the
    // model bundle is chosen again, and the dataset's saved predictions are loaded.
    Expected<void> openDataset(const QString &folder, const QString &preferredBundle = QString());
    void openDataset(Dataset dataset, const QString &preferredBundle = QString()); // one opened already
    // The manifest re-read (new feature files); every open editor stays.
    Expected<void> reloadDatasetFiles();
    const Dataset &dataset() const { return m_dataset; }
    bool hasDataset() const { return !m_dataset.root.isEmpty(); }
    // Counts the datasets opened; a job's result for an older one is dropped.
    quint64 generation() const { return m_generation; }

    // ---- Annotation
    AnnotationWorkspace *workspace() const { return m_workspace; }
    QUndoGroup *undoGroup() const { return m_undoGroup; }
    // How an editor is opened for the first time (the window asks about autosaves and broken
    // label files there); default: the workspace's editor.
    using EditorOpener = std::function<Expected<AnnotationEditor *>(const QString &stream)>;
    void setEditorOpener(EditorOpener opener) { m_opener = std::move(opener); }
    // The editor of `stream`, opened on first use and added to the undo group.
    Expected<AnnotationEditor *> editor(const QString &stream);
    // Saving writes the review decisions of the saved streams too, so the two agree on disk.
    Expected<void> save(const QString &stream);
    QStringList saveAll(); // the errors; the others are saved
    // Pending decisions go with the annotations the caller saved another way.
    void writeReviewDecisions(const QStringList &savedStreams);

    // ---- What the models said
    const QHash<QString, StreamOverlay> &overlays() const { return m_overlays; }
    const StreamOverlay *overlay(const QString &stream) const;
    // The one merge: each overlay replaces its stream's and takes the VLM suggestions that still
    // describe its segments. `keep`: also written to <dataset>/workbench/predictions, reloaded on
    // the next open.
    void setOverlays(std::vector<StreamOverlay> overlays, bool keep = false);
    // A prediction folder of `xtas predict`: the overlays of the streams it has; the problems of
    // the others in `problems`. The number loaded.
    int loadPredictions(const QString &folder, QStringList *problems);
    // suggestions.json of `xtas vlm` (replaces all), or one stream's answers from the VLM.
    Expected<void> loadSuggestions(const QString &file);
    void setSuggestions(const QString &stream, std::vector<VlmSuggestionView> suggestions);
    const QHash<QString, std::vector<Mistake>> &mistakes() const { return m_mistakes; }
    // Detected or loaded mistakes of these streams (stream frames) replace theirs.
    void setMistakes(const QHash<QString, std::vector<Mistake>> &byStream);
    static QString keptPredictionsFolder(const QString &datasetRoot);
    static QString mistakeTypeText(const QString &type); // "skipped step", translated

    // ---- The model bundle used for inference
    QString bundle() const { return m_bundle; }
    bool bundleIsCalibrated() const { return m_bundleCalibrated; }
    Expected<void> setBundle(const QString &folder);

    // ---- Review
    const ReviewQueue &review() const { return m_review; }
    // The streams the queue covers (the current stream, or its split); rebuilt whenever the
    // overlays, suggestions or mistakes change.
    void setReviewScope(const QStringList &streams);
    QStringList reviewScope() const { return m_scope; }
    QString reviewPath() const;
    // Each one undo step on the item's stream; false (and nothing changed) with the reason.
    Expected<void> accept(int index);
    Expected<void> reject(int index);
    Expected<void> relabel(int index, int label);
    Expected<void> confirmMistake(int index, std::optional<std::pair<int, int>> span = std::nullopt);
    Expected<void> dismissMistake(int index);

    // Accept All, in two steps: the plan (what the rule keeps, per stream, with the Edit change
    // where there is ground truth), then, once the user agreed, all of it or nothing.
    struct AcceptAllPlan {
        struct Stream {
            QString stream;
            QStringList keys;                    // review items, in queue order
            std::vector<Suggestion> suggestions; // accepted: kept by the rule
            std::optional<double> editBefore, editAfter;
            bool skipped = false;                // edit-safe without ground truth
        };
        AcceptRule rule = AcceptRule::None;
        std::vector<Stream> streams;
        int kept = 0, total = 0;
        QString summary() const; // one line per stream
    };
    AcceptAllPlan planAcceptAll(AcceptRule rule) const;
    // The number written; an error (and nothing written) when any kept suggestion cannot be.
    Expected<int> applyAcceptAll(const AcceptAllPlan &plan);

    // ---- Jobs
    JobQueue *jobs() const { return m_jobs; }

Q_SIGNALS:
    void overlaysChanged(const QStringList &streams); // predictions, suggestions or mistakes of these streams
    void bundleChanged();
    void reviewRebuilt();                         // a new queue (items may have moved)
    void decisionChanged(const QString &key);     // one item's decision (a step, its undo, its redo)
    void problem(const QString &message);         // for the status bar

private:
    Expected<void> pushReviewStep(int index, std::optional<int> label, Provenance source, ReviewDecision decision, const QString &text);
    Expected<void> checkIndex(int index) const;
    void setDecision(const QString &key, ReviewDecision decision, int label);
    void rebuildReview();
    void chooseBundle(const QString &preferred);
    std::optional<FrameLabels> groundTruthOf(const QString &stream, int frames) const;
    std::vector<StreamOverlay> collectPredictions(const QString &folder, QStringList *problems) const;

    Dataset m_dataset;
    quint64 m_generation = 0;
    AnnotationWorkspace *m_workspace;
    QUndoGroup *m_undoGroup;
    EditorOpener m_opener;
    QHash<QString, StreamOverlay> m_overlays;
    QHash<QString, std::vector<VlmSuggestionView>> m_suggestions;
    QHash<QString, std::vector<Mistake>> m_mistakes;
    QString m_bundle;
    bool m_bundleCalibrated = false;
    QStringList m_scope;
    ReviewQueue m_review;
    ReviewQueue::DecisionChanges m_unsavedDecisions;
    JobQueue *m_jobs;
};

} // namespace xtas
