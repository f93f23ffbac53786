// xtas export / import eaf|csv|labelstudio end to end: a stream's ground truth leaves for another
// tool and comes back as the same labels, on the bundled sample and on real GTEA ground truth;
// predictions and VLM suggestions as extra tiers; xtas agree's output; usage and input errors with
// their exit codes.
#include "data/annotationdocument.h"
#include "data/dataset.h"
#include "interchange/eaffile.h"
#include "testutil.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

using namespace xtas;
using xtas::test::runXtas;

namespace {

const QString kSample = QStringLiteral(XTAS_SOURCE_DIR "/samples/toycar");

// Exports `stream` of `dataset` as `format`, imports the file into the stream and checks the
// annotation document holds the ground truth frame for frame.
void roundTrip(const QString &dataset, const QString &stream, const QString &format, const QString &dir)
{
    const QString file = QDir(dir).filePath(stream + QLatin1Char('.') + (format == QLatin1String("labelstudio") ? QStringLiteral("json") : format));
    const test::Run exported = runXtas({QStringLiteral("export"), format, QStringLiteral("--data"), dataset, QStringLiteral("--stream"), stream,
                                        QStringLiteral("--out"), file});
    QVERIFY2(exported.code == 0, qPrintable(exported.err));
    QStringList import{QStringLiteral("import"), format, QStringLiteral("--file"), file, QStringLiteral("--data"), dataset,
                       QStringLiteral("--stream"), stream, QStringLiteral("--replace")};
    if (format == QLatin1String("eaf"))
        import << QStringLiteral("--tier") << QStringLiteral("ground truth");
    const test::Run imported = runXtas(import);
    QVERIFY2(imported.code == 0, qPrintable(imported.err));
    QVERIFY2(imported.err.contains(QStringLiteral("no gaps")), qPrintable(imported.err));

    auto ds = Dataset::open(dataset);
    QVERIFY(ds);
    const StreamRef ref = ds->find(stream);
    auto truth = ds->loadLabels(ref);
    QVERIFY(truth);
    auto doc = AnnotationDocument::load(ds->annotationPath(ref), ds->vocabulary);
    QVERIFY2(doc, qPrintable(doc.error()));
    QCOMPARE(doc->labels(), *truth);
    QCOMPARE(doc->segments.front().source, Provenance::Import);
}

} // namespace

