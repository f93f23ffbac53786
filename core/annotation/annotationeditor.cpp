#include "annotation/annotationeditor.h"

#include <QUndoCommand>

namespace xtas {

namespace {

class DocumentCommand : public QUndoCommand {
public:
    DocumentCommand(AnnotationEditor *editor, AnnotationDocument before, AnnotationDocument after, const QString &text,
                    AnnotationEditor::SideEffect effect = {})
        : QUndoCommand(text), m_editor(editor), m_before(std::move(before)), m_after(std::move(after)), m_effect(std::move(effect))
    {
    }
    void redo() override
    {
        m_editor->applyDocument(m_after);
        if (m_effect)
            m_effect(true);
    }
    void undo() override
    {
        m_editor->applyDocument(m_before);
        if (m_effect)
            m_effect(false);
    }

private:
    AnnotationEditor *m_editor;
    AnnotationDocument m_before;
    AnnotationDocument m_after;
    AnnotationEditor::SideEffect m_effect;
};

// A step that changes what was marked done or approved (and does not set a state of its own, as a
// recovered autosave does) puts the document back in progress.
void resetStaleState(const AnnotationDocument &before, AnnotationDocument &after)
{
    if (after.state != AnnotationState::InProgress && !before.sameContent(after) && before.sameState(after)) {
        after.state = AnnotationState::InProgress;
        after.stateAuthor.clear();
        after.stateTime = QDateTime();
    }
}

// A document that says nothing of its state (an import from a label file or another tool) takes
// over the current one; one that does (a recovered autosave) keeps its own.
AnnotationDocument withStateOf(const AnnotationDocument &current, AnnotationDocument doc)
{
    if (doc.state == AnnotationState::InProgress && doc.stateAuthor.isEmpty() && !doc.stateTime.isValid()) {
        doc.state = current.state;
        doc.stateAuthor = current.stateAuthor;
        doc.stateTime = current.stateTime;
    }
    return doc;
}

} // namespace

AnnotationEditor::AnnotationEditor(const Vocabulary &vocabulary, const AnnotationDocument &doc, QString savePath, QObject *parent)
    : QObject(parent), m_model(new SegmentTrackModel(vocabulary, this)), m_undo(new QUndoStack(this)), m_savePath(std::move(savePath))
{
    m_model->setDocument(doc);
    connect(m_undo, &QUndoStack::cleanChanged, this, [this](bool clean) { Q_EMIT modifiedChanged(!clean); });
}

EditStamp AnnotationEditor::stamp() const
{
    return {Provenance::Human, m_author, QDateTime::currentDateTimeUtc()};
}

void AnnotationEditor::applyDocument(const AnnotationDocument &doc)
{
    m_model->setDocument(doc);
    ++m_revision;
    Q_EMIT documentChanged();
}

Expected<void> AnnotationEditor::push(Expected<AnnotationDocument> next, const QString &text)
{
    if (!next)
        return makeError(next.error());
    if (next->sameLabels(document()) && next->sameState(document()))
        return {}; // a gesture that changed nothing is not an undo step
    resetStaleState(document(), *next);
    m_undo->push(new DocumentCommand(this, document(), std::move(*next), text));
    return {};
}

Expected<void> AnnotationEditor::relabel(int index, int label)
{
    if (auto ok = checkLabel(label); !ok)
        return ok;
    return push(relabelSegment(document(), index, label, stamp()),
                tr("Relabel segment %1 as %2").arg(index + 1).arg(m_model->labelText(label)));
}

Expected<void> AnnotationEditor::moveBoundary(int boundary, int frame)
{
    return push(xtas::moveBoundary(document(), boundary, frame, stamp()), tr("Move boundary to frame %1").arg(frame));
}

Expected<void> AnnotationEditor::split(int frame)
{
    return push(splitAt(document(), frame, stamp()), tr("Split at frame %1").arg(frame));
}

Expected<void> AnnotationEditor::merge(int index, bool withNext)
{
    return push(mergeSegment(document(), index, withNext, stamp()),
                withNext ? tr("Merge segment %1 with the next").arg(index + 1) : tr("Merge segment %1 with the previous").arg(index + 1));
}

Expected<void> AnnotationEditor::remove(int index)
{
    return push(deleteSegment(document(), index, stamp()), tr("Delete segment %1").arg(index + 1));
}

Expected<void> AnnotationEditor::checkLabel(int label) const
{
    // A label outside the vocabulary would be saved as an empty name: refused here.
    if (label != kUnlabelled && (label < 0 || label >= vocabulary().size()))
        return makeError(tr("%1: there is no class %2 (the vocabulary has %3)").arg(stream()).arg(label).arg(vocabulary().size()));
    return {};
}

Expected<void> AnnotationEditor::assign(int start, int end, int label, Provenance source, const QString &what)
{
    if (auto ok = checkLabel(label); !ok)
        return ok;
    EditStamp s = stamp();
    s.source = source;
    return push(assignRange(document(), start, end, label, s), what);
}

Expected<void> AnnotationEditor::pushStep(std::optional<AnnotationDocument> next, const QString &text, SideEffect effect)
{
    AnnotationDocument after = next ? std::move(*next) : document();
    if (const QString bad = after.checkConsistency(); !bad.isEmpty() || after.frameCount != document().frameCount)
        return makeError(tr("%1: the segments do not tile the stream: %2").arg(text, bad));
    resetStaleState(document(), after);
    m_undo->push(new DocumentCommand(this, document(), std::move(after), text, std::move(effect)));
    return {};
}

Expected<void> AnnotationEditor::setState(AnnotationState state, const QString &author)
{
    if (state == document().state)
        return {};
    AnnotationDocument next = document();
    next.state = state;
    next.stateAuthor = author.isEmpty() ? m_author : author;
    next.stateTime = QDateTime::currentDateTimeUtc();
    QString text;
    switch (state) {
    case AnnotationState::InProgress: text = tr("Mark %1 in progress").arg(stream()); break;
    case AnnotationState::Done: text = tr("Mark %1 done").arg(stream()); break;
    case AnnotationState::Approved: text = tr("Approve %1").arg(stream()); break;
    }
    m_undo->push(new DocumentCommand(this, document(), std::move(next), text));
    return {};
}

Expected<void> AnnotationEditor::replace(const AnnotationDocument &doc, const QString &what)
{
    if (doc.stream != document().stream || doc.frameCount != document().frameCount)
        return makeError(tr("%1 is for stream %2 with %3 frames, not %4 with %5 frames")
                             .arg(what, doc.stream).arg(doc.frameCount).arg(document().stream).arg(document().frameCount));
    if (const QString bad = doc.checkConsistency(); !bad.isEmpty())
        return makeError(tr("%1: the segments do not tile the stream: %2").arg(what, bad));
    return push(withStateOf(document(), doc), what);
}

Expected<void> AnnotationEditor::save()
{
    if (auto ok = document().save(m_savePath, vocabulary()); !ok)
        return ok;
    m_undo->setClean();
    return {};
}

Expected<void> AnnotationEditor::exportGroundTruth(const QString &path) const
{
    return document().exportGroundTruth(path, vocabulary());
}

Expected<void> AnnotationEditor::importGroundTruth(const QString &path)
{
    Expected<AnnotationDocument> doc = AnnotationDocument::importGroundTruth(path, stream(), vocabulary(), m_author);
    if (!doc)
        return makeError(doc.error());
    if (doc->frameCount != document().frameCount)
        return makeError(tr("%1: %2 frames, but stream %3 has %4").arg(path).arg(doc->frameCount).arg(stream()).arg(document().frameCount));
    doc->mistakes = document().mistakes; // confirmed in review: a label file has none to replace them with
    return push(withStateOf(document(), std::move(*doc)), tr("Import %1").arg(path));
}

} // namespace xtas
