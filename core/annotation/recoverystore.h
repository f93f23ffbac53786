#pragma once
// RecoveryStore: autosaved copies of annotation documents with unsaved changes, kept outside the
// dataset (the user's application data folder, one sub-folder per dataset) so a crash loses at
// most one autosave interval and the dataset itself is never touched until the user saves.

#include "common/expected.h"
#include "data/annotationdocument.h"

#include <QDateTime>
#include <QString>

#include <optional>

namespace xtas {

struct RecoveredDocument {
    AnnotationDocument document;
    QDateTime written; // UTC
    QString path;
};

class RecoveryStore {
public:
    // `dir` empty: <AppLocalDataLocation>/recovery.
    explicit RecoveryStore(QString dir = {});
    static QString defaultDir();
    QString dir() const { return m_dir; }

    QString pathFor(const QString &datasetRoot, const QString &stream) const;
    Expected<void> write(const QString &datasetRoot, const AnnotationDocument &doc, const Vocabulary &vocabulary) const;
    // Nothing when there is no recovery file; an error naming the file when it cannot be read.
    Expected<std::optional<RecoveredDocument>> read(const QString &datasetRoot, const QString &stream, const Vocabulary &vocabulary) const;
    void remove(const QString &datasetRoot, const QString &stream) const;

private:
    QString m_dir;
};

} // namespace xtas
