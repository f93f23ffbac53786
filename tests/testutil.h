#pragma once
// Shared test helpers: where ../shared/data is, and small file writers.

#include <QByteArray>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QProcess>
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

// One run of the built xtas program.
struct Run {
    int code = -1;
    QString out;
    QString err;
};

inline Run runXtas(const QStringList &args)
{
    QProcess p;
    p.start(QStringLiteral(XTAS_BIN), args);
    p.waitForFinished(600000);
    return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1, QString::fromUtf8(p.readAllStandardOutput()),
            QString::fromUtf8(p.readAllStandardError())};
}

} // namespace xtas::test

#define XTAS_REQUIRE_GTEA(dir)                                                                      \
    const QString dir = xtas::test::gteaDir();                                                      \
    if (dir.isEmpty())                                                                               \
        do { QTest::qSkip("../shared/data/gtea is not beside the checkout (fresh clone): real-data test skipped", __FILE__, __LINE__); return; } while (false)
