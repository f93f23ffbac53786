#include "annotation/annotationworkspace.h"

#include "common/textio.h"
#include "data/labelfile.h"

#include <QFileInfo>

namespace xtas {

AnnotationWorkspace::AnnotationWorkspace(RecoveryStore store, QObject *parent) : QObject(parent), m_store(std::move(store))
{
    m_author = loginName();
}

QString AnnotationWorkspace::loginName() { return qEnvironmentVariable("USER", qEnvironmentVariable("USERNAME")); }

AnnotationWorkspace::~AnnotationWorkspace() = default;

void AnnotationWorkspace::setDataset(const Dataset &dataset)
{
    for (auto &[name, editor] : m_editors)
        delete editor;
    m_editors.clear();
    m_written.clear();
    m_dataset = dataset;
}

void AnnotationWorkspace::setAuthor(const QString &author)
{
    m_author = author;
    for (auto &[name, editor] : m_editors)
        editor->setAuthor(author);
}

AnnotationEditor *AnnotationWorkspace::openEditor(const QString &stream) const
{
    const auto it = m_editors.find(stream);
    return it == m_editors.end() ? nullptr : it->second;
}

Expected<AnnotationEditor *> AnnotationWorkspace::editor(const QString &stream)
{
    if (AnnotationEditor *open = openEditor(stream))
        return open;
    const StreamRef ref = m_dataset.find(stream);
    if (!ref.isValid())
        return makeError(tr("%1: no stream named %2").arg(m_dataset.root, stream));
    const StreamInfo &info = m_dataset.stream(ref);
    const QString path = m_dataset.annotationPath(ref);
    AnnotationDocument doc;
    if (QFileInfo::exists(path)) {
        Expected<AnnotationDocument> loaded = AnnotationDocument::load(path, m_dataset.vocabulary);
        if (!loaded)
            return makeError(loaded.error());
        doc = std::move(*loaded);
    } else if (!info.labels.isEmpty()) {
        Expected<FrameLabels> labels = m_dataset.loadLabels(ref);
        if (!labels)
            return makeError(labels.error());
        doc = AnnotationDocument::fromLabels(stream, *labels, Provenance::Import, QString(), QFileInfo(m_dataset.absolutePath(info.labels)).lastModified().toUTC());
    } else if (info.frames > 0) {
        doc = AnnotationDocument::empty(stream, info.frames);
    } else {
        return makeError(tr("%1: stream %2 has neither labels nor a declared frame count to annotate").arg(m_dataset.root, stream));
    }
    if (info.frames >= 0 && doc.frameCount != info.frames)
        return makeError(tr("%1: %2 frames, but the dataset declares %3 for stream %4")
                             .arg(QFileInfo::exists(path) ? path : m_dataset.absolutePath(info.labels)).arg(doc.frameCount).arg(info.frames).arg(stream));
    return adopt(stream, doc);
}

AnnotationEditor *AnnotationWorkspace::adopt(const QString &stream, const AnnotationDocument &doc)
{
    const QString path = m_dataset.annotationPath(m_dataset.find(stream));
    auto *e = new AnnotationEditor(m_dataset.vocabulary, doc, path, this);
    e->setAuthor(m_author);
    connect(e, &AnnotationEditor::modifiedChanged, this, [this, stream](bool modified) {
        // Back to the saved state (undo): this session's autosave now holds an undone edit, which
        // a restart would offer back. It goes at once, not at the next autosave tick.
        if (!modified && m_written.contains(stream)) {
            m_store.remove(m_dataset.root, stream);
            m_written.remove(stream);
        }
        Q_EMIT modifiedChanged(stream, modified);
    });
    connect(e, &AnnotationEditor::documentChanged, this, [this, stream] { Q_EMIT documentChanged(stream); });
    m_editors[stream] = e;
    return e;
}

Expected<AnnotationDocument> AnnotationWorkspace::readableLabels(const QString &stream) const
{
    const StreamRef ref = m_dataset.find(stream);
    if (!ref.isValid())
        return makeError(tr("%1: no stream named %2").arg(m_dataset.root, stream));
    const StreamInfo &info = m_dataset.stream(ref);
    if (info.labels.isEmpty())
        return makeError(tr("%1: stream %2 has no label file").arg(m_dataset.root, stream));
    const QString path = m_dataset.absolutePath(info.labels);
    auto bytes = readWholeFile(path);
    if (!bytes)
        return makeError(bytes.error());
    FrameLabels labels = parseLabelText(*bytes, m_dataset.vocabulary).labels; // unknown labels are -1: unlabelled
    if (info.frames >= 0)
        labels.resize(std::size_t(info.frames), kUnlabelled);
    if (labels.empty())
        return makeError(tr("%1: no frames to start from").arg(path));
    AnnotationDocument doc = AnnotationDocument::fromLabels(stream, labels, Provenance::Import, QString(), QFileInfo(path).lastModified().toUTC());
    for (AnnotatedSegment &s : doc.segments)
        if (s.label == kUnlabelled)
            s = AnnotatedSegment{s.start, s.end, kUnlabelled, Provenance::Human, QString(), QDateTime()};
    return doc;
}

Expected<AnnotationEditor *> AnnotationWorkspace::startEditor(const QString &stream, const AnnotationDocument &doc, const QString &what)
{
    if (openEditor(stream))
        return makeError(tr("%1: the annotation of %2 is open already").arg(m_dataset.root, stream));
    if (!m_dataset.find(stream).isValid())
        return makeError(tr("%1: no stream named %2").arg(m_dataset.root, stream));
    AnnotationEditor *e = adopt(stream, AnnotationDocument::empty(stream, doc.frameCount));
    if (auto replaced = e->replace(doc, what); !replaced) {
        m_editors.erase(stream); // no half-opened editor left behind
        delete e;
        return makeError(replaced.error());
    }
    return e;
}

QStringList AnnotationWorkspace::modifiedStreams() const
{
    QStringList out;
    for (const auto &[name, editor] : m_editors)
        if (editor->isModified())
            out << name;
    return out;
}

Expected<void> AnnotationWorkspace::save(const QString &stream)
{
    AnnotationEditor *e = openEditor(stream);
    if (!e)
        return {};
    if (auto ok = e->save(); !ok)
        return ok;
    m_store.remove(m_dataset.root, stream);
    m_written.remove(stream);
    return {};
}

QStringList AnnotationWorkspace::saveAll()
{
    QStringList errors;
    for (const QString &stream : modifiedStreams())
        if (auto ok = save(stream); !ok)
            errors << ok.error();
    return errors;
}

Expected<std::optional<RecoveredDocument>> AnnotationWorkspace::recovery(const QString &stream)
{
    Expected<std::optional<RecoveredDocument>> found = m_store.read(m_dataset.root, stream, m_dataset.vocabulary);
    if (!found || !found->has_value())
        return found;
    // Nothing to recover only when the autosave holds no other labels, mistakes or review state (a
    // stream marked done and never saved is work too).
    const AnnotationDocument &autosaved = (*found)->document;
    if (AnnotationEditor *e = openEditor(stream); e && autosaved.sameContent(e->document()) && autosaved.sameState(e->document())) {
        m_store.remove(m_dataset.root, stream); // nothing to recover: it is what we have
        return std::optional<RecoveredDocument>();
    }
    return found;
}

void AnnotationWorkspace::discardRecovery(const QString &stream)
{
    m_store.remove(m_dataset.root, stream);
    m_written.remove(stream);
}

QStringList AnnotationWorkspace::autosave()
{
    QStringList errors;
    for (const auto &[name, editor] : m_editors) {
        if (!editor->isModified()) {
            if (m_written.contains(name))
                m_store.remove(m_dataset.root, name);
            m_written.remove(name);
            continue;
        }
        if (auto ok = m_store.write(m_dataset.root, editor->document(), m_dataset.vocabulary); !ok)
            errors << ok.error();
        else
            m_written.insert(name);
    }
    return errors;
}

void AnnotationWorkspace::discardAllRecovery()
{
    for (const auto &[name, editor] : m_editors)
        if (editor->isModified() || m_written.contains(name))
            m_store.remove(m_dataset.root, name);
    m_written.clear();
}

} // namespace xtas
