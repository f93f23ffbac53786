#include "review/predictionsinfo.h"

#include "common/atomicfile.h"
#include "common/textio.h"

#include <QDir>
#include <QFileInfo>
#include <QJsonDocument>

namespace xtas {

namespace {

const QString kFile = QStringLiteral("predictions.json");
const QString kStreams = QStringLiteral("streams");

QJsonObject readInfo(const QString &dir)
{
    const QString path = QDir(dir).filePath(kFile);
    if (!QFileInfo::exists(path))
        return {};
    const Expected<QByteArray> bytes = readWholeFile(path);
    return bytes ? QJsonDocument::fromJson(*bytes).object() : QJsonObject();
}

// The top-level fields of a folder written before the per-stream records: one run's.
QJsonObject topLevelRecord(QJsonObject info)
{
    info.remove(kStreams);
    info.remove(QStringLiteral("schema"));
    return info;
}

} // namespace

QJsonObject predictionRecord(const QString &dir, const QString &stream)
{
    const QJsonObject info = readInfo(dir);
    if (!info.contains(kStreams))
        return topLevelRecord(info);
    return info.value(kStreams).toObject().value(stream).toObject();
}

Expected<void> recordPredictions(const QString &dir, const QStringList &streams, const QJsonObject &record)
{
    if (!QDir().mkpath(dir))
        return makeError(QStringLiteral("%1: cannot create the folder").arg(dir));
    const QJsonObject old = readInfo(dir);
    QJsonObject perStream = old.value(kStreams).toObject();
    if (!old.isEmpty() && !old.contains(kStreams)) {
        const QJsonObject earlier = topLevelRecord(old);
        for (const QFileInfo &f : QDir(dir).entryInfoList({QStringLiteral("*.txt")}, QDir::Files))
            if (!streams.contains(f.completeBaseName()))
                perStream.insert(f.completeBaseName(), earlier);
    }
    for (const QString &s : streams)
        perStream.insert(s, record);
    QJsonObject info = record; // the last writer's fields, for readers of the older layout
    info.insert(QStringLiteral("schema"), QStringLiteral("xtas-predictions"));
    info.insert(kStreams, perStream);
    return writeFileAtomically(QDir(dir).filePath(kFile), QJsonDocument(info).toJson(QJsonDocument::Indented));
}

} // namespace xtas
