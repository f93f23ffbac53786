// Exchange formats: frames <-> milliseconds, ELAN (.eaf) written in the EAF 3.0 structure and read
// back, CSV and Label Studio tracks, a track becoming an annotation document, and a stream's
// tracks collected from a dataset and imported into it.
#include "data/annotationdocument.h"
#include "data/dataset.h"
#include "data/labelfile.h"
#include "interchange/eaffile.h"
#include "interchange/labeltrack.h"
#include "interchange/segmenttables.h"
#include "interchange/streamtracks.h"
#include "testutil.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include <limits>

using namespace xtas;

namespace {

Vocabulary threeClasses() { return Vocabulary({QStringLiteral("reach"), QStringLiteral("grasp"), QStringLiteral("place")}); }

// Spans with a gap (10-12), two adjacent spans of one label (a repetition) and a label with a comma.
LabelTrack sampleTrack()
{
    return LabelTrack{QStringLiteral("ground truth"),
                      {{0, 10, QStringLiteral("reach"), {}},
                       {12, 40, QStringLiteral("grasp"), {}},
                       {40, 55, QStringLiteral("grasp"), {}},
                       {55, 90, QStringLiteral("place"), {}}}};
}

void compareSpans(const LabelTrack &got, const LabelTrack &want)
{
    QCOMPARE(got.spans.size(), want.spans.size());
    for (size_t i = 0; i < want.spans.size(); ++i) {
        QCOMPARE(got.spans[i].start, want.spans[i].start);
        QCOMPARE(got.spans[i].end, want.spans[i].end);
        QCOMPARE(got.spans[i].label, want.spans[i].label);
    }
}

QByteArray sampleEaf(const Rational &fps)
{
    EafExport eaf;
    eaf.author = QStringLiteral("tester");
    eaf.date = QDateTime(QDate(2026, 12, 17), QTime(9, 0), Qt::UTC);
    eaf.mediaUrl = QStringLiteral("file:///data/videos/s1.mp4");
    eaf.relativeMediaUrl = QStringLiteral("./videos/s1.mp4");
    eaf.fps = fps;
    eaf.vocabulary = threeClasses();
    eaf.classTiers = {sampleTrack()};
    eaf.noteTiers = {LabelTrack{QStringLiteral("mistakes"), {{20, 21, QStringLiteral("repeated_action: grasp"), {}}}}};
    return writeEaf(eaf);
}

// xmllint's verdict on `xml` against tests/data/eaf-3.0-structure.xsd; empty when it validates.
QString schemaErrors(const QByteArray &xml, const QString &dir)
{
    const QString file = QDir(dir).filePath(QStringLiteral("check.eaf"));
    test::writeFile(file, xml);
    QProcess p;
    p.setProcessChannelMode(QProcess::MergedChannels);
    p.start(QStringLiteral("xmllint"), {QStringLiteral("--noout"), QStringLiteral("--schema"),
                                        QStringLiteral(XTAS_SOURCE_DIR "/tests/data/eaf-3.0-structure.xsd"), file});
    p.waitForFinished(-1);
    return p.exitCode() == 0 ? QString() : QString::fromUtf8(p.readAll());
}

AnnotationDocument importTrack(const LabelTrack &track, int frames, const TrackImportOptions &options = {}, TrackImportReport *report = nullptr)
{
    auto doc = documentFromTrack(track, QStringLiteral("in.eaf"), QStringLiteral("s1"), frames, threeClasses(), options, report);
    if (!doc)
        qWarning("%s", qPrintable(doc.error()));
    return doc ? *doc : AnnotationDocument();
}

// A one-stream MS-TCN folder: groundTruth/s1.txt, mapping.txt and a split.
void writeTinyDataset(const QString &root, const QStringList &frames)
{
    test::writeFile(root + QStringLiteral("/mapping.txt"), "0 reach\n1 grasp\n2 place\n");
    test::writeFile(root + QStringLiteral("/groundTruth/s1.txt"), (frames.join(QLatin1Char('\n')) + QLatin1Char('\n')).toUtf8());
    test::writeFile(root + QStringLiteral("/splits/test.split1.bundle"), "s1.txt\n");
}

QStringList framesOf(const QList<QPair<int, QString>> &runs)
{
    QStringList out;
    for (const auto &[n, label] : runs)
        for (int i = 0; i < n; ++i)
            out.append(label);
    return out;
}

} // namespace

