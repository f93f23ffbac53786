#include "review/predictionsinfo.h"

#include "common/atomicfile.h"
#include "common/textio.h"

#include <QDir>
#include <QFileInfo>
#include <QJsonDocument>
#include <QLockFile>
#include <QSet>

#include <optional>

namespace xtas {

namespace {

const QString kFile = QStringLiteral("predictions.json");
const QString kStreams = QStringLiteral("streams");

// The file's bytes; empty when there is none.
Expected<QByteArray> infoBytes(const QString &dir)
{
    const QString path = QDir(dir).filePath(kFile);
    if (!QFileInfo::exists(path))
        return QByteArray();
    return readWholeFile(path);
}

// The file as an object: empty when there is none or it is not a JSON object (nothing in it can
// be kept); an error when it is there but cannot be read (its records must not be overwritten).
Expected<QJsonObject> readInfo(const QString &dir)
{
    const Expected<QByteArray> bytes = infoBytes(dir);
    if (!bytes)
        return Error{bytes.error()};
    return QJsonDocument::fromJson(*bytes).object();
}

// The top-level fields of a folder written before the per-stream records: one run's.
QJsonObject topLevelRecord(QJsonObject info)
{
    info.remove(kStreams);
    info.remove(QStringLiteral("schema"));
    return info;
}

// The streams a folder holds files of (<stream>.txt or <stream>.logits.npy).
QSet<QString> streamsInFolder(const QString &dir)
{
    QSet<QString> out;
    for (const QString &f : QDir(dir).entryList({QStringLiteral("*.txt")}, QDir::Files))
        out.insert(f.chopped(4));
    for (const QString &f : QDir(dir).entryList({QStringLiteral("*.logits.npy")}, QDir::Files))
        out.insert(f.chopped(int(qstrlen(".logits.npy"))));
    return out;
}

// Read, change, write back, with a lock: two writers into one folder (two splits predicted at
// once, the workbench beside xtas predict) must not drop each other's streams.
Expected<void> update(const QString &dir, const QStringList &streams, const std::optional<QJsonObject> &record)
{
    if (!QDir().mkpath(dir))
        return makeError(QStringLiteral("%1: cannot create the folder").arg(dir));
    QLockFile lock(QDir(dir).filePath(kFile + QStringLiteral(".lock")));
    if (!lock.lock())
        return makeError(QStringLiteral("%1: cannot lock %2").arg(dir, kFile));
    const Expected<QJsonObject> old = readInfo(dir);
    if (!old)
        return Error{old.error()};
    QJsonObject perStream = old->value(kStreams).toObject();
    if (!old->isEmpty() && !old->contains(kStreams)) {
        const QJsonObject earlier = topLevelRecord(*old);
        for (const QString &s : streamsInFolder(dir))
            perStream.insert(s, earlier);
    }
    for (const QString &s : streams) {
        if (record)
            perStream.insert(s, *record);
        else
            perStream.remove(s);
    }
    QJsonObject info = record ? *record : topLevelRecord(*old); // the last writer's fields, for readers of the older layout
    info.insert(QStringLiteral("schema"), QStringLiteral("xtas-predictions"));
    info.insert(kStreams, perStream);
    return writeFileAtomically(QDir(dir).filePath(kFile), QJsonDocument(info).toJson(QJsonDocument::Indented));
}

} // namespace

QJsonObject predictionRecord(const QString &dir, const QString &stream)
{
    return PredictionRecords::read(dir).of(stream);
}

PredictionRecords PredictionRecords::read(const QString &dir)
{
    PredictionRecords r;
    r.m_dir = dir;
    const Expected<QByteArray> bytes = infoBytes(dir);
    if (!bytes) {
        r.m_error = bytes.error();
        return r;
    }
    r.m_bytes = *bytes;
    if (r.m_bytes.isEmpty())
        return r;
    const QJsonDocument doc = QJsonDocument::fromJson(r.m_bytes);
    if (!doc.isObject())
        r.m_error = QStringLiteral("%1: not a JSON object").arg(QDir(dir).filePath(kFile));
    r.m_info = doc.object();
    return r;
}

bool PredictionRecords::isCurrent() const
{
    const Expected<QByteArray> now = infoBytes(m_dir);
    return now && *now == m_bytes;
}

QJsonObject PredictionRecords::of(const QString &stream) const
{
    if (!m_info.contains(kStreams))
        return topLevelRecord(m_info);
    return m_info.value(kStreams).toObject().value(stream).toObject();
}

Expected<void> recordPredictions(const QString &dir, const QStringList &streams, const QJsonObject &record)
{
    return update(dir, streams, record);
}

Expected<void> forgetPredictions(const QString &dir, const QStringList &streams)
{
    return update(dir, streams, std::nullopt);
}

} // namespace xtas
