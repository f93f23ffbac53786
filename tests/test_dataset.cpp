// Dataset: dataset.json read/write, MS-TCN folders (hand-made and GTEA), the split-leak guard,
// the annotation status of a stream.
#include "data/annotationdocument.h"
#include "data/dataset.h"
#include "data/datasetmanifest.h"
#include "data/labelfile.h"
#include "data/splitbundle.h"
#include "testutil.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QtTest>

using namespace xtas;

namespace {

Dataset smallDataset(const QString &root)
{
    Dataset ds;
    ds.root = root;
    ds.vocabulary = Vocabulary({QStringLiteral("a"), QStringLiteral("b")});
    ds.vocabulary.setSteps({{QStringLiteral("all"), {0, 1}}});
    Demonstration robot{QStringLiteral("d1"), Domain::Robot, {}, {}};
    for (const QString &view : {QStringLiteral("left"), QStringLiteral("right")}) {
        StreamInfo s;
        s.name = QStringLiteral("d1_") + view;
        s.view = view;
        s.labels = QStringLiteral("groundTruth/d1_%1.txt").arg(view);
        s.features = QStringLiteral("features/d1_%1.npy").arg(view);
        s.video = QStringLiteral("videos/d1_%1.mp4").arg(view);
        s.fps = {30000, 1001};
        s.frameOffset = view == QLatin1String("right") ? 3 : 0;
        s.frames = 100;
        s.splits = {QStringLiteral("robot_train")};
        robot.streams.push_back(s);
    }
    robot.notes.insert(QStringLiteral("operator"), QStringLiteral("x"));
    ds.demonstrations.push_back(robot);
    StreamInfo h;
    h.name = QStringLiteral("h1");
    h.labels = QStringLiteral("groundTruth/h1.txt");
    h.splits = {QStringLiteral("hand_train"), QStringLiteral("fold2")};
    ds.demonstrations.push_back({QStringLiteral("h1"), Domain::Hand, {h}, {}});
    ds.metadata.insert(QStringLiteral("generator"), QStringLiteral("test"));
    return ds;
}

QString manifestError(const QByteArray &json, const QString &root, ManifestReadOptions options = {})
{
    auto ds = parseManifest(json, root + QStringLiteral("/dataset.json"), options);
    return ds.ok() ? QString() : ds.error();
}

} // namespace

