#pragma once
// What every fuzz target needs: the input as bytes, or as a file for readers that take a path
// (one file per process under the temporary folder, rewritten for every input), and the
// vocabulary the synthetic data uses.
#include "data/vocabulary.h"

#include <QByteArray>
#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QString>

#include <cstddef>
#include <cstdint>

namespace xtas::fuzz {

inline QByteArray bytes(const std::uint8_t *data, std::size_t size) { return QByteArray(reinterpret_cast<const char *>(data), qsizetype(size)); }

// A folder of this process for the files the readers are given.
inline QString workFolder()
{
    static const QString dir = [] {
        const QString d = QDir::temp().filePath(QStringLiteral("xtas-fuzz-%1").arg(QCoreApplication::applicationPid()));
        QDir().mkpath(d);
        return d;
    }();
    return dir;
}

inline QString asFile(const std::uint8_t *data, std::size_t size, const QString &name)
{
    const QString path = QDir(workFolder()).filePath(name);
    QFile f(path);
    if (f.open(QIODevice::WriteOnly | QIODevice::Truncate))
        f.write(reinterpret_cast<const char *>(data), qint64(size));
    return path;
}

inline const Vocabulary &vocabulary()
{
    static const Vocabulary v = Vocabulary::toyCarAssembly();
    return v;
}

} // namespace xtas::fuzz
