#include "common/textio.h"

#include <QFile>
#include <QFileInfo>

namespace xtas {

Expected<QByteArray> readWholeFile(const QString &path)
{
    QFile file(path);
    if (!QFileInfo::exists(path))
        return makeError(QStringLiteral("%1: file not found").arg(path));
    if (!file.open(QIODevice::ReadOnly))
        return makeError(QStringLiteral("%1: cannot open: %2").arg(path, file.errorString()));
    return file.readAll();
}

TextLines splitLines(const QByteArray &text)
{
    TextLines out;
    if (text.isEmpty())
        return out;
    qsizetype begin = 0;
    while (begin < text.size()) {
        qsizetype end = text.indexOf('\n', begin);
        const bool last = end < 0;
        if (last)
            end = text.size();
        QByteArray line = text.mid(begin, end - begin);
        if (line.endsWith('\r')) {
            line.chop(1);
            out.crlf = true;
        }
        out.lines.push_back(std::move(line));
        if (last) {
            out.trailingNewline = false;
            break;
        }
        begin = end + 1;
    }
    return out;
}

} // namespace xtas