class TestDataset : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void rational()
    {
        Rational r;
        QVERIFY(Rational::parse(QStringLiteral("30000/1001"), &r));
        QCOMPARE(r.num, qint64(30000));
        QCOMPARE(r.toString(), QStringLiteral("30000/1001"));
        QVERIFY(Rational::parse(QStringLiteral("30/2"), &r));
        QCOMPARE(r.toString(), QStringLiteral("15/1"));
        QVERIFY(Rational::parse(QStringLiteral("25"), &r));
        QCOMPARE(r.value(), 25.0);
        QVERIFY(!Rational::parse(QStringLiteral("0"), &r));
        QVERIFY(!Rational::parse(QStringLiteral("29.97"), &r));
        QVERIFY(!Rational::parse(QStringLiteral("1/0"), &r));
        // Frame <-> time stays exact at NTSC rates: frame 1798 at 30000/1001 is shown at 59.993 s.
        const Rational ntsc{30000, 1001};
        QCOMPARE(ntsc.frameAtMs(59993), qint64(1797));
        QCOMPARE(ntsc.frameAtMs(59994), qint64(1798));
        QCOMPARE(ntsc.frameAtMs(0), qint64(0));
    }

    void manifestRoundTrip()
    {
        QTemporaryDir dir;
        Dataset ds = smallDataset(dir.path());
        QVERIFY(ds.vocabulary.writeMapping(dir.filePath(QStringLiteral("mapping.txt"))).ok());
        QVERIFY(writeManifest(ds).ok());
        auto back = readManifest(dir.filePath(QStringLiteral("dataset.json")));
        QVERIFY2(back.ok(), qPrintable(back.error()));
        QCOMPARE(manifestJson(*back), manifestJson(ds));
        QCOMPARE(back->streamCount(), 3);
        const StreamRef right = back->find(QStringLiteral("d1_right"));
        QVERIFY(right.isValid());
        QCOMPARE(back->stream(right).frameOffset, 3);
        QVERIFY(back->stream(right).fps == (Rational{30000, 1001}));
        QCOMPARE(back->stream(back->find(QStringLiteral("h1"))).splits.size(), 2);
        QCOMPARE(back->demonstrations[0].notes.value(QStringLiteral("operator")).toString(), QStringLiteral("x"));
        QCOMPARE(back->metadata.value(QStringLiteral("generator")).toString(), QStringLiteral("test"));
        QCOMPARE(back->splitNames(), (QStringList{QStringLiteral("fold2"), QStringLiteral("hand_train"), QStringLiteral("robot_train")}));
        QCOMPARE(back->streamsInSplit(QStringLiteral("robot_train")).size(), std::size_t(2));
        QCOMPARE(back->vocabulary.steps().front().name, QStringLiteral("all"));
    }

    void manifestErrorsNameThePlace_data()
    {
        QTest::addColumn<QByteArray>("json");
        QTest::addColumn<QString>("expected");
        const QByteArray head = R"({"schema_version": 1, "demonstrations": [{"id": "d", "domain": "robot", "streams": [)";
        QTest::newRow("syntax") << QByteArray("{\n  \"schema_version\": 1,\n  oops\n}") << QStringLiteral("dataset.json:3:");
        QTest::newRow("version") << QByteArray(R"({"demonstrations": []})") << QStringLiteral("schema_version is missing");
        QTest::newRow("schema") << QByteArray(R"({"schema": "xtas-model", "schema_version": 1})") << QStringLiteral("schema must be \"xtas-dataset\", got \"xtas-model\"");
        QTest::newRow("dot name") << QByteArray(R"({"schema_version": 1, "demonstrations": [{"id": "d", "domain": "hand", "streams": [{"name": ".."}]}]})")
                                  << QStringLiteral("\"..\" is not a valid stream name");
        QTest::newRow("newline name") << QByteArray("{\"schema_version\": 1, \"demonstrations\": [{\"id\": \"d\", \"domain\": \"hand\", \"streams\": [{\"name\": \"a\\nb\"}]}]}")
                                      << QStringLiteral("is not a valid stream name");
        QTest::newRow("newer") << QByteArray(R"({"schema_version": 9})") << QStringLiteral("schema_version 9 is newer");
        QTest::newRow("domain") << QByteArray(R"({"schema_version": 1, "demonstrations": [{"id": "d", "domain": "alien", "streams": [{"name": "s"}]}]})")
                                << QStringLiteral("demonstrations[0].domain: expected \"hand\" or \"robot\", got \"alien\"");
        QTest::newRow("no name") << head + R"({"video": "v.mp4"}]}]})" << QStringLiteral("demonstrations[0].streams[0]: the field \"name\" is missing");
        QTest::newRow("fps") << head + R"({"name": "s", "fps": "29.97"}]}]})" << QStringLiteral("demonstrations[0].streams[0].fps: expected a positive fraction");
        QTest::newRow("offset") << head + R"({"name": "s", "frame_offset": 1.5}]}]})" << QStringLiteral("streams[0].frame_offset: expected an integer");
        QTest::newRow("outside") << head + R"({"name": "s", "video": "../elsewhere/v.mp4"}]}]})" << QStringLiteral("streams[0].video: the path \"../elsewhere/v.mp4\" leaves the dataset folder");
        QTest::newRow("absolute") << head + R"({"name": "s", "features": "/etc/f.npy"}]}]})" << QStringLiteral("leaves the dataset folder");
        QTest::newRow("twice") << head + R"({"name": "s"}, {"name": "s"}]}]})" << QStringLiteral("streams[1]: the stream name \"s\" is used twice");
        QTest::newRow("no streams") << QByteArray(R"({"schema_version": 1, "demonstrations": [{"id": "d", "domain": "hand"}]})") << QStringLiteral("demonstrations[0] (d): no streams");
    }
    void rewritingKeepsWhatItDoesNotKnow()
    {
        // xtas extract --data rewrites dataset.json: display names and fields of a newer version
        // or of the user (top level, vocabulary, demonstration, stream) survive it.
        QTemporaryDir dir;
        Dataset ds = smallDataset(dir.path());
        QVERIFY(ds.vocabulary.writeMapping(dir.filePath(QStringLiteral("mapping.txt"))).ok());
        QVERIFY(writeManifest(ds).ok());
        const QString path = dir.filePath(QStringLiteral("dataset.json"));
        QJsonObject root = QJsonDocument::fromJson(test::readFile(path)).object();
        root.insert(QStringLiteral("lab"), QStringLiteral("assembly lab 2"));
        QJsonObject vocabulary = root.value(QStringLiteral("vocabulary")).toObject();
        vocabulary.insert(QStringLiteral("display"), QJsonObject{{ds.vocabulary.name(1), QStringLiteral("Second action")}});
        vocabulary.insert(QStringLiteral("x_icons"), QStringLiteral("icons/"));
        root.insert(QStringLiteral("vocabulary"), vocabulary);
        QJsonArray demos = root.value(QStringLiteral("demonstrations")).toArray();
        QJsonObject demo = demos[0].toObject();
        demo.insert(QStringLiteral("recorded"), QStringLiteral("2026-12-01"));
        QJsonArray streams = demo.value(QStringLiteral("streams")).toArray();
        QJsonObject stream = streams[0].toObject();
        stream.insert(QStringLiteral("camera_serial"), QStringLiteral("A123"));
        streams[0] = stream;
        demo.insert(QStringLiteral("streams"), streams);
        demos[0] = demo;
        root.insert(QStringLiteral("demonstrations"), demos);
        test::writeFile(path, QJsonDocument(root).toJson());

        auto read = readManifest(path);
        QVERIFY2(read.ok(), qPrintable(read.error()));
        QCOMPARE(read->vocabulary.displayName(1), QStringLiteral("Second action"));
        read->demonstrations[0].streams[0].frames = 1234; // a change, as extract makes
        QVERIFY(writeManifest(*read).ok());
        const QJsonObject again = QJsonDocument::fromJson(test::readFile(path)).object();
        QCOMPARE(again.value(QStringLiteral("lab")).toString(), QStringLiteral("assembly lab 2"));
        const QJsonObject v = again.value(QStringLiteral("vocabulary")).toObject();
        QCOMPARE(v.value(QStringLiteral("display")).toObject().value(ds.vocabulary.name(1)).toString(), QStringLiteral("Second action"));
        QCOMPARE(v.value(QStringLiteral("x_icons")).toString(), QStringLiteral("icons/"));
        const QJsonObject d = again.value(QStringLiteral("demonstrations")).toArray()[0].toObject();
        QCOMPARE(d.value(QStringLiteral("recorded")).toString(), QStringLiteral("2026-12-01"));
        const QJsonObject s = d.value(QStringLiteral("streams")).toArray()[0].toObject();
        QCOMPARE(s.value(QStringLiteral("camera_serial")).toString(), QStringLiteral("A123"));
        QCOMPARE(s.value(QStringLiteral("frames")).toInt(), 1234);
    }

    void manifestErrorsNameThePlace()
    {
        QFETCH(QByteArray, json);
        QFETCH(QString, expected);
        QTemporaryDir dir;
        QVERIFY(Vocabulary({QStringLiteral("a")}).writeMapping(dir.filePath(QStringLiteral("mapping.txt"))).ok());
        const QString error = manifestError(json, dir.path());
        QVERIFY2(error.contains(expected), qPrintable(error));
        QVERIFY2(error.startsWith(dir.filePath(QStringLiteral("dataset.json"))), qPrintable(error));
    }

    void outsidePathsAllowedWhenAsked()
    {
        QTemporaryDir dir;
        QVERIFY(Vocabulary({QStringLiteral("a")}).writeMapping(dir.filePath(QStringLiteral("mapping.txt"))).ok());
        const QByteArray json = R"({"schema_version": 1, "demonstrations": [{"id": "d", "domain": "hand", "streams": [{"name": "s", "video": "../v.mp4"}]}]})";
        QVERIFY(manifestError(json, dir.path(), {true}).isEmpty());
        QVERIFY(isInsideFolder(QStringLiteral("/a/b"), QStringLiteral("c/../d.txt")));
        QVERIFY(!isInsideFolder(QStringLiteral("/a/b"), QStringLiteral("c/../../b2/d.txt")));
    }

    void splitLeakIsAnErrorNamingTheDemonstration()
    {
        QTemporaryDir dir;
        Dataset ds = smallDataset(dir.path());
        ds.demonstrations[0].streams[1].splits = {QStringLiteral("robot_test")};
        QVERIFY(ds.vocabulary.writeMapping(dir.filePath(QStringLiteral("mapping.txt"))).ok());
        QVERIFY(writeManifest(ds).ok());
        auto opened = Dataset::open(dir.path());
        QVERIFY(!opened.ok());
        QVERIFY2(opened.error().contains(QStringLiteral("demonstration d1")), qPrintable(opened.error()));
        QVERIFY(opened.error().contains(QStringLiteral("d1_left: robot_train")));
        QVERIFY(opened.error().contains(QStringLiteral("d1_right: robot_test")));
    }

    void msTcnFolderPairsViews()
    {
        QTemporaryDir dir;
        const Vocabulary v({QStringLiteral("a"), QStringLiteral("b")});
        QVERIFY(v.writeMapping(dir.filePath(QStringLiteral("mapping.txt"))).ok());
        for (const QString &n : {QStringLiteral("r1_left"), QStringLiteral("r1_right"), QStringLiteral("h1")})
            QVERIFY(writeLabelFile(dir.filePath(QStringLiteral("groundTruth/%1.txt").arg(n)), {0, 1}, v).ok());
        QVERIFY(writeSplitBundle(dir.filePath(QStringLiteral("splits/robot_train.bundle")), {QStringLiteral("r1_left"), QStringLiteral("r1_right")}).ok());
        QVERIFY(writeSplitBundle(dir.filePath(QStringLiteral("splits/hand_train.bundle")), {QStringLiteral("h1")}).ok());
        auto ds = Dataset::open(dir.path());
        QVERIFY2(ds.ok(), qPrintable(ds.error()));
        QCOMPARE(ds->source, Dataset::Source::MsTcnFolder);
        QCOMPARE(int(ds->demonstrations.size()), 2);
        const StreamRef left = ds->find(QStringLiteral("r1_left"));
        QCOMPARE(ds->demonstration(left).id, QStringLiteral("r1"));
        QCOMPARE(ds->demonstration(left).domain, Domain::Robot);
        QCOMPARE(ds->demonstration(left).streams.size(), std::size_t(2));
        QCOMPARE(ds->stream(left).view, QStringLiteral("left"));
        QCOMPARE(ds->demonstration(ds->find(QStringLiteral("h1"))).domain, Domain::Hand);
        auto labels = ds->loadLabels(left);
        QVERIFY(labels.ok());
        QCOMPARE(labels->size(), std::size_t(2));
        QCOMPARE(ds->annotationStatus(left), AnnotationStatus::GroundTruth);

        // A bundle naming a stream that has no files is an error naming the bundle.
        QVERIFY(writeSplitBundle(dir.filePath(QStringLiteral("splits/robot_val.bundle")), {QStringLiteral("ghost")}).ok());
        auto bad = Dataset::open(dir.path());
        QVERIFY(!bad.ok());
        QVERIFY2(bad.error().contains(QStringLiteral("robot_val.bundle: lists \"ghost\"")), qPrintable(bad.error()));
        // A leak through bundles is caught too.
        QFile::remove(dir.filePath(QStringLiteral("splits/robot_val.bundle")));
        QVERIFY(writeSplitBundle(dir.filePath(QStringLiteral("splits/robot_test.bundle")), {QStringLiteral("r1_right")}).ok());
        auto leak = Dataset::open(dir.path());
        QVERIFY(!leak.ok());
        QVERIFY2(leak.error().contains(QStringLiteral("demonstration r1")), qPrintable(leak.error()));
    }

    // The browser's status: the review state of the saved annotation document, a document that
    // cannot be read a draft.
    void annotationStatusFollowsTheSavedState()
    {
        QTemporaryDir dir;
        const Vocabulary v({QStringLiteral("a"), QStringLiteral("b")});
        QVERIFY(v.writeMapping(dir.filePath(QStringLiteral("mapping.txt"))).ok());
        QVERIFY(writeLabelFile(dir.filePath(QStringLiteral("groundTruth/h1.txt")), {0, 1}, v).ok());
        QVERIFY(writeSplitBundle(dir.filePath(QStringLiteral("splits/hand_train.bundle")), {QStringLiteral("h1")}).ok());
        auto ds = Dataset::open(dir.path());
        QVERIFY2(ds.ok(), qPrintable(ds.error()));
        const StreamRef ref = ds->find(QStringLiteral("h1"));
        QCOMPARE(ds->annotationStatus(ref), AnnotationStatus::GroundTruth);
        AnnotationDocument doc = AnnotationDocument::fromLabels(QStringLiteral("h1"), {0, 1}, Provenance::Human, {}, QDateTime());
        QVERIFY(doc.save(ds->annotationPath(ref), v).ok());
        QCOMPARE(ds->annotationStatus(ref), AnnotationStatus::Draft);
        doc.state = AnnotationState::Done;
        QVERIFY(doc.save(ds->annotationPath(ref), v).ok());
        QCOMPARE(ds->annotationStatus(ref), AnnotationStatus::Done);
        doc.state = AnnotationState::Approved;
        QVERIFY(doc.save(ds->annotationPath(ref), v).ok());
        QCOMPARE(ds->annotationStatus(ref), AnnotationStatus::Approved);
        doc.state = AnnotationState::InProgress;
        doc.stateAuthor = QStringLiteral("ann"); // put back in progress by someone
        QVERIFY(doc.save(ds->annotationPath(ref), v).ok());
        QCOMPARE(ds->annotationStatus(ref), AnnotationStatus::Draft);
        test::writeFile(ds->annotationPath(ref), R"({"schema": "xtas-annotation", "state": "finished"})");
        QCOMPARE(ds->annotationStatus(ref), AnnotationStatus::Draft);
        test::writeFile(ds->annotationPath(ref), "{ not json");
        QCOMPARE(ds->annotationStatus(ref), AnnotationStatus::Draft);
    }

    void msTcnFolderVideoLinkedOutsideIsRefused()
    {
        // The decoder would follow a link anywhere: a video of a bare MS-TCN folder that links out
        // of it is refused when the folder opens, unless the user allows such links.
        QTemporaryDir dir, elsewhere;
        test::writeFile(dir.filePath(QStringLiteral("mapping.txt")), "0 a\n");
        test::writeFile(dir.filePath(QStringLiteral("groundTruth/s1.txt")), "a\na\n");
        test::writeFile(elsewhere.filePath(QStringLiteral("private.mp4")), "not really a video");
        QDir().mkpath(dir.filePath(QStringLiteral("videos")));
        QVERIFY(QFile::link(elsewhere.filePath(QStringLiteral("private.mp4")), dir.filePath(QStringLiteral("videos/s1.mp4"))));
        auto refused = Dataset::open(dir.path());
        QVERIFY(!refused.ok());
        QVERIFY2(refused.error().contains(QStringLiteral("videos/s1.mp4")) && refused.error().contains(QStringLiteral("outside the dataset folder")),
                 qPrintable(refused.error()));
        qputenv("XTAS_ALLOW_EXTERNAL_LINKS", "1");
        auto allowed = Dataset::open(dir.path());
        qunsetenv("XTAS_ALLOW_EXTERNAL_LINKS");
        QVERIFY2(allowed.ok(), qPrintable(allowed.error()));
        QCOMPARE(allowed->stream(allowed->find(QStringLiteral("s1"))).video, QStringLiteral("videos/s1.mp4"));
    }

    void notADataset()
    {
        QTemporaryDir dir;
        auto ds = Dataset::open(dir.path());
        QVERIFY(!ds.ok());
        QVERIFY(ds.error().contains(QStringLiteral("neither dataset.json nor mapping.txt")));
        QVERIFY(!Dataset::open(dir.filePath(QStringLiteral("nope"))).ok());
    }

    void gteaOpensAsMsTcnFolder()
    {
        XTAS_REQUIRE_GTEA(gtea);
        auto ds = Dataset::open(gtea);
        QVERIFY2(ds.ok(), qPrintable(ds.error()));
        QCOMPARE(ds->streamCount(), 28);
        QCOMPARE(ds->vocabulary.background(), QStringList{QStringLiteral("background")});
        QCOMPARE(ds->streamsInSplit(QStringLiteral("test.split1")).size(), std::size_t(7));
        QCOMPARE(ds->streamsInSplit(QStringLiteral("train.split1")).size(), std::size_t(21));
        // Every GTEA video is in one train and one test fold per split: 8 bundles, 4 memberships each.
        QCOMPARE(ds->stream(ds->find(QStringLiteral("S1_Cheese_C1"))).splits.size(), 4);
        QCOMPARE(ds->demonstration(ds->find(QStringLiteral("S1_Cheese_C1"))).domain, Domain::Hand);
    }
};

QTEST_GUILESS_MAIN(TestDataset)
#include "test_dataset.moc"