class TestInterchange : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void frameBoundariesRoundTripThroughMilliseconds_data()
    {
        QTest::addColumn<qint64>("num");
        QTest::addColumn<qint64>("den");
        QTest::newRow("15") << qint64(15) << qint64(1);
        QTest::newRow("25") << qint64(25) << qint64(1);
        QTest::newRow("30") << qint64(30) << qint64(1);
        QTest::newRow("29.97") << qint64(30000) << qint64(1001);
    }
    void frameBoundariesRoundTripThroughMilliseconds()
    {
        QFETCH(qint64, num);
        QFETCH(qint64, den);
        const Rational fps{num, den};
        // Ten hours of frames, every one.
        const qint64 last = 10 * 3600 * num / den;
        for (qint64 f = 0; f <= last; ++f) {
            const qint64 ms = frameToMs(f, fps);
            QCOMPARE(ms, qint64(std::llround(double(f) * 1000.0 * double(den) / double(num))));
            if (msToFrame(ms, fps) != f)
                QFAIL(qPrintable(QStringLiteral("frame %1 -> %2 ms -> frame %3").arg(f).arg(ms).arg(msToFrame(ms, fps))));
        }
    }

    void millisecondsRoundToTheNearestFrame()
    {
        const Rational ntsc{30000, 1001};
        QCOMPARE(frameToMs(1, ntsc), qint64(33));  // 33.37
        QCOMPARE(frameToMs(2, ntsc), qint64(67));  // 66.73
        QCOMPARE(frameToMs(3, Rational{15, 1}), qint64(200));
        QCOMPARE(msToFrame(16, Rational{30, 1}), qint64(0));  // 0.48 frames
        QCOMPARE(msToFrame(17, Rational{30, 1}), qint64(1));  // 0.51
        QCOMPARE(msToFrame(50, Rational{30, 1}), qint64(2));  // 1.5 rounds up
    }

    void eafRoundTripsEveryTier()
    {
        const Rational fps{30000, 1001};
        const QByteArray xml = sampleEaf(fps);
        auto tiers = parseEaf(xml, QStringLiteral("s1.eaf"));
        QVERIFY2(tiers, qPrintable(tiers.error()));
        QCOMPARE(tiers->size(), size_t(2));
        QCOMPARE(tiers->at(0).id, QStringLiteral("ground truth"));
        auto gt = eafTierTrack(*tiers, QStringLiteral("ground truth"), fps, QStringLiteral("s1.eaf"));
        QVERIFY2(gt, qPrintable(gt.error()));
        compareSpans(*gt, sampleTrack());
        auto notes = eafTierTrack(*tiers, QStringLiteral("mistakes"), fps, QStringLiteral("s1.eaf"));
        QVERIFY(notes);
        QCOMPARE(notes->spans.size(), size_t(1));
        QCOMPARE(notes->spans[0].label, QStringLiteral("repeated_action: grasp"));
        // Times are integer milliseconds of the frame boundaries; class annotations point at the vocabulary.
        QVERIFY(xml.contains("TIME_VALUE=\"334\"")); // frame 10 at 29.97 fps: 333.67 ms
        QVERIFY(xml.contains("CVE_REF=\"cve_1\""));
        QVERIFY(xml.contains("<CVE_VALUE DESCRIPTION=\"Grasp\" LANG_REF=\"und\">grasp</CVE_VALUE>"));
        QVERIFY(xml.contains("MEDIA_URL=\"file:///data/videos/s1.mp4\""));
    }

    void eafFollowsTheSchema()
    {
        if (QStandardPaths::findExecutable(QStringLiteral("xmllint")).isEmpty())
            QSKIP("xmllint is not installed (Debian: libxml2-utils); scripts/bootstrap.sh installs it");
        QTemporaryDir dir;
        const QByteArray xml = sampleEaf(Rational{25, 1});
        const QString errors = schemaErrors(xml, dir.path());
        QVERIFY2(errors.isEmpty(), qPrintable(errors));
        // The check can fail: the same document with the vocabulary before the tiers is refused.
        QByteArray reordered = xml;
        const qsizetype cv = reordered.indexOf("    <CONTROLLED_VOCABULARY");
        const qsizetype cvEnd = reordered.indexOf("</CONTROLLED_VOCABULARY>") + int(strlen("</CONTROLLED_VOCABULARY>\n"));
        const QByteArray block = reordered.mid(cv, cvEnd - cv);
        reordered.remove(cv, cvEnd - cv);
        reordered.insert(reordered.indexOf("    <TIER "), block);
        QVERIFY(!schemaErrors(reordered, dir.path()).isEmpty());
    }

    void eafFromElanWithTimesBetweenFrames()
    {
        // As a person annotates in ELAN: times anywhere, slots listed after use, unsorted annotations.
        const QByteArray xml =
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<ANNOTATION_DOCUMENT AUTHOR=\"\" DATE=\"2026-01-01T00:00:00+01:00\" FORMAT=\"3.0\" VERSION=\"3.0\">\n"
            "<HEADER MEDIA_FILE=\"\" TIME_UNITS=\"milliseconds\"/>\n"
            "<TIME_ORDER><TIME_SLOT TIME_SLOT_ID=\"t1\" TIME_VALUE=\"0\"/><TIME_SLOT TIME_SLOT_ID=\"t2\" TIME_VALUE=\"1010\"/>"
            "<TIME_SLOT TIME_SLOT_ID=\"t3\" TIME_VALUE=\"2990\"/><TIME_SLOT TIME_SLOT_ID=\"t4\" TIME_VALUE=\"3010\"/></TIME_ORDER>\n"
            "<TIER LINGUISTIC_TYPE_REF=\"default\" TIER_ID=\"actions\">\n"
            "<ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a2\" TIME_SLOT_REF1=\"t2\" TIME_SLOT_REF2=\"t3\">"
            "<ANNOTATION_VALUE> grasp </ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>\n"
            "<ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a1\" TIME_SLOT_REF1=\"t1\" TIME_SLOT_REF2=\"t2\">"
            "<ANNOTATION_VALUE>reach</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>\n"
            "<ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a3\" TIME_SLOT_REF1=\"t3\" TIME_SLOT_REF2=\"t4\">"
            "<ANNOTATION_VALUE>place</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>\n"
            "</TIER>\n<LINGUISTIC_TYPE LINGUISTIC_TYPE_ID=\"default\" TIME_ALIGNABLE=\"true\"/>\n</ANNOTATION_DOCUMENT>\n";
        auto tiers = parseEaf(xml, QStringLiteral("elan.eaf"));
        QVERIFY2(tiers, qPrintable(tiers.error()));
        auto track = eafTierTrack(*tiers, QStringLiteral("actions"), Rational{30, 1}, QStringLiteral("elan.eaf"));
        QVERIFY(track);
        compareSpans(*track, LabelTrack{{}, {{0, 30, QStringLiteral("reach"), {}}, {30, 90, QStringLiteral("grasp"), {}},
                                             {90, 90, QStringLiteral("place"), {}}}});
        // The 20 ms "place" is shorter than a frame: skipped and counted; the rest is a gap.
        TrackImportReport report;
        const AnnotationDocument doc = importTrack(*track, 100, {}, &report);
        QCOMPARE(report.spans, 3);
        QCOMPARE(report.emptySkipped, 1);
        QCOMPARE(report.gaps, 1);
        QCOMPARE(report.gapFrames, 10);
        QCOMPARE(doc.segments.size(), size_t(3));
        QCOMPARE(doc.segments[2].label, kUnlabelled);
    }

    void eafErrorsNameFileAndPlace_data()
    {
        QTest::addColumn<QByteArray>("xml");
        QTest::addColumn<QString>("expected");
        const QByteArray head = "<ANNOTATION_DOCUMENT AUTHOR=\"\" DATE=\"2026-01-01T00:00:00Z\" VERSION=\"3.0\">\n<HEADER/>\n";
        const QByteArray tierStart = "<TIER LINGUISTIC_TYPE_REF=\"d\" TIER_ID=\"actions\">\n";
        QTest::newRow("not xml") << QByteArray("<ANNOTATION_DOCUMENT><HEADER>") << QStringLiteral("bad.eaf:1: not well-formed XML");
        QTest::newRow("other root") << QByteArray("<html/>") << QStringLiteral("not an ELAN file (the root element is <html>");
        QTest::newRow("frames as units") << QByteArray("<ANNOTATION_DOCUMENT>\n<HEADER TIME_UNITS=\"PAL-frames\"/></ANNOTATION_DOCUMENT>")
                                         << QStringLiteral("bad.eaf:2: time units \"PAL-frames\" are not supported");
        QTest::newRow("missing slot") << head + "<TIME_ORDER><TIME_SLOT TIME_SLOT_ID=\"t1\" TIME_VALUE=\"0\"/></TIME_ORDER>\n" + tierStart +
                                             "<ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a1\" TIME_SLOT_REF1=\"t1\" TIME_SLOT_REF2=\"t9\">"
                                             "<ANNOTATION_VALUE>x</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION></TIER></ANNOTATION_DOCUMENT>"
                                      << QStringLiteral("bad.eaf:5: annotation a1 of tier \"actions\" refers to time slot \"t9\"");
        QTest::newRow("unaligned slot") << head + "<TIME_ORDER><TIME_SLOT TIME_SLOT_ID=\"t1\" TIME_VALUE=\"0\"/><TIME_SLOT TIME_SLOT_ID=\"t2\"/></TIME_ORDER>\n" +
                                               tierStart + "<ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a1\" TIME_SLOT_REF1=\"t1\" TIME_SLOT_REF2=\"t2\">"
                                               "<ANNOTATION_VALUE>x</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION></TIER></ANNOTATION_DOCUMENT>"
                                        << QStringLiteral("uses time slot t2, which has no time");
        QTest::newRow("backwards") << head + "<TIME_ORDER><TIME_SLOT TIME_SLOT_ID=\"t1\" TIME_VALUE=\"500\"/><TIME_SLOT TIME_SLOT_ID=\"t2\" TIME_VALUE=\"100\"/></TIME_ORDER>\n" +
                                          tierStart + "<ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a7\" TIME_SLOT_REF1=\"t1\" TIME_SLOT_REF2=\"t2\">"
                                          "<ANNOTATION_VALUE>x</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION></TIER></ANNOTATION_DOCUMENT>"
                                   << QStringLiteral("annotation a7 of tier \"actions\" ends (100 ms) before it starts (500 ms)");
        QTest::newRow("negative time") << head + "<TIME_ORDER><TIME_SLOT TIME_SLOT_ID=\"t1\" TIME_VALUE=\"-5\"/></TIME_ORDER></ANNOTATION_DOCUMENT>"
                                       << QStringLiteral("bad.eaf:3: time slot t1 has the time \"-5\"");
        QTest::newRow("empty") << QByteArray() << QStringLiteral("bad.eaf: empty file");
    }
    void eafErrorsNameFileAndPlace()
    {
        QFETCH(QByteArray, xml);
        QFETCH(QString, expected);
        auto tiers = parseEaf(xml, QStringLiteral("bad.eaf"));
        QVERIFY(!tiers);
        QVERIFY2(tiers.error().contains(expected), qPrintable(tiers.error()));
    }

    void eafTierChoiceIsChecked()
    {
        auto tiers = parseEaf(sampleEaf(Rational{30, 1}), QStringLiteral("s1.eaf"));
        QVERIFY(tiers);
        auto missing = eafTierTrack(*tiers, QStringLiteral("gt"), Rational{30, 1}, QStringLiteral("s1.eaf"));
        QVERIFY(!missing);
        QCOMPARE(missing.error(), QStringLiteral("s1.eaf: no tier \"gt\"; the file has \"ground truth\", \"mistakes\""));
        std::vector<EafTier> refs{EafTier{QStringLiteral("words"), {}, true}};
        auto ref = eafTierTrack(refs, QStringLiteral("words"), Rational{30, 1}, QStringLiteral("r.eaf"));
        QVERIFY(!ref);
        QVERIFY2(ref.error().contains(QStringLiteral("reference annotations")), qPrintable(ref.error()));
    }

    void trackBecomesAnAnnotation()
    {
        TrackImportOptions options;
        options.author = QStringLiteral("ann");
        options.time = QDateTime(QDate(2026, 12, 17), QTime(10, 0), Qt::UTC);
        TrackImportReport report;
        const AnnotationDocument doc = importTrack(sampleTrack(), 100, options, &report);
        QCOMPARE(doc.checkConsistency(), QString());
        QCOMPARE(doc.frameCount, 100);
        // reach, gap, grasp, grasp (kept apart: a repetition), place, gap at the end.
        QCOMPARE(doc.segments.size(), size_t(6));
        QCOMPARE(doc.segments[1].label, kUnlabelled);
        QCOMPARE(doc.segments[2].label, 1);
        QCOMPARE(doc.segments[3].label, 1);
        QCOMPARE(doc.segments[3].start, 40);
        QCOMPARE(doc.segments[0].source, Provenance::Import);
        QCOMPARE(doc.segments[0].author, QStringLiteral("ann"));
        QCOMPARE(doc.segments[0].time, options.time);
        QCOMPARE(report.gaps, 2);
        QCOMPARE(report.gapFrames, 2 + 10);
        QCOMPARE(doc.unlabelledFrames(), 12);
        QCOMPARE(report.toText(QStringLiteral("unlabelled frames")),
                 QStringLiteral("4 spans, 2 gaps (12 frames) filled with unlabelled frames"));

        options.gapLabel = 0;
        const AnnotationDocument filled = importTrack(sampleTrack(), 100, options);
        QCOMPARE(filled.unlabelledFrames(), 0);
        QCOMPARE(filled.segments[1].label, 0);
        QCOMPARE(filled.segments[1].source, Provenance::Import);

        // A track longer than the stream is cut at its end and said so.
        const AnnotationDocument cut = importTrack(sampleTrack(), 80, {}, &report);
        QCOMPARE(cut.checkConsistency(), QString());
        QCOMPARE(cut.segments.back().end, 80);
        QCOMPARE(report.clippedAtEnd, 1);
    }

    void badTracksAreRefused_data()
    {
        QTest::addColumn<QString>("label2");
        QTest::addColumn<int>("start2");
        QTest::addColumn<QString>("expected");
        QTest::newRow("unknown labels") << QStringLiteral("pour") << 20
                                        << QStringLiteral("in.eaf: tier \"t\" has labels that are not classes of the dataset: \"pour\" (first at second), \"stir\"");
        QTest::newRow("overlap") << QStringLiteral("grasp") << 5
                                 << QStringLiteral("in.eaf, second: the span of \"grasp\" (frames 5-30) overlaps the one before it (in.eaf, first, ending at frame 10)");
        QTest::newRow("past the end") << QStringLiteral("grasp") << 100
                                      << QStringLiteral("in.eaf, second: the span of \"grasp\" starts at frame 100, but stream s1 has 100 frames");
    }
    void badTracksAreRefused()
    {
        QFETCH(QString, label2);
        QFETCH(int, start2);
        QFETCH(QString, expected);
        LabelTrack track{QStringLiteral("t"), {{0, 10, QStringLiteral("reach"), QStringLiteral("first")},
                                               {start2, std::max(start2 + 10, 30), label2, QStringLiteral("second")}}};
        if (label2 == QLatin1String("pour"))
            track.spans.push_back({40, 50, QStringLiteral("stir"), {}});
        auto doc = documentFromTrack(track, QStringLiteral("in.eaf"), QStringLiteral("s1"), 100, threeClasses(), {}, nullptr);
        QVERIFY(!doc);
        QCOMPARE(doc.error(), expected);
    }

    void aTrackWithNothingToImportIsRefused()
    {
        // A header alone, or another export format read as a bare result list: no span at all.
        for (const LabelTrack &track : {LabelTrack{QStringLiteral("t"), {}}, LabelTrack{QStringLiteral("t"), {{5, 5, QStringLiteral("reach"), {}}}}}) {
            auto doc = documentFromTrack(track, QStringLiteral("x.json"), QStringLiteral("s1"), 100, threeClasses(), {}, nullptr);
            QVERIFY(!doc);
            QCOMPARE(doc.error(), QStringLiteral("x.json: tier \"t\" holds no labelled span to import"));
        }
        auto minFormat = parseLabelStudio("[{\"video\": \"/v/s1.mp4\", \"label\": [{\"start\": 0, \"end\": 2}]}]", QStringLiteral("min.json"));
        QVERIFY(minFormat);
        QVERIFY(!documentFromTrack(*minFormat, QStringLiteral("min.json"), QStringLiteral("s1"), 100, threeClasses(), {}, nullptr));
    }

    void extremeRatesAndTimesDoNotOverflow()
    {
        // 128-bit intermediate products; the frame of a huge time saturates instead of wrapping.
        QCOMPARE(frameToMs(std::numeric_limits<int>::max(), Rational{1, 1000000}), qint64(2147483647000000000LL)); // 2.1e18: near the 64-bit limit
        QCOMPARE(frameToMs(std::numeric_limits<int>::max(), Rational{1, 1000000000}), std::numeric_limits<qint64>::max());
        QCOMPARE(msToFrame(4294967295LL, Rational{1000, 1}), qint64(4294967295LL));
        const std::vector<EafTier> tiers{EafTier{QStringLiteral("t"), {{QStringLiteral("a1"), 0, 4294967295LL, QStringLiteral("reach")}}, false}};
        auto track = eafTierTrack(tiers, QStringLiteral("t"), Rational{1000, 1}, QStringLiteral("big.eaf"));
        QVERIFY(track);
        QCOMPARE(track->spans[0].end, std::numeric_limits<int>::max());
        QVERIFY(track->spans[0].end > track->spans[0].start);
    }

    void controlCharactersStayOutOfTheXml()
    {
        EafExport eaf;
        eaf.date = QDateTime(QDate(2026, 12, 17), QTime(9, 0), Qt::UTC);
        eaf.author = QStringLiteral("ann\x01");
        eaf.fps = Rational{30, 1};
        eaf.noteTiers = {LabelTrack{QStringLiteral("notes\x02"), {{0, 3, QStringLiteral("odd\x07 text <&> \"quoted\""), {}}}}};
        auto tiers = parseEaf(writeEaf(eaf), QStringLiteral("ctl.eaf"));
        QVERIFY2(tiers, qPrintable(tiers.error()));
        QCOMPARE(tiers->at(0).id, QStringLiteral("notes"));
        QCOMPARE(tiers->at(0).annotations.at(0).value, QStringLiteral("odd text <&> \"quoted\""));
    }

    void mistakesAreCutToTheStream()
    {
        Mistake before, inside, after;
        before.type = inside.type = after.type = QStringLiteral("repeated_action");
        before.start = 0, before.end = 3;    // before a view that starts 3 frames later
        inside.start = 10, inside.end = 200; // runs past its end
        after.start = 500, after.end = 510;
        const LabelTrack track = mistakeTrack(QStringLiteral("m"), {after, inside, before}, 3, 100);
        QCOMPARE(track.spans.size(), size_t(1));
        QCOMPARE(track.spans[0].start, 7);
        QCOMPARE(track.spans[0].end, 100);
    }

    void csvRoundTrip()
    {
        LabelTrack track = sampleTrack();
        track.spans[1].label = QStringLiteral("grasp, \"firmly\"");
        const QByteArray csv = writeTrackCsv(track);
        QVERIFY(csv.startsWith("start_frame,end_frame,label\n0,10,reach\n12,40,\"grasp, \"\"firmly\"\"\"\n"));
        auto back = parseTrackCsv(csv, QStringLiteral("t.csv"));
        QVERIFY2(back, qPrintable(back.error()));
        compareSpans(*back, track);
        QCOMPARE(back->spans[1].where, QStringLiteral("line 3"));
        // Columns in another order, CRLF, rows out of order.
        auto other = parseTrackCsv("label,start_frame,end_frame\r\nplace,20,30\r\nreach,0,20\r\n", QStringLiteral("o.csv"));
        QVERIFY(other);
        compareSpans(*other, LabelTrack{{}, {{0, 20, QStringLiteral("reach"), {}}, {20, 30, QStringLiteral("place"), {}}}});
    }

    void csvErrorsNameFileAndLine_data()
    {
        QTest::addColumn<QByteArray>("csv");
        QTest::addColumn<QString>("expected");
        QTest::newRow("header") << QByteArray("start,end,label\n0,1,a\n") << QStringLiteral("t.csv:1: the header is \"start,end,label\"");
        QTest::newRow("negative") << QByteArray("start_frame,end_frame,label\n0,5,a\n-1,5,b\n") << QStringLiteral("t.csv:3: start_frame \"-1\" is not a frame number");
        QTest::newRow("fraction") << QByteArray("start_frame,end_frame,label\n0,5.5,a\n") << QStringLiteral("t.csv:2: end_frame \"5.5\" is not a frame number");
        QTest::newRow("backwards") << QByteArray("start_frame,end_frame,label\n9,5,a\n") << QStringLiteral("t.csv:2: end_frame 5 is before start_frame 9");
        QTest::newRow("short row") << QByteArray("start_frame,end_frame,label\n9,12\n") << QStringLiteral("t.csv:2: 2 fields");
        QTest::newRow("no label") << QByteArray("start_frame,end_frame,label\n9,12, \n") << QStringLiteral("t.csv:2: the label is empty");
        QTest::newRow("empty") << QByteArray() << QStringLiteral("t.csv: empty file");
    }
    void csvErrorsNameFileAndLine()
    {
        QFETCH(QByteArray, csv);
        QFETCH(QString, expected);
        auto track = parseTrackCsv(csv, QStringLiteral("t.csv"));
        QVERIFY(!track);
        QVERIFY2(track.error().startsWith(expected), qPrintable(track.error()));
    }

    void labelStudioRoundTrip()
    {
        const QByteArray json = writeLabelStudioTasks(sampleTrack(), QStringLiteral("file:///v/s1.mp4"));
        const QJsonArray tasks = QJsonDocument::fromJson(json).array();
        QCOMPARE(tasks.size(), 1);
        const QJsonObject first = tasks[0].toObject()[QStringLiteral("annotations")].toArray()[0].toObject()[QStringLiteral("result")]
                                      .toArray()[0].toObject();
        QCOMPARE(first[QStringLiteral("type")].toString(), QStringLiteral("timelinelabels"));
        // Frames from 1, end inclusive: [0, 10) is 1..10.
        QCOMPARE(first[QStringLiteral("value")].toObject()[QStringLiteral("ranges")].toArray()[0].toObject()[QStringLiteral("start")].toInt(), 1);
        QCOMPARE(first[QStringLiteral("value")].toObject()[QStringLiteral("ranges")].toArray()[0].toObject()[QStringLiteral("end")].toInt(), 10);
        QCOMPARE(tasks[0].toObject()[QStringLiteral("data")].toObject()[QStringLiteral("video")].toString(), QStringLiteral("file:///v/s1.mp4"));
        auto back = parseLabelStudio(json, QStringLiteral("ls.json"));
        QVERIFY2(back, qPrintable(back.error()));
        compareSpans(*back, sampleTrack());
    }

    void labelStudioExportsOfEveryShape()
    {
        const QByteArray result = "[{\"type\": \"choices\", \"value\": {\"choices\": [\"ok\"]}},"
                                  " {\"type\": \"timelinelabels\", \"value\": {\"ranges\": [{\"start\": 31, \"end\": 60}, {\"start\": 1, \"end\": 30}],"
                                  " \"timelinelabels\": [\"grasp\"]}}]";
        const QByteArray annotation = "{\"id\": 7, \"completed_by\": 2, \"result\": " + result + "}";
        const QByteArray cancelled = "{\"id\": 6, \"was_cancelled\": true, \"result\": []}";
        const LabelTrack want{{}, {{0, 30, QStringLiteral("grasp"), {}}, {30, 60, QStringLiteral("grasp"), {}}}};
        for (const QByteArray &file : {result, annotation, "{\"data\": {}, \"annotations\": [" + cancelled + "," + annotation + "]}",
                                       "[{\"data\": {\"video\": \"a.mp4\"}, \"annotations\": []}, {\"data\": {\"video\": \"b.mp4\"}, \"annotations\": [" + annotation + "]}]"}) {
            auto track = parseLabelStudio(file, QStringLiteral("ls.json"));
            QVERIFY2(track, qPrintable(track.error()));
            compareSpans(*track, want);
        }
        // Two tasks with annotations, two annotators: a choice is needed, and named.
        const QByteArray two = "[{\"data\": {\"video\": \"a.mp4\"}, \"annotations\": [" + annotation + "]}, {\"data\": {\"video\": \"b.mp4\"}, \"annotations\": [" +
                               annotation + "," + annotation + "]}]";
        auto ambiguous = parseLabelStudio(two, QStringLiteral("ls.json"));
        QVERIFY(!ambiguous);
        QCOMPARE(ambiguous.error(), QStringLiteral("ls.json: 2 tasks have annotations; choose one by its index: 0 (a.mp4), 1 (b.mp4)"));
        auto annotators = parseLabelStudio(two, QStringLiteral("ls.json"), LabelStudioChoice{1, -1, {}});
        QVERIFY(!annotators);
        QVERIFY2(annotators.error().startsWith(QStringLiteral("ls.json: [1] has 2 annotations; choose one by its index: 0 (id 7, by 2)")),
                 qPrintable(annotators.error()));
        QVERIFY(parseLabelStudio(two, QStringLiteral("ls.json"), LabelStudioChoice{1, 1, {}}));
        // A project export: the task whose video is the stream's is meant.
        auto byVideo = parseLabelStudio(two, QStringLiteral("ls.json"), LabelStudioChoice{-1, 0, {QStringLiteral("a.mp4"), QStringLiteral("s_a")}});
        QVERIFY2(byVideo, qPrintable(byVideo.error()));
        QVERIFY(!parseLabelStudio(two, QStringLiteral("ls.json"), LabelStudioChoice{-1, 0, {QStringLiteral("c.mp4")}}));
    }

    void labelStudioErrorsNameThePath_data()
    {
        QTest::addColumn<QByteArray>("json");
        QTest::addColumn<QString>("expected");
        QTest::newRow("not json") << QByteArray("[{") << QStringLiteral("ls.json: not JSON at byte");
        QTest::newRow("two labels") << QByteArray("{\"result\": [{\"value\": {\"ranges\": [], \"timelinelabels\": [\"a\", \"b\"]}}]}")
                                    << QStringLiteral("ls.json: .result[0].value.timelinelabels holds 2 labels, expected one");
        QTest::newRow("frame 0") << QByteArray("[{\"value\": {\"ranges\": [{\"start\": 0, \"end\": 3}], \"timelinelabels\": [\"a\"]}}]")
                                 << QStringLiteral("ls.json: [0].value.ranges[0] is 0-3, expected whole frame numbers from 1");
        QTest::newRow("seconds") << QByteArray("[{\"value\": {\"ranges\": [{\"start\": 1.5, \"end\": 3}], \"timelinelabels\": [\"a\"]}}]")
                                 << QStringLiteral("ls.json: [0].value.ranges[0] is 1.5-3");
        QTest::newRow("nothing") << QByteArray("{\"x\": 1}") << QStringLiteral("ls.json: not a Label Studio export");
    }
    void labelStudioErrorsNameThePath()
    {
        QFETCH(QByteArray, json);
        QFETCH(QString, expected);
        auto track = parseLabelStudio(json, QStringLiteral("ls.json"));
        QVERIFY(!track);
        QVERIFY2(track.error().startsWith(expected), qPrintable(track.error()));
    }

    void streamTracksImportIntoTheAnnotation()
    {
        QTemporaryDir dir;
        const QStringList frames = framesOf({{10, QStringLiteral("reach")}, {20, QStringLiteral("grasp")}, {5, QStringLiteral("place")}});
        writeTinyDataset(dir.path(), frames);
        auto ds = Dataset::open(dir.path());
        QVERIFY2(ds, qPrintable(ds.error()));
        const StreamRef ref = ds->find(QStringLiteral("s1"));
        auto tracks = collectStreamTracks(*ds, ref, {QStringLiteral("gt")}, QString());
        QVERIFY2(tracks, qPrintable(tracks.error()));
        compareSpans(tracks->classTiers.at(0), LabelTrack{{}, {{0, 10, QStringLiteral("reach"), {}}, {10, 30, QStringLiteral("grasp"), {}},
                                                                {30, 35, QStringLiteral("place"), {}}}});
        auto needsPred = collectStreamTracks(*ds, ref, {QStringLiteral("pred")}, QString());
        QVERIFY(!needsPred);
        auto noPred = collectStreamTracks(*ds, ref, {QStringLiteral("pred")}, dir.path() + QStringLiteral("/nowhere"));
        QVERIFY(!noPred);
        QVERIFY2(noPred.error().contains(QStringLiteral("s1.txt")), qPrintable(noPred.error()));

        // Import a reviewed track: written as the annotation document, the label file untouched.
        TrackImportRequest request;
        request.fileName = QStringLiteral("review.csv");
        request.track = LabelTrack{QStringLiteral("t"), {{0, 15, QStringLiteral("reach"), {}}, {15, 35, QStringLiteral("place"), {}}}};
        auto report = importStreamTrack(*ds, ref, request);
        QVERIFY2(report, qPrintable(report.error()));
        auto doc = AnnotationDocument::load(ds->annotationPath(ref), ds->vocabulary);
        QVERIFY2(doc, qPrintable(doc.error()));
        QCOMPARE(doc->labels().size(), size_t(35));
        QCOMPARE(doc->labels()[14], 0);
        QCOMPARE(doc->labels()[15], 2);
        QCOMPARE(ds->annotationStatus(ref), AnnotationStatus::Draft);
        auto gtFile = readLabelFile(dir.path() + QStringLiteral("/groundTruth/s1.txt"), ds->vocabulary);
        QVERIFY(gtFile);
        QCOMPARE(gtFile->size(), size_t(35));
        QCOMPARE((*gtFile)[14], 1);

        // A second import does not overwrite the document unless asked; with --replace the
        // mistakes a reviewer confirmed stay.
        doc->mistakes.push_back({QStringLiteral("repeated_action"), QStringLiteral("grasp"), 3, 9, QStringLiteral("twice"),
                                 QStringLiteral("ann"), QDateTime(QDate(2026, 1, 2), QTime(3, 4), Qt::UTC)});
        QVERIFY(doc->save(ds->annotationPath(ref), ds->vocabulary));
        auto refused = importStreamTrack(*ds, ref, request);
        QVERIFY(!refused);
        QVERIFY2(refused.error().contains(QStringLiteral("already has an annotation document")), qPrintable(refused.error()));
        request.replace = true;
        request.track.spans[0].label = QStringLiteral("grasp");
        QVERIFY(importStreamTrack(*ds, ref, request));
        auto replaced = AnnotationDocument::load(ds->annotationPath(ref), ds->vocabulary);
        QVERIFY(replaced);
        QCOMPARE(replaced->labels()[0], 1);
        QCOMPARE(replaced->mistakes.size(), size_t(1));
        // The gt track now comes from the annotation document.
        auto after = collectStreamTracks(*ds, ref, {QStringLiteral("gt"), QStringLiteral("mistakes")}, QString());
        QVERIFY2(after, qPrintable(after.error()));
        QCOMPARE(after->classTiers.at(0).spans.at(0).label, QStringLiteral("grasp"));
        QCOMPARE(after->noteTiers.at(0).spans.size(), size_t(1));
        QCOMPARE(after->noteTiers.at(0).spans[0].label, QStringLiteral("repeated_action: grasp"));
    }

    void gteaGroundTruthRoundTripsThroughEveryFormat()
    {
        XTAS_REQUIRE_GTEA(gtea);
        auto ds = Dataset::open(gtea);
        QVERIFY2(ds, qPrintable(ds.error()));
        QCOMPARE(ds->streamCount(), 28);
        for (const Rational &fps : {Rational{15, 1}, Rational{30000, 1001}}) {
            for (const StreamRef ref : ds->allStreams()) {
                const QString name = ds->stream(ref).name;
                auto labels = ds->loadLabels(ref);
                QVERIFY(labels);
                const LabelTrack track = trackFromLabels(QStringLiteral("gt"), *labels, ds->vocabulary);
                EafExport eaf;
                eaf.fps = fps;
                eaf.vocabulary = ds->vocabulary;
                eaf.classTiers = {track};
                auto tiers = parseEaf(writeEaf(eaf), name);
                QVERIFY2(tiers, qPrintable(tiers.error()));
                auto fromEaf = eafTierTrack(*tiers, QStringLiteral("gt"), fps, name);
                QVERIFY(fromEaf);
                auto fromCsv = parseTrackCsv(writeTrackCsv(track), name);
                QVERIFY(fromCsv);
                auto fromStudio = parseLabelStudio(writeLabelStudioTasks(track, name), name);
                QVERIFY(fromStudio);
                for (const LabelTrack &back : {*fromEaf, *fromCsv, *fromStudio}) {
                    TrackImportReport report;
                    auto doc = documentFromTrack(back, name, name, int(labels->size()), ds->vocabulary, {}, &report);
                    QVERIFY2(doc, qPrintable(doc.error()));
                    QCOMPARE(doc->labels(), *labels);
                    QCOMPARE(report.gaps, 0);
                }
            }
        }
    }

    void aBadImportLeavesTheDocumentAsItWas()
    {
        QTemporaryDir dir;
        writeTinyDataset(dir.path(), framesOf({{10, QStringLiteral("reach")}}));
        auto ds = Dataset::open(dir.path());
        QVERIFY(ds);
        const StreamRef ref = ds->find(QStringLiteral("s1"));
        TrackImportRequest request;
        request.fileName = QStringLiteral("x.csv");
        request.track = LabelTrack{QStringLiteral("t"), {{0, 5, QStringLiteral("pour"), {}}}};
        auto report = importStreamTrack(*ds, ref, request);
        QVERIFY(!report);
        QVERIFY(!QFileInfo::exists(ds->annotationPath(ref)));
    }
};

QTEST_GUILESS_MAIN(TestInterchange)
#include "test_interchange.moc"
