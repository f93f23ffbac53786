#include "common/atomicfile.h"

#include <QDir>
#include <QFileInfo>
#include <QSaveFile>

namespace xtas {

Expected<void> ensureParentDir(const QString &path)
{
    const QString dir = QFileInfo(path).absolutePath();
    if (!QDir().mkpath(dir))
        return makeError(QStringLiteral("%1: cannot create folder %2").arg(path, dir));
    return {};
}

Expected<void> writeFileAtomically(const QString &path, const QByteArray &data)
{
    if (auto dir = ensureParentDir(path); !dir)
        return dir;
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly))
        return makeError(QStringLiteral("%1: cannot open for writing: %2").arg(path, file.errorString()));
    if (file.write(data) != data.size()) {
        const QString why = file.errorString();
        file.cancelWriting();
        return makeError(QStringLiteral("%1: write failed: %2").arg(path, why));
    }
    if (!file.commit())
        return makeError(QStringLiteral("%1: cannot finish writing: %2").arg(path, file.errorString()));
    return {};
}

} // namespace xtas