class TestCliExchange : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void sampleRoundTripsThroughEveryFormat_data()
    {
        QTest::addColumn<QString>("format");
        QTest::newRow("eaf") << QStringLiteral("eaf");
        QTest::newRow("csv") << QStringLiteral("csv");
        QTest::newRow("labelstudio") << QStringLiteral("labelstudio");
    }
    void sampleRoundTripsThroughEveryFormat()
    {
        QFETCH(QString, format);
        QTemporaryDir dir;
        const QString ds = dir.filePath(QStringLiteral("toycar"));
        QVERIFY(test::copyTree(kSample, ds));
        roundTrip(ds, QStringLiteral("robot_001_left"), format, dir.path());
    }

    void gteaStreamRoundTripsThroughElan()
    {
        XTAS_REQUIRE_GTEA(gtea);
        QTemporaryDir dir;
        const QString ds = dir.filePath(QStringLiteral("gtea"));
        QVERIFY(test::copyTree(gtea + QStringLiteral("/groundTruth"), ds + QStringLiteral("/groundTruth")));
        QVERIFY(test::copyTree(gtea + QStringLiteral("/splits"), ds + QStringLiteral("/splits")));
        QVERIFY(QFile::copy(gtea + QStringLiteral("/mapping.txt"), ds + QStringLiteral("/mapping.txt")));
        auto opened = Dataset::open(ds);
        QVERIFY2(opened, qPrintable(opened.error()));
        QCOMPARE(opened->streamCount(), 28);
        // Every stream in every format is test_interchange's; here the command line, on one.
        roundTrip(ds, QStringLiteral("S1_Cheese_C1"), QStringLiteral("eaf"), dir.path());
    }

    void elanFileHoldsPredictionsAndSuggestions()
    {
        QTemporaryDir dir;
        const QString ds = dir.filePath(QStringLiteral("toycar"));
        QVERIFY(test::copyTree(kSample, ds));
        const QString stream = QStringLiteral("hand_002");
        // A prediction folder as xtas predict and xtas vlm leave it: labels one per line and one suggestion.
        QFile gt(ds + QStringLiteral("/groundTruth/hand_002.txt"));
        QVERIFY(gt.open(QIODevice::ReadOnly));
        QByteArrayList lines = gt.readAll().split('\n');
        lines.removeLast();
        const QByteArray first = lines.front();
        for (int i = 0; i < 40; ++i)
            lines[i] = "idle";
        const QString pred = dir.filePath(QStringLiteral("pred"));
        test::writeFile(pred + QStringLiteral("/hand_002.txt"), lines.join('\n') + '\n');
        const QJsonObject suggestion{{QStringLiteral("start"), 0}, {QStringLiteral("end"), 40}, {QStringLiteral("current"), QStringLiteral("idle")},
                                     {QStringLiteral("suggested"), QString::fromUtf8(first)}, {QStringLiteral("accepted"), true},
                                     {QStringLiteral("answer"), QStringLiteral("reaching")}};
        test::writeFile(pred + QStringLiteral("/suggestions.json"),
                        QJsonDocument(QJsonObject{{QStringLiteral("streams"),
                                                   QJsonArray{QJsonObject{{QStringLiteral("stream"), stream},
                                                                          {QStringLiteral("suggestions"), QJsonArray{suggestion}}}}}})
                            .toJson());
        const QString eaf = dir.filePath(QStringLiteral("videos/hand_002.eaf"));
        const test::Run run = runXtas({QStringLiteral("export"), QStringLiteral("eaf"), QStringLiteral("--data"), ds, QStringLiteral("--stream"), stream,
                                       QStringLiteral("--pred"), pred, QStringLiteral("--out"), eaf});
        QVERIFY2(run.code == 0, qPrintable(run.err));
        QVERIFY2(run.out.contains(QStringLiteral("gt,pred,vlm")), qPrintable(run.out));
        QFile f(eaf);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QByteArray xml = f.readAll();
        QVERIFY(xml.contains("RELATIVE_MEDIA_URL=\"../toycar/videos/hand_002.mp4\""));
        auto tiers = parseEaf(xml, eaf);
        QVERIFY2(tiers, qPrintable(tiers.error()));
        QCOMPARE(tiers->size(), size_t(3));
        QCOMPARE(tiers->at(1).id, QStringLiteral("prediction"));
        QCOMPARE(tiers->at(1).annotations.front().value, QStringLiteral("idle"));
        QCOMPARE(tiers->at(1).annotations.front().endMs, qint64(2667)); // frame 40 at 15 fps
        QCOMPARE(tiers->at(2).id, QStringLiteral("VLM suggestions"));
        QCOMPARE(tiers->at(2).annotations.front().value, QString::fromUtf8(first) + QStringLiteral(" (accepted)"));
        if (QStandardPaths::findExecutable(QStringLiteral("xmllint")).isEmpty())
            QSKIP("xmllint is not installed (Debian: libxml2-utils): the file's structure is not checked");
        QProcess lint;
        lint.setProcessChannelMode(QProcess::MergedChannels);
        lint.start(QStringLiteral("xmllint"), {QStringLiteral("--noout"), QStringLiteral("--schema"),
                                               QStringLiteral(XTAS_SOURCE_DIR "/tests/data/eaf-3.0-structure.xsd"), eaf});
        lint.waitForFinished(-1);
        QVERIFY2(lint.exitCode() == 0, lint.readAll().constData());
    }

    void agreeCommandLine()
    {
        QTemporaryDir dir;
        const QString a = dir.filePath(QStringLiteral("a")), b = dir.filePath(QStringLiteral("b"));
        QVERIFY(test::copyTree(kSample + QStringLiteral("/groundTruth"), a));
        QVERIFY(test::copyTree(kSample + QStringLiteral("/groundTruth"), b));
        // b relabels the first 100 frames of one stream "idle".
        QFile f(b + QStringLiteral("/hand_001.txt"));
        QVERIFY(f.open(QIODevice::ReadOnly));
        QByteArrayList lines = f.readAll().split('\n');
        f.close();
        for (int i = 0; i < 100; ++i)
            lines[i] = "idle";
        test::writeFile(b + QStringLiteral("/hand_001.txt"), lines.join('\n'));
        const test::Run run = runXtas({QStringLiteral("agree"), QStringLiteral("--a"), a, QStringLiteral("--b"), b,
                                       QStringLiteral("--mapping"), kSample + QStringLiteral("/mapping.txt"), QStringLiteral("--json")});
        QVERIFY2(run.code == 0, qPrintable(run.err));
        const QJsonObject o = QJsonDocument::fromJson(run.out.toUtf8()).object();
        for (const QString &key : {QStringLiteral("acc"), QStringLiteral("kappa"), QStringLiteral("edit"), QStringLiteral("f1_10"),
                                   QStringLiteral("f1_25"), QStringLiteral("f1_50"), QStringLiteral("per_class"), QStringLiteral("streams")})
            QVERIFY2(o.contains(key), qPrintable(key));
        QVERIFY(o[QStringLiteral("kappa")].toDouble() < 1.0 && o[QStringLiteral("kappa")].toDouble() > 0.9);
        const QJsonObject streams = o[QStringLiteral("streams")].toObject();
        QCOMPARE(streams[QStringLiteral("robot_001_left")].toObject()[QStringLiteral("kappa")].toDouble(), 1.0);
        QVERIFY(streams[QStringLiteral("hand_001")].toObject()[QStringLiteral("acc")].toDouble() < 100.0);
        QVERIFY(o[QStringLiteral("per_class")].toObject()[QStringLiteral("idle")].toObject()[QStringLiteral("frames_b")].toInt() >
                o[QStringLiteral("per_class")].toObject()[QStringLiteral("idle")].toObject()[QStringLiteral("frames_a")].toInt());
        const test::Run table = runXtas({QStringLiteral("agree"), QStringLiteral("--a"), a, QStringLiteral("--b"), b});
        QCOMPARE(table.code, 0);
        QVERIFY(table.out.contains(QStringLiteral("kappa")));
        QCOMPARE(runXtas({QStringLiteral("agree"), QStringLiteral("--a"), a}).code, 2);
        QCOMPARE(runXtas({QStringLiteral("agree"), QStringLiteral("--a"), a, QStringLiteral("--b"), dir.filePath(QStringLiteral("none"))}).code, 1);
    }

    void errorsAndUsage()
    {
        QTemporaryDir dir;
        const QString ds = dir.filePath(QStringLiteral("toycar"));
        QVERIFY(test::copyTree(kSample, ds));
        const QStringList data{QStringLiteral("--data"), ds, QStringLiteral("--stream"), QStringLiteral("hand_001")};
        QCOMPARE(runXtas({QStringLiteral("export"), QStringLiteral("srt"), QStringLiteral("--out"), QStringLiteral("x")}).code, 2);
        QCOMPARE(runXtas(QStringList{QStringLiteral("export"), QStringLiteral("eaf"), QStringLiteral("--tracks"), QStringLiteral("gt,pred"),
                                     QStringLiteral("--out"), dir.filePath(QStringLiteral("x.eaf"))} + data).code, 2);
        const test::Run unknownTrack = runXtas(QStringList{QStringLiteral("export"), QStringLiteral("csv"), QStringLiteral("--track"), QStringLiteral("truth"),
                                                           QStringLiteral("--out"), dir.filePath(QStringLiteral("x.csv"))} + data);
        QCOMPARE(unknownTrack.code, 2);
        QVERIFY2(unknownTrack.err.contains(QStringLiteral("unknown track \"truth\"; the tracks are gt,pred,vlm,mistakes")), qPrintable(unknownTrack.err));
        const test::Run noStream = runXtas({QStringLiteral("export"), QStringLiteral("csv"), QStringLiteral("--data"), ds, QStringLiteral("--stream"),
                                            QStringLiteral("nope"), QStringLiteral("--out"), dir.filePath(QStringLiteral("x.csv"))});
        QCOMPARE(noStream.code, 1);
        QVERIFY2(noStream.err.contains(QStringLiteral("has no stream named \"nope\"")), qPrintable(noStream.err));
        QVERIFY(!QFileInfo::exists(dir.filePath(QStringLiteral("x.csv"))));

        QCOMPARE(runXtas(QStringList{QStringLiteral("import"), QStringLiteral("eaf"), QStringLiteral("--file"), QStringLiteral("x.eaf")} + data).code, 2);
        const QString csv = dir.filePath(QStringLiteral("bad.csv"));
        test::writeFile(csv, "start_frame,end_frame,label\n0,100,pick_wheel\n100,200,dance\n");
        const test::Run bad = runXtas(QStringList{QStringLiteral("import"), QStringLiteral("csv"), QStringLiteral("--file"), csv} + data);
        QCOMPARE(bad.code, 1);
        QVERIFY2(bad.err.contains(csv + QStringLiteral(": tier \"bad.csv\" has labels that are not classes of the dataset: \"dance\" (first at line 3)")),
                 qPrintable(bad.err));
        const QString annotation = ds + QStringLiteral("/annotations/hand_001.json");
        QVERIFY(!QFileInfo::exists(annotation));
        // A good file with a gap, filled by --gap-label; then a second import needs --replace.
        test::writeFile(csv, "start_frame,end_frame,label\n0,100,pick_wheel\n");
        const test::Run gap = runXtas(QStringList{QStringLiteral("import"), QStringLiteral("csv"), QStringLiteral("--file"), csv,
                                                  QStringLiteral("--gap-label"), QStringLiteral("idle")} + data);
        QVERIFY2(gap.code == 0, qPrintable(gap.err));
        QVERIFY2(gap.err.contains(QStringLiteral("1 gaps (509 frames) filled with idle")), qPrintable(gap.err));
        QVERIFY(QFileInfo::exists(annotation));
        const test::Run again = runXtas(QStringList{QStringLiteral("import"), QStringLiteral("csv"), QStringLiteral("--file"), csv} + data);
        QCOMPARE(again.code, 1);
        QVERIFY2(again.err.contains(QStringLiteral("already has an annotation document")), qPrintable(again.err));
        QCOMPARE(runXtas(QStringList{QStringLiteral("import"), QStringLiteral("csv"), QStringLiteral("--file"), csv, QStringLiteral("--gap-label"),
                                     QStringLiteral("nothing")} + data).code, 2);
    }
};

QTEST_GUILESS_MAIN(TestCliExchange)
#include "test_cli_exchange.moc"
