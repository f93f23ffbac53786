#include "annotation/recoverystore.h"

#include "common/atomicfile.h"
#include "common/textio.h"

#include <QCryptographicHash>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QStandardPaths>

namespace xtas {

RecoveryStore::RecoveryStore(QString dir) : m_dir(dir.isEmpty() ? defaultDir() : std::move(dir)) {}

QString RecoveryStore::defaultDir()
{
    return QDir(QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation)).filePath(QStringLiteral("recovery"));
}

QString RecoveryStore::pathFor(const QString &datasetRoot, const QString &stream) const
{
    // One folder per dataset, named by a hash of its absolute path (readable name first).
    const QString root = QDir::cleanPath(QFileInfo(datasetRoot).absoluteFilePath());
    const QByteArray hash = QCryptographicHash::hash(root.toUtf8(), QCryptographicHash::Sha1).toHex().left(12);
    const QString folder = QStringLiteral("%1-%2").arg(QFileInfo(root).fileName(), QString::fromLatin1(hash));
    return QDir(m_dir).filePath(folder + QLatin1Char('/') + stream + QStringLiteral(".json"));
}

Expected<void> RecoveryStore::write(const QString &datasetRoot, const AnnotationDocument &doc, const Vocabulary &vocabulary) const
{
    const QJsonObject annotation = QJsonDocument::fromJson(doc.toJson(vocabulary)).object();
    const QJsonObject root{{QStringLiteral("schema"), QStringLiteral("xtas-recovery")},
                           {QStringLiteral("dataset"), QDir::cleanPath(QFileInfo(datasetRoot).absoluteFilePath())},
                           {QStringLiteral("written"), QDateTime::currentDateTimeUtc().toString(Qt::ISODateWithMs)},
                           {QStringLiteral("annotation"), annotation}};
    return writeFileAtomically(pathFor(datasetRoot, doc.stream), QJsonDocument(root).toJson(QJsonDocument::Compact));
}

Expected<std::optional<RecoveredDocument>> RecoveryStore::read(const QString &datasetRoot, const QString &stream,
                                                               const Vocabulary &vocabulary) const
{
    const QString path = pathFor(datasetRoot, stream);
    if (!QFileInfo::exists(path))
        return std::optional<RecoveredDocument>();
    Expected<QByteArray> bytes = readWholeFile(path);
    if (!bytes)
        return makeError(bytes.error());
    const QJsonObject root = QJsonDocument::fromJson(*bytes).object();
    if (root.value(QStringLiteral("schema")).toString() != QLatin1String("xtas-recovery"))
        return makeError(QStringLiteral("%1: not an XTAS recovery file").arg(path));
    Expected<AnnotationDocument> doc = AnnotationDocument::fromJson(
        QJsonDocument(root.value(QStringLiteral("annotation")).toObject()).toJson(), path, vocabulary);
    if (!doc)
        return makeError(doc.error());
    if (doc->stream != stream)
        return makeError(QStringLiteral("%1: holds stream %2, not %3").arg(path, doc->stream, stream));
    RecoveredDocument out{std::move(*doc), QDateTime::fromString(root.value(QStringLiteral("written")).toString(), Qt::ISODateWithMs), path};
    return std::optional<RecoveredDocument>(std::move(out));
}

void RecoveryStore::remove(const QString &datasetRoot, const QString &stream) const
{
    QFile::remove(pathFor(datasetRoot, stream));
}

} // namespace xtas
