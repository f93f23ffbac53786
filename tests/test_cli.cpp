// The xtas program itself: exit codes, usage errors, synth and validate end to end.
#include "testutil.h"

#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

namespace {

using xtas::test::Run;
using xtas::test::runXtas;

const QStringList kSmall{QStringLiteral("--no-video"), QStringLiteral("--hand-train"), QStringLiteral("2"),
                         QStringLiteral("--hand-val"), QStringLiteral("1"), QStringLiteral("--robot-train"), QStringLiteral("1"),
                         QStringLiteral("--robot-val"), QStringLiteral("1"), QStringLiteral("--robot-test"), QStringLiteral("1"),
                         QStringLiteral("--robot-cal"), QStringLiteral("1"), QStringLiteral("--length-scale"), QStringLiteral("0.3")};

} // namespace

class TestCli : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void usage()
    {
        QCOMPARE(runXtas({}).code, 2);
        const Run help = runXtas({QStringLiteral("--help")});
        QCOMPARE(help.code, 0);
        QVERIFY(help.out.contains(QStringLiteral("validate")));
        QVERIFY(help.out.contains(QStringLiteral("synth")));
        const Run unknown = runXtas({QStringLiteral("frobnicate")});
        QCOMPARE(unknown.code, 2);
        QVERIFY(unknown.err.contains(QStringLiteral("unknown command \"frobnicate\"")));
        const Run noOut = runXtas({QStringLiteral("synth")});
        QCOMPARE(noOut.code, 2);
        QVERIFY(noOut.err.contains(QStringLiteral("--out DIR is required")));
        const Run badSeed = runXtas({QStringLiteral("synth"), QStringLiteral("--out"), QStringLiteral("/tmp/never"), QStringLiteral("--seed"), QStringLiteral("x")});
        QCOMPARE(badSeed.code, 2);
        const Run badScale = runXtas({QStringLiteral("synth"), QStringLiteral("--out"), QStringLiteral("/tmp/never"), QStringLiteral("--length-scale"), QStringLiteral("-1")});
        QCOMPARE(badScale.code, 2);
        QVERIFY(badScale.err.contains(QStringLiteral("--length-scale")));
        QVERIFY(!QFileInfo::exists(QStringLiteral("/tmp/never")));
        const Run badOption = runXtas({QStringLiteral("validate"), QStringLiteral("--nope"), QStringLiteral("x")});
        QCOMPARE(badOption.code, 2);
        const Run synthHelp = runXtas({QStringLiteral("synth"), QStringLiteral("--help")});
        QCOMPARE(synthHelp.code, 0);
        QVERIFY(synthHelp.out.contains(QStringLiteral("Usage: xtas synth")));
        QVERIFY(synthHelp.out.contains(QStringLiteral("--robot-noise")));
    }

    void synthThenValidate()
    {
        QTemporaryDir dir;
        const QString ds = dir.filePath(QStringLiteral("ds"));
        const Run synth = runXtas(QStringList{QStringLiteral("synth"), QStringLiteral("--out"), ds, QStringLiteral("--seed"), QStringLiteral("3")} + kSmall);
        QVERIFY2(synth.code == 0, qPrintable(synth.err));
        QVERIFY2(synth.err.contains(QStringLiteral("ETA")), qPrintable(synth.err)); // progress on stderr
        QVERIFY(synth.out.contains(QStringLiteral("7 demonstrations, 11 streams")));

        const Run ok = runXtas({QStringLiteral("validate"), ds});
        QVERIFY2(ok.code == 0, qPrintable(ok.out));
        QVERIFY(ok.out.contains(QStringLiteral("0 errors, 0 warnings")));
        const Run json = runXtas({QStringLiteral("validate"), QStringLiteral("--json"), ds});
        QCOMPARE(json.code, 0);
        const QJsonObject report = QJsonDocument::fromJson(json.out.toUtf8()).object();
        QVERIFY(report.value(QStringLiteral("ok")).toBool());
        QCOMPARE(report.value(QStringLiteral("streams")).toInt(), 11);

        // Damage two files: validate lists both, names them, and fails.
        xtas::test::writeFile(ds + QStringLiteral("/groundTruth/hand_001.txt"), "idle\nwarp_drive\n");
        xtas::test::writeFile(ds + QStringLiteral("/features/hand_002.npy"), "\x93NUMPY garbage");
        const Run bad = runXtas({QStringLiteral("validate"), ds});
        QCOMPARE(bad.code, 1);
        QVERIFY2(bad.out.contains(QStringLiteral("groundTruth/hand_001.txt: line 2: unknown label \"warp_drive\"")), qPrintable(bad.out));
        QVERIFY2(bad.out.contains(QStringLiteral("features/hand_002.npy")), qPrintable(bad.out));
        const QJsonObject badJson = QJsonDocument::fromJson(runXtas({QStringLiteral("validate"), QStringLiteral("--json"), ds}).out.toUtf8()).object();
        QVERIFY(!badJson.value(QStringLiteral("ok")).toBool());
        QVERIFY(badJson.value(QStringLiteral("errors")).toInt() >= 3);

        // Same seed, same bytes.
        const QString again = dir.filePath(QStringLiteral("again"));
        QCOMPARE(runXtas(QStringList{QStringLiteral("synth"), QStringLiteral("--out"), again, QStringLiteral("--seed"), QStringLiteral("3")} + kSmall).code, 0);
        QCOMPARE(xtas::test::readFile(again + QStringLiteral("/features/robot_001_left.npy")), xtas::test::readFile(ds + QStringLiteral("/features/robot_001_left.npy")));
    }

    void synthRefusesAForeignFolder()
    {
        QTemporaryDir dir;
        xtas::test::writeFile(dir.filePath(QStringLiteral("thesis.tex")), "precious");
        const Run r = runXtas(QStringList{QStringLiteral("synth"), QStringLiteral("--out"), dir.path()} + kSmall);
        QCOMPARE(r.code, 1);
        QVERIFY(r.err.contains(QStringLiteral("refusing to write")));
        QCOMPARE(xtas::test::readFile(dir.filePath(QStringLiteral("thesis.tex"))), QByteArray("precious"));
    }

    void bundledSampleIsValid()
    {
        const QString sample = QStringLiteral(XTAS_SOURCE_DIR "/samples/toycar");
        if (!QFileInfo::exists(sample + QStringLiteral("/dataset.json")))
            QFAIL("samples/toycar/dataset.json is missing: regenerate it with the command in samples/README.md");
        const Run r = runXtas({QStringLiteral("validate"), QStringLiteral("--decode-videos"), sample});
        QVERIFY2(r.code == 0, qPrintable(r.out));
        QVERIFY2(r.out.contains(QStringLiteral(" 0 errors, 0 warnings")), qPrintable(r.out));
    }
};

QTEST_GUILESS_MAIN(TestCli)
#include "test_cli.moc"
