#pragma once
// Shared test helpers: where ../shared/data is, and small file writers.

#include <QByteArray>
#include <QCoreApplication>
#include <QElapsedTimer>
#include <QTimer>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QProcess>
#include <QString>
#include <QtTest>

#include <functional>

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

// A copy of a folder tree (e.g. the bundled sample, so a test may write into it).
inline bool copyTree(const QString &from, const QString &to)
{
    QDir().mkpath(to);
    for (const QFileInfo &fi : QDir(from).entryInfoList(QDir::Files | QDir::Dirs | QDir::NoDotAndDotDot)) {
        const QString target = QDir(to).filePath(fi.fileName());
        if (fi.isDir() ? !copyTree(fi.filePath(), target) : !QFile::copy(fi.filePath(), target))
            return false;
    }
    return true;
}

// How the event loop of this thread kept turning while `done()` was false: 5 ms timer ticks
// counted and the longest gap between them (how long a GUI thread would have stalled). A loop
// blocked by the work sees one tick at the most.
struct Responsiveness {
    qint64 longestGapMs = 0;
    int ticks = 0;
    qint64 elapsedMs = 0;
};

inline Responsiveness measureResponsiveness(const std::function<bool()> &done, int timeoutMs)
{
    QElapsedTimer total, since;
    total.start();
    since.start();
    Responsiveness r;
    QTimer tick;
    QObject::connect(&tick, &QTimer::timeout, [&] {
        r.longestGapMs = std::max(r.longestGapMs, since.restart());
        ++r.ticks;
    });
    tick.start(5);
    while (!done() && total.elapsed() < timeoutMs)
        QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
    r.elapsedMs = total.elapsed();
    return r;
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

// The small synthetic dataset the experiment tests run on (16-d features, short streams, every
// split of the study): `xtas synth` into `out`.
inline Run synthTinyStudyDataset(const QString &out)
{
    return runXtas({QStringLiteral("synth"), QStringLiteral("--out"), out, QStringLiteral("--no-video"), QStringLiteral("--hand-train"),
                    QStringLiteral("3"), QStringLiteral("--hand-val"), QStringLiteral("2"), QStringLiteral("--robot-train"), QStringLiteral("2"),
                    QStringLiteral("--robot-val"), QStringLiteral("2"), QStringLiteral("--robot-test"), QStringLiteral("2"),
                    QStringLiteral("--robot-cal"), QStringLiteral("2"), QStringLiteral("--feature-dim"), QStringLiteral("16"),
                    QStringLiteral("--length-scale"), QStringLiteral("0.3")});
}

} // namespace xtas::test

#define XTAS_REQUIRE_GTEA(dir)                                                                      \
    const QString dir = xtas::test::gteaDir();                                                      \
    if (dir.isEmpty())                                                                               \
        do { QTest::qSkip("../shared/data/gtea is not beside the checkout (fresh clone): real-data test skipped", __FILE__, __LINE__); return; } while (false)
