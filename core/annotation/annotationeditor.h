#pragma once
// AnnotationEditor: the editing session of one stream's ground-truth track. Owns the track model
// and an undo stack; every edit is one QUndoCommand holding the document before and after, so
// undo/redo restore it exactly and the tiling invariant holds after every step. Saving writes the
// annotation document atomically and marks the stack clean.

#include "annotation/segmentedits.h"
#include "annotation/segmenttrackmodel.h"

#include <QObject>
#include <QUndoStack>

#include <functional>
#include <optional>

namespace xtas {

class AnnotationEditor : public QObject {
    Q_OBJECT
public:
    // `savePath`: the annotation document file (annotations/<stream>.json).
    AnnotationEditor(const Vocabulary &vocabulary, const AnnotationDocument &doc, QString savePath, QObject *parent = nullptr);

    const AnnotationDocument &document() const { return m_model->document(); }
    SegmentTrackModel *model() const { return m_model; }
    QUndoStack *undoStack() const { return m_undo; }
    const Vocabulary &vocabulary() const { return m_model->vocabulary(); }
    QString stream() const { return document().stream; }
    QString savePath() const { return m_savePath; }
    bool isModified() const { return !m_undo->isClean(); }

    void setAuthor(const QString &author) { m_author = author; }
    QString author() const { return m_author; }
    // Counts document changes (edits, undo, redo), so views can tell a cached result is stale.
    quint64 revision() const { return m_revision; }

    // Each is one undo step; on error nothing changes and the error says why.
    Expected<void> relabel(int index, int label);
    Expected<void> moveBoundary(int boundary, int frame);
    Expected<void> split(int frame);
    Expected<void> merge(int index, bool withNext);
    Expected<void> remove(int index);
    // Frames [start, end) to `label` with provenance `source` (a VLM suggestion taken over).
    Expected<void> assign(int start, int end, int label, Provenance source, const QString &what);

    // Something that belongs to an undo step besides the document (a review decision): called
    // with true when the step is done or redone, false when it is undone.
    using SideEffect = std::function<void(bool done)>;
    // `next` (or, with no document, the current one unchanged) as one undo step with `effect`;
    // unlike the edits above it is pushed even when the document does not change.
    Expected<void> pushStep(std::optional<AnnotationDocument> next, const QString &text, SideEffect effect);
    // Replaces the whole document (an import or a recovered autosave), as one undo step.
    Expected<void> replace(const AnnotationDocument &doc, const QString &what);
    // Marks the annotation done, approved or back in progress, by `author` (empty: author()) now,
    // as one undo step; nothing when it is in that state already. Any later step that changes the
    // segments or the mistakes puts a done or approved document back in progress (in that same
    // step, so undoing it brings the approval back): an approval is of the labels it saw.
    Expected<void> setState(AnnotationState state, const QString &author = QString());

    Expected<void> save();
    Expected<void> exportGroundTruth(const QString &path) const;
    Expected<void> importGroundTruth(const QString &path);

    // Applied by the undo commands; not for direct use.
    void applyDocument(const AnnotationDocument &doc);

Q_SIGNALS:
    void documentChanged();
    void modifiedChanged(bool modified);

private:
    Expected<void> push(Expected<AnnotationDocument> next, const QString &text);
    EditStamp stamp() const;
    Expected<void> checkLabel(int label) const;

    SegmentTrackModel *m_model;
    QUndoStack *m_undo;
    QString m_savePath;
    QString m_author;
    quint64 m_revision = 0;
};

} // namespace xtas
