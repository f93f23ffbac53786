#pragma once
// Shared test helpers: where ../shared/data is, and small file writers.

#include <QByteArray>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QString>
#include <QtTest>

namespace xtas::test {

// ../shared/data/gtea beside the checkout, or empty when this is a fresh clone without it.
inline QString gteaDir()
{
    const QString dir = QStringLiteral(XTAS_SHARED_DIR "/data/gtea");
    return QFileInfo::exists(dir + QStringLiteral("/mapping.txt")) ? dir : QString();
}

inline void writeFile(const QString &path, const QByteArray &bytes)
{
    QDir().mkpath(QFileInfo(path).absolutePath());
    QFile f(path);
    QVERIFY2(f.open(QIODevice::WriteOnly), qPrintable(path));
    f.write(bytes);
}

inline QByteArray readFile(const QString &path)
{
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly))
        return QByteArray();
    return f.readAll();
}

} // namespace xtas::test

#define XTAS_REQUIRE_GTEA(dir)                                                                      \
    const QString dir = xtas::test::gteaDir();                                                      \
    if (dir.isEmpty())                                                                               \
        do { QTest::qSkip("../shared/data/gtea is not beside the checkout (fresh clone): real-data test skipped", __FILE__, __LINE__); return; } while (false)
