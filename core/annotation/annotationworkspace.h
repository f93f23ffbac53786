#pragma once
// AnnotationWorkspace: the open annotation editors of a dataset, one per stream, created on first
// use from the stream's annotation document (annotations/<stream>.json), else its groundTruth
// file, else an empty track. Unsaved work survives switching streams (each editor keeps its undo
// stack) and crashes (autosave() writes recovery files; a later session finds them with
// recovery()). The owner asks the user; this class never shows anything.

#include "annotation/annotationeditor.h"
#include "annotation/recoverystore.h"
#include "data/dataset.h"

#include <QObject>
#include <QSet>

#include <map>

namespace xtas {

class AnnotationWorkspace : public QObject {
    Q_OBJECT
public:
    explicit AnnotationWorkspace(RecoveryStore store = RecoveryStore(), QObject *parent = nullptr);
    ~AnnotationWorkspace() override;

    // Drops every editor (ask about unsaved changes first) and starts on `dataset`.
    void setDataset(const Dataset &dataset);
    const Dataset &dataset() const { return m_dataset; }
    // The same dataset re-read (e.g. new feature files): keeps every editor.
    void replaceDataset(const Dataset &dataset) { m_dataset = dataset; }
    const RecoveryStore &recoveryStore() const { return m_store; }

    // The editor of `stream`, opened on first use. Errors: no such stream, an annotation document
    // or label file that cannot be read (never replaced by an empty track: nothing is lost).
    Expected<AnnotationEditor *> editor(const QString &stream);
    AnnotationEditor *openEditor(const QString &stream) const; // null when not open
    QStringList modifiedStreams() const;
    bool hasUnsavedChanges() const { return !modifiedStreams().isEmpty(); }

    // A stream whose label file cannot be used (unknown labels, a wrong length) is not a dead end:
    // the readable part of that file as a document (known labels kept, the others unlabelled,
    // cut or padded with unlabelled frames to the declared frame count) ...
    Expected<AnnotationDocument> readableLabels(const QString &stream) const;
    // ... or any document (a prediction, an empty track) starts its editor: one undo step from an
    // unlabelled track, so it is unsaved work and the label file is never touched.
    Expected<AnnotationEditor *> startEditor(const QString &stream, const AnnotationDocument &doc, const QString &what);

    Expected<void> save(const QString &stream);
    // Saves every modified stream; the errors of those that failed (the others are saved).
    QStringList saveAll();
    // A recovery file of `stream` that differs from what the editor holds now.
    Expected<std::optional<RecoveredDocument>> recovery(const QString &stream);
    void discardRecovery(const QString &stream);
    // Recovery files for modified editors; removes those this session wrote for editors that are
    // clean again (a file from an earlier session stays until the user decides). The errors.
    QStringList autosave();
    // After the user chose to discard: forget every recovery file of the open editors.
    void discardAllRecovery();
    void setAuthor(const QString &author);
    // The author when nobody is named: the login name ($USER, else $USERNAME), maybe empty.
    static QString loginName();

Q_SIGNALS:
    void modifiedChanged(const QString &stream, bool modified);
    void documentChanged(const QString &stream);

private:
    AnnotationEditor *adopt(const QString &stream, const AnnotationDocument &doc);

    RecoveryStore m_store;
    Dataset m_dataset;
    std::map<QString, AnnotationEditor *> m_editors;
    QSet<QString> m_written; // streams whose recovery file this session wrote
    QString m_author;
};

} // namespace xtas
