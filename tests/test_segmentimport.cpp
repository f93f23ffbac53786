// Importing CSV segment files: the CSV reader, Assembly101's quirks, the dataset folder it writes,
// extending an earlier import, and bad input that names file and line and writes nothing.
#include "data/dataset.h"
#include "data/labelfile.h"
#include "data/segmentcsvimport.h"
#include "data/splitbundle.h"
#include "data/validator.h"
#include "intent/mistake.h"
#include "testutil.h"

#include <QDirIterator>
#include <QJsonArray>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QtTest>

#include <map>

using namespace xtas;

namespace {

const QStringList kAssemblyColumns{QStringLiteral("start"), QStringLiteral("end"),   QStringLiteral("verb"),
                                   QStringLiteral("this"),  QStringLiteral("that"),  QStringLiteral("label"),
                                   QStringLiteral("remark")};

// Header-less, CRLF, 6- and 7-field rows, a blank line, a 0-frame segment, an overlap that is
// clipped and one that leaves nothing, gaps (one before the first segment), quoted fields with a
// comma (before the label column, so a wrong split would shift the label) and with quotes.
const QByteArray kAssemblyCsv =
    "10,40,pick up,wheel,,pick up wheel,correct\r\n"                 // 1: gap 0-10, then 10-40
    "40,70,attach,wheel,chassis,attach wheel to chassis,mistake\r\n" // 2
    "\r\n"                                                           // 3: blank
    "70,70,detach,wheel,chassis,detach wheel,correct\r\n"            // 4: 0 frames
    "65,90,detach,wheel,chassis,detach wheel,correction\r\n"         // 5: clipped to 70-90
    "80,85,screw,\"screw, small\",,tighten screw,mistake\r\n"        // 6: inside 70-90: skipped
    "100,130,screw,\"screw, \"\"small\"\"\",chassis, \"screw  screw\" ,mistake\r\n" // 7: gap 90-100
    "130,150,inspect,car,,inspect car\r\n";                          // 8: 6 fields

QStringList expectedAssemblyFrames()
{
    QStringList frames;
    const auto add = [&](int n, const QString &label) {
        for (int i = 0; i < n; ++i)
            frames.append(label);
    };
    add(10, QStringLiteral("background"));
    add(30, QStringLiteral("pick-up-wheel"));
    add(30, QStringLiteral("attach-wheel-to-chassis"));
    add(20, QStringLiteral("detach-wheel"));
    add(10, QStringLiteral("background"));
    add(30, QStringLiteral("screw-screw"));
    add(20, QStringLiteral("inspect-car"));
    return frames;
}

SegmentCsvOptions assemblyOptions()
{
    SegmentCsvOptions o;
    o.columns = kAssemblyColumns;
    o.labelColumns = {QStringLiteral("label")};
    o.mistakeColumn = QStringLiteral("remark");
    o.mistakeValues = {QStringLiteral("mistake"), QStringLiteral("correction")};
    return o;
}

SegmentImportRequest request(const QStringList &files, const QString &out, const QString &split)
{
    SegmentImportRequest r;
    r.files = files;
    r.outDir = out;
    r.split = split;
    r.fps = {30, 1};
    r.csv = assemblyOptions();
    return r;
}

QString writeCsv(const QTemporaryDir &dir, const QString &name, const QByteArray &bytes)
{
    const QString path = dir.filePath(name);
    xtas::test::writeFile(path, bytes);
    return path;
}

QStringList frameNames(const FrameLabels &labels, const Vocabulary &vocabulary)
{
    QStringList out;
    for (int id : labels)
        out.append(vocabulary.name(id));
    return out;
}

// Every file under `dir` with its bytes; "absent" when the folder does not exist.
std::map<QString, QByteArray> snapshot(const QString &dir)
{
    std::map<QString, QByteArray> out;
    if (!QFileInfo::exists(dir)) {
        out[QStringLiteral("<absent>")] = QByteArray();
        return out;
    }
    QDirIterator it(dir, QDir::Files | QDir::Dirs | QDir::NoDotAndDotDot | QDir::Hidden, QDirIterator::Subdirectories);
    while (it.hasNext()) {
        const QString path = it.next();
        const QString rel = QDir(dir).relativeFilePath(path);
        out[rel] = QFileInfo(path).isDir() ? QByteArray("<dir>") : xtas::test::readFile(path);
    }
    return out;
}

QJsonObject mistake(int frame, int end, const char *type, const char *label)
{
    return {{QStringLiteral("frame"), frame}, {QStringLiteral("end"), end},
            {QStringLiteral("type"), QLatin1String(type)}, {QStringLiteral("label"), QLatin1String(label)}};
}

} // namespace

class TestSegmentImport : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void csvRecords()
    {
        const QByteArray text = "\xEF\xBB\xBF" "a, \"b, c\" ,\"say \"\"hi\"\"\"\r\n"
                                "\r\n"
                                "   \n"
                                "\"two\nlines\",x\n"
                                ",,\n"
                                "last";
        auto records = parseCsv(text, QStringLiteral("f.csv"));
        QVERIFY2(records.ok(), qPrintable(records.error()));
        QCOMPARE(records->size(), std::size_t(4));
        QCOMPARE((*records)[0].line, 1);
        QCOMPARE((*records)[0].fields, (QStringList{QStringLiteral("a"), QStringLiteral("b, c "), QStringLiteral("say \"hi\"")}));
        QCOMPARE((*records)[1].line, 4);
        QCOMPARE((*records)[1].fields, (QStringList{QStringLiteral("two\nlines"), QStringLiteral("x")}));
        QCOMPARE((*records)[2].line, 6);
        QCOMPARE((*records)[2].fields, (QStringList{QString(), QString(), QString()}));
        QCOMPARE((*records)[3].line, 7);
        QCOMPARE((*records)[3].fields, QStringList{QStringLiteral("last")});

        auto open = parseCsv("1,2\n3,\"never closed\n4,5\n", QStringLiteral("f.csv"));
        QVERIFY(!open.ok());
        QVERIFY2(open.error().startsWith(QStringLiteral("f.csv:2: ")), qPrintable(open.error()));
    }

    void labelsJoinColumns()
    {
        QCOMPARE(segmentLabel({QStringLiteral("pick up"), QStringLiteral(" screw  driver ")}), QStringLiteral("pick-up_screw-driver"));
        QCOMPARE(segmentLabel({QStringLiteral("take")}), QStringLiteral("take"));
        QCOMPARE(segmentLabel({QStringLiteral("take"), QString()}), QStringLiteral("take_"));
    }

    void assembly101File()
    {
        auto s = parseSegmentCsv(kAssemblyCsv, QStringLiteral("rec.csv"), QStringLiteral("rec"), assemblyOptions());
        QVERIFY2(s.ok(), qPrintable(s.error()));
        QCOMPARE(s->name, QStringLiteral("rec"));
        QCOMPARE(s->frames, 150);
        QStringList frames;
        int covered = 0;
        for (const ImportedSegment &seg : s->segments) {
            QCOMPARE(seg.start, covered); // a tiling, in order
            QVERIFY(seg.end > seg.start);
            for (int t = seg.start; t < seg.end; ++t)
                frames.append(seg.label);
            covered = seg.end;
        }
        QCOMPARE(frames, expectedAssemblyFrames());

        const SegmentImportCounts &c = s->counts;
        QCOMPARE(c.files, 1);
        QCOMPARE(c.rows, 7);
        QCOMPARE(c.segments, 5);
        QCOMPARE(c.frames, 150);
        QCOMPARE(c.emptySkipped, 1);
        QCOMPARE(c.overlapsClipped, 1);
        QCOMPARE(c.overlapsSkipped, 1);
        QCOMPARE(c.gaps, 2);
        QCOMPARE(c.gapFrames, 20);
        QCOMPARE(c.shortRows, 1);
        QCOMPARE(c.longRows, 0);
        QCOMPARE(c.mistakes, 3);
        QCOMPARE(c.mistakesSkipped, 1);
        QCOMPARE(s->mistakes, (QJsonArray{mistake(40, 70, "mistake", "attach-wheel-to-chassis"),
                                          mistake(70, 90, "correction", "detach-wheel"),
                                          mistake(100, 130, "mistake", "screw-screw")}));
        QVERIFY2(c.toText().contains(QStringLiteral("gaps filled with background: 2 (20 frames)")), qPrintable(c.toText()));

        // Without a mistake column the same file gives no mistakes.
        SegmentCsvOptions plain = assemblyOptions();
        plain.mistakeColumn.clear();
        auto p = parseSegmentCsv(kAssemblyCsv, QStringLiteral("rec.csv"), QStringLiteral("rec"), plain);
        QVERIFY2(p.ok(), qPrintable(p.error()));
        QVERIFY(p->mistakes.isEmpty());
        QCOMPARE(p->counts.mistakes, 0);
    }

    void headedFile()
    {
        // Header names the columns in its own order; label from two columns; a custom background.
        const QByteArray csv = "Label,Hand,begin,finish,extra\n"
                               "pick,left,0,30,\n"
                               "\"place it\",right,30,60\n"
                               "pick,left,70,80,x,surplus\n";
        SegmentCsvOptions o;
        o.startColumn = QStringLiteral("begin");
        o.endColumn = QStringLiteral("finish");
        o.labelColumns = {QStringLiteral("Label"), QStringLiteral("Hand")};
        o.background = QStringLiteral("idle");
        auto s = parseSegmentCsv(csv, QStringLiteral("h.csv"), QStringLiteral("h"), o);
        QVERIFY2(s.ok(), qPrintable(s.error()));
        QCOMPARE(s->frames, 80);
        QCOMPARE(int(s->segments.size()), 4);
        QCOMPARE(s->segments[0].label, QStringLiteral("pick_left"));
        QCOMPARE(s->segments[1].label, QStringLiteral("place-it_right"));
        QCOMPARE(s->segments[2].label, QStringLiteral("idle"));
        QCOMPARE(s->segments[2].start, 60);
        QCOMPARE(s->segments[2].end, 70);
        QCOMPARE(s->segments[3].label, QStringLiteral("pick_left"));
        QCOMPARE(s->counts.rows, 3);
        QCOMPARE(s->counts.shortRows, 1);
        QCOMPARE(s->counts.longRows, 1);
        QCOMPARE(s->counts.gaps, 1);
    }

    void importWritesADataset()
    {
        QTemporaryDir dir;
        const QString csv = writeCsv(dir, QStringLiteral("nusar-2021_9011.csv"), kAssemblyCsv);
        const QString out = dir.filePath(QStringLiteral("ds"));
        SegmentImportRequest r = request({csv}, out, QStringLiteral("train"));
        r.fps = {30000, 1001};
        auto import = importSegments(r);
        QVERIFY2(import.ok(), qPrintable(import.error()));

        auto ds = Dataset::open(out);
        QVERIFY2(ds.ok(), qPrintable(ds.error()));
        QCOMPARE(ds->vocabulary.names(), (QStringList{QStringLiteral("background"), QStringLiteral("pick-up-wheel"),
                                                      QStringLiteral("attach-wheel-to-chassis"), QStringLiteral("detach-wheel"),
                                                      QStringLiteral("screw-screw"), QStringLiteral("inspect-car")}));
        QCOMPARE(ds->vocabulary.background(), QStringList{QStringLiteral("background")});
        QCOMPARE(xtas::test::readFile(out + QStringLiteral("/mapping.txt")),
                 QByteArray("0 background\n1 pick-up-wheel\n2 attach-wheel-to-chassis\n3 detach-wheel\n4 screw-screw\n5 inspect-car\n"));
        QCOMPARE(int(ds->demonstrations.size()), 1);
        const Demonstration &d = ds->demonstrations.front();
        QCOMPARE(d.id, QStringLiteral("nusar-2021_9011"));
        QCOMPARE(d.domain, Domain::Hand);
        QCOMPARE(int(d.streams.size()), 1);
        const StreamInfo &s = d.streams.front();
        QCOMPARE(s.name, QStringLiteral("nusar-2021_9011"));
        QCOMPARE(s.labels, QStringLiteral("groundTruth/nusar-2021_9011.txt"));
        QVERIFY(s.features.isEmpty());
        QVERIFY(s.video.isEmpty());
        QCOMPARE(s.fps.num, qint64(30000));
        QCOMPARE(s.fps.den, qint64(1001));
        QCOMPARE(s.frames, 150);
        QCOMPARE(s.splits, QStringList{QStringLiteral("train")});

        auto labels = ds->loadLabels(ds->find(s.name));
        QVERIFY2(labels.ok(), qPrintable(labels.error()));
        QCOMPARE(frameNames(*labels, ds->vocabulary), expectedAssemblyFrames());
        const QByteArray text = xtas::test::readFile(out + QStringLiteral("/groundTruth/nusar-2021_9011.txt"));
        QCOMPARE(text, (expectedAssemblyFrames().join(QLatin1Char('\n')) + QLatin1Char('\n')).toUtf8());

        QCOMPARE(d.notes.value(QStringLiteral("mistakes")).toArray(),
                 (QJsonArray{mistake(40, 70, "mistake", "attach-wheel-to-chassis"), mistake(70, 90, "correction", "detach-wheel"),
                             mistake(100, 130, "mistake", "screw-screw")}));
        // The mistake-detection code reads them as truth.
        QVERIFY(hasMistakeTruth(*ds));
        auto truth = truthMistakes(*ds, 0);
        QVERIFY2(truth.ok(), qPrintable(truth.error()));
        QCOMPARE(int(truth->size()), 3);
        QCOMPARE((*truth)[1].type, QStringLiteral("correction"));
        QCOMPARE((*truth)[1].start, 70);
        QCOMPARE((*truth)[1].end, 90);
        QCOMPARE((*truth)[1].action, QStringLiteral("detach-wheel"));

        auto bundle = readSplitBundle(out + QStringLiteral("/splits/train.bundle"));
        QVERIFY2(bundle.ok(), qPrintable(bundle.error()));
        QCOMPARE(*bundle, QStringList{QStringLiteral("nusar-2021_9011")});

        const ValidationReport report = validateDataset(out);
        QVERIFY2(report.errorCount() == 0, qPrintable(report.toText()));
    }

    void secondImportExtendsTheMapping()
    {
        QTemporaryDir dir;
        const QString out = dir.filePath(QStringLiteral("ds"));
        const QString train = writeCsv(dir, QStringLiteral("a.csv"), kAssemblyCsv);
        auto first = importSegments(request({train}, out, QStringLiteral("train")));
        QVERIFY2(first.ok(), qPrintable(first.error()));
        const QByteArray firstMapping = xtas::test::readFile(out + QStringLiteral("/mapping.txt"));
        const QByteArray firstLabels = xtas::test::readFile(out + QStringLiteral("/groundTruth/a.txt"));

        // New labels (and old ones in another order), no gap: background is not met again.
        const QString test1 = writeCsv(dir, QStringLiteral("b.csv"),
                                       "0,20,x,y,z,inspect car,\n20,50,x,y,z,flip car,mistake\n50,60,x,y,z,pick up wheel,\n");
        const QString test2 = writeCsv(dir, QStringLiteral("c.csv"), "0,5,x,y,z,wave,\n5,9,x,y,z,flip car,\n");
        auto second = importSegments(request({test1, test2}, out, QStringLiteral("test")));
        QVERIFY2(second.ok(), qPrintable(second.error()));
        QCOMPARE(second->newLabels, (QStringList{QStringLiteral("flip-car"), QStringLiteral("wave")}));

        auto ds = Dataset::open(out);
        QVERIFY2(ds.ok(), qPrintable(ds.error()));
        const QByteArray mapping = xtas::test::readFile(out + QStringLiteral("/mapping.txt"));
        QVERIFY(mapping.startsWith(firstMapping));
        QCOMPARE(mapping, firstMapping + "6 flip-car\n7 wave\n");
        QCOMPARE(xtas::test::readFile(out + QStringLiteral("/groundTruth/a.txt")), firstLabels);
        QCOMPARE(ds->splitNames(), (QStringList{QStringLiteral("test"), QStringLiteral("train")}));
        QCOMPARE(int(ds->streamsInSplit(QStringLiteral("train")).size()), 1);
        QCOMPARE(int(ds->streamsInSplit(QStringLiteral("test")).size()), 2);
        QCOMPARE(ds->stream(ds->streamsInSplit(QStringLiteral("train")).front()).name, QStringLiteral("a"));
        QCOMPARE(ds->vocabulary.background(), QStringList{QStringLiteral("background")});

        auto a = ds->loadLabels(ds->find(QStringLiteral("a")));
        QVERIFY2(a.ok(), qPrintable(a.error()));
        QCOMPARE(frameNames(*a, ds->vocabulary), expectedAssemblyFrames());
        auto b = ds->loadLabels(ds->find(QStringLiteral("b")));
        QVERIFY2(b.ok(), qPrintable(b.error()));
        QCOMPARE(int(b->size()), 60);
        QCOMPARE(b->at(0), ds->vocabulary.id(QStringLiteral("inspect-car")));
        QCOMPARE(b->at(0), 5); // the id the first import gave it
        QCOMPARE(b->at(20), 6);
        QCOMPARE(b->at(59), 1);
        const Demonstration &demoB = ds->demonstration(ds->find(QStringLiteral("b")));
        QCOMPARE(demoB.notes.value(QStringLiteral("mistakes")).toArray(), QJsonArray{mistake(20, 50, "mistake", "flip-car")});
        const Demonstration &demoC = ds->demonstration(ds->find(QStringLiteral("c")));
        // Imported with a mistake column and none found: known to be correct.
        QVERIFY(demoC.notes.value(QStringLiteral("mistakes")).isArray());
        QVERIFY(demoC.notes.value(QStringLiteral("mistakes")).toArray().isEmpty());
        auto testBundle = readSplitBundle(out + QStringLiteral("/splits/test.bundle"));
        QVERIFY2(testBundle.ok(), qPrintable(testBundle.error()));
        QCOMPARE(*testBundle, (QStringList{QStringLiteral("b"), QStringLiteral("c")}));
        QVERIFY(QFileInfo::exists(out + QStringLiteral("/splits/train.bundle")));
        const ValidationReport report = validateDataset(out);
        QVERIFY2(report.errorCount() == 0, qPrintable(report.toText()));

        // The same stream again: an error naming it, and the folder stays as it is.
        const auto before = snapshot(out);
        const QString again = writeCsv(dir, QStringLiteral("other/b.csv"), "0,10,x,y,z,new label,\n");
        const QString fresh = writeCsv(dir, QStringLiteral("d.csv"), "0,10,x,y,z,brand new,\n");
        auto duplicate = importSegments(request({fresh, again}, out, QStringLiteral("val")));
        QVERIFY(!duplicate.ok());
        QVERIFY2(duplicate.error().contains(QStringLiteral("\"b\" is already in the dataset")), qPrintable(duplicate.error()));
        QVERIFY(before == snapshot(out));
        auto twice = importSegments(request({fresh, fresh}, out, QStringLiteral("val")));
        QVERIFY(!twice.ok());
        QVERIFY2(twice.error().contains(QStringLiteral("\"d\"")), qPrintable(twice.error()));
        QVERIFY(before == snapshot(out));
    }

    void badInputNamesFileAndLine_data()
    {
        QTest::addColumn<QByteArray>("csv");
        QTest::addColumn<bool>("headed");
        QTest::addColumn<QString>("where");
        QTest::addColumn<QString>("what");
        QTest::newRow("non-numeric frame") << QByteArray("0,10,a,b,c,one,\r\n10,2x0,a,b,c,two,\r\n") << false
                                           << QStringLiteral(":2: ") << QStringLiteral("\"2x0\" in column \"end\" is not a frame number");
        QTest::newRow("fractional frame") << QByteArray("0,10.5,a,b,c,one,\n") << false << QStringLiteral(":1: ")
                                          << QStringLiteral("not a frame number");
        QTest::newRow("negative frame") << QByteArray("0,10,a,b,c,one,\n-5,20,a,b,c,one,\n") << false << QStringLiteral(":2: ")
                                        << QStringLiteral("not a frame number");
        QTest::newRow("too few columns") << QByteArray("0,10,a,b,c,one,\n10,20,a,b\n") << false << QStringLiteral(":2: ")
                                         << QStringLiteral("too few to reach the label column \"label\"");
        QTest::newRow("missing label column") << QByteArray("start,end,verb\n0,10,a\n") << true << QStringLiteral(":1: ")
                                              << QStringLiteral("the label column \"label\" is not in the header");
        QTest::newRow("end before start") << QByteArray("0,10,a,b,c,one,\n\n30,20,a,b,c,two,\n") << false << QStringLiteral(":3: ")
                                          << QStringLiteral("ends (20) before it starts (30)");
        QTest::newRow("empty label") << QByteArray("0,10,a,b,c,,\n") << false << QStringLiteral(":1: ")
                                     << QStringLiteral("the label is empty");
        QTest::newRow("open quote") << QByteArray("0,10,a,b,c,one,\n10,20,\"a,b,c,two,\n") << false << QStringLiteral(":2: ")
                                    << QStringLiteral("quoted field is not closed");
    }

    void badInputNamesFileAndLine()
    {
        QFETCH(QByteArray, csv);
        QFETCH(bool, headed);
        QFETCH(QString, where);
        QFETCH(QString, what);
        QTemporaryDir dir;
        const QString good = writeCsv(dir, QStringLiteral("good.csv"), headed ? QByteArray("start,end,label\n0,10,ok\n")
                                                                            : QByteArray("0,10,a,b,c,ok,\n"));
        const QString bad = writeCsv(dir, QStringLiteral("bad.csv"), csv);
        const auto attempt = [&](const QString &out) {
            SegmentImportRequest r = request({good, bad}, out, QStringLiteral("train")); // the good file comes first
            if (headed) {
                r.csv.columns.clear();
                r.csv.mistakeColumn.clear();
            }
            return importSegments(r);
        };
        // Into a new folder: it is not even created.
        const QString fresh = dir.filePath(QStringLiteral("fresh"));
        auto r = attempt(fresh);
        QVERIFY(!r.ok());
        QVERIFY2(r.error().startsWith(bad + where), qPrintable(r.error()));
        QVERIFY2(r.error().contains(what), qPrintable(r.error()));
        QVERIFY(!QFileInfo::exists(fresh));

        // Into an earlier import: not one byte changes.
        const QString earlier = dir.filePath(QStringLiteral("earlier"));
        SegmentImportRequest first = request({writeCsv(dir, QStringLiteral("base.csv"), kAssemblyCsv)}, earlier, QStringLiteral("train"));
        auto base = importSegments(first);
        QVERIFY2(base.ok(), qPrintable(base.error()));
        const auto before = snapshot(earlier);
        QVERIFY(before.count(QStringLiteral("dataset.json")) == 1);
        auto again = attempt(earlier);
        QVERIFY(!again.ok());
        QVERIFY2(again.error().startsWith(bad + where), qPrintable(again.error()));
        QVERIFY(before == snapshot(earlier));
    }

    void refusesAForeignFolder()
    {
        QTemporaryDir dir;
        const QString csv = writeCsv(dir, QStringLiteral("a.csv"), kAssemblyCsv);
        const QString out = dir.filePath(QStringLiteral("thesis"));
        xtas::test::writeFile(out + QStringLiteral("/thesis.tex"), "precious");
        const auto before = snapshot(out);
        auto r = importSegments(request({csv}, out, QStringLiteral("train")));
        QVERIFY(!r.ok());
        QVERIFY2(r.error().contains(QStringLiteral("refusing to write")), qPrintable(r.error()));
        QVERIFY(before == snapshot(out));
        // An empty existing folder is fine.
        const QString empty = dir.filePath(QStringLiteral("empty"));
        QVERIFY(QDir().mkpath(empty));
        QVERIFY(importSegments(request({csv}, empty, QStringLiteral("train"))).ok());
        QVERIFY(QFileInfo::exists(empty + QStringLiteral("/dataset.json")));
    }

    void commandLine()
    {
        using xtas::test::runXtas;
        QTemporaryDir dir;
        const QString a = writeCsv(dir, QStringLiteral("rec_a.csv"), kAssemblyCsv);
        const QString b = writeCsv(dir, QStringLiteral("rec_b.csv"), "0,10,x,y,z,wave,correct\n20,25,x,y,z,wave,mistake\n");
        const QString out = dir.filePath(QStringLiteral("ds"));
        const QStringList common{QStringLiteral("--columns"), kAssemblyColumns.join(QLatin1Char(',')),
                                 QStringLiteral("--label"), QStringLiteral("label"),
                                 QStringLiteral("--mistake"), QStringLiteral("remark"),
                                 QStringLiteral("--mistake-values"), QStringLiteral("mistake,correction"),
                                 QStringLiteral("--fps"), QStringLiteral("30"),
                                 QStringLiteral("--split"), QStringLiteral("train"), QStringLiteral("--out"), out};
        const QStringList segments{QStringLiteral("import"), QStringLiteral("segments")};

        // Usage errors: exit 2, nothing written.
        QCOMPARE(runXtas({QStringLiteral("import")}).code, 2);
        const xtas::test::Run kind = runXtas(QStringList{QStringLiteral("import"), QStringLiteral("frames"), QStringLiteral("--csv"), a} + common);
        QCOMPARE(kind.code, 2);
        QVERIFY2(kind.err.contains(QStringLiteral("expected the kind segments, eaf, csv or labelstudio")), qPrintable(kind.err));
        QCOMPARE(runXtas(segments + QStringList{QStringLiteral("--csv"), a, QStringLiteral("--fps"), QStringLiteral("30"),
                                                QStringLiteral("--split"), QStringLiteral("train"), QStringLiteral("--out"), out}).code, 2);
        const xtas::test::Run fps = runXtas(segments + QStringList{QStringLiteral("--csv"), a} + common + QStringList{QStringLiteral("--fps"), QStringLiteral("29.97")});
        QCOMPARE(fps.code, 2);
        QVERIFY2(fps.err.contains(QStringLiteral("--fps")), qPrintable(fps.err));
        QCOMPARE(runXtas(segments + QStringList{QStringLiteral("--csv"), a, QStringLiteral("--label"), QStringLiteral("label"),
                                                QStringLiteral("--mistake"), QStringLiteral("remark"), QStringLiteral("--fps"), QStringLiteral("30"),
                                                QStringLiteral("--split"), QStringLiteral("train"), QStringLiteral("--out"), out}).code, 2);
        const xtas::test::Run column = runXtas(segments + QStringList{QStringLiteral("--csv"), a} + common + QStringList{QStringLiteral("--label"), QStringLiteral("verb,nope")});
        QCOMPARE(column.code, 2);
        QVERIFY2(column.err.contains(QStringLiteral("\"nope\"")), qPrintable(column.err));
        QVERIFY(!QFileInfo::exists(out));

        // Bad input: exit 1, file and line named, nothing written.
        const QString bad = writeCsv(dir, QStringLiteral("bad.csv"), "0,10,x,y,z,wave,\nzero,20,x,y,z,wave,\n");
        const xtas::test::Run failed = runXtas(segments + QStringList{QStringLiteral("--csv"), a, bad} + common);
        QCOMPARE(failed.code, 1);
        QVERIFY2(failed.err.contains(bad + QStringLiteral(":2: ")), qPrintable(failed.err));
        QVERIFY(!QFileInfo::exists(out));

        // `--csv FILE FILE`: both files; the summary per file and in total on stderr.
        const xtas::test::Run ok = runXtas(segments + QStringList{QStringLiteral("--csv"), a, b} + common);
        QVERIFY2(ok.code == 0, qPrintable(ok.err));
        QVERIFY2(ok.err.contains(a + QStringLiteral(" (stream rec_a): 7 rows, 5 segments, 150 frames; 0-frame segments skipped: 1; "
                                                     "overlaps clipped: 1, overlapped segments skipped: 1; gaps filled with background: 2 (20 frames); "
                                                     "rows missing trailing columns: 1; rows with extra columns: 0; mistakes: 3")),
                 qPrintable(ok.err));
        QVERIFY2(ok.err.contains(QStringLiteral("total, 2 files: 9 rows, 7 segments, 175 frames;")), qPrintable(ok.err));
        QVERIFY2(ok.out.contains(QStringLiteral("2 streams added to split train")), qPrintable(ok.out));
        const xtas::test::Run valid = runXtas({QStringLiteral("validate"), out});
        QVERIFY2(valid.code == 0, qPrintable(valid.out));
        QVERIFY2(valid.out.contains(QStringLiteral(": 2 demonstrations, 2 streams: 0 errors")), qPrintable(valid.out));

        // Importing the same file again: exit 1 naming the stream.
        const xtas::test::Run dup = runXtas(segments + QStringList{QStringLiteral("--csv"), b} + common);
        QCOMPARE(dup.code, 1);
        QVERIFY2(dup.err.contains(QStringLiteral("\"rec_b\" is already in the dataset")), qPrintable(dup.err));
    }
};

QTEST_GUILESS_MAIN(TestSegmentImport)
#include "test_segmentimport.moc"
