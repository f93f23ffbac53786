// AnnotationDocument: provenance, JSON round trip, review state, atomic save, groundTruth
// export/import.
#include "data/annotationdocument.h"
#include "testutil.h"

#include <QTemporaryDir>
#include <QTimeZone>
#include <QtTest>

using namespace xtas;

namespace {
Vocabulary vocab() { return Vocabulary({QStringLiteral("a"), QStringLiteral("b"), QStringLiteral("c")}); }
const QDateTime kTime = QDateTime(QDate(2026, 12, 1), QTime(10, 20, 30, 456), Qt::UTC);
} // namespace

class TestAnnotationDocument : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void fromLabelsTilesTheStream()
    {
        const AnnotationDocument doc = AnnotationDocument::fromLabels(QStringLiteral("s"), {0, 0, 1, 2, 2}, Provenance::Model,
                                                                      QStringLiteral("mstcn"), kTime);
        QCOMPARE(doc.segments.size(), std::size_t(3));
        QVERIFY(doc.checkConsistency().isEmpty());
        QVERIFY((doc.labels() == FrameLabels{0, 0, 1, 2, 2}));
        QCOMPARE(doc.segments[1].source, Provenance::Model);
        QCOMPARE(doc.unlabelledFrames(), 0);
        const AnnotationDocument blank = AnnotationDocument::empty(QStringLiteral("s"), 7);
        QCOMPARE(blank.unlabelledFrames(), 7);
        QVERIFY(blank.checkConsistency().isEmpty());
    }

    void jsonRoundTripKeepsProvenance()
    {
        AnnotationDocument doc = AnnotationDocument::fromLabels(QStringLiteral("s"), {0, 0, 1, 1, 1}, Provenance::Human,
                                                                QStringLiteral("ann"), kTime);
        doc.segments[1].source = Provenance::Vlm;
        doc.segments[1].author = QStringLiteral("qwen2.5-vl");
        doc.segments.push_back({5, 8, kUnlabelled, Provenance::Human, QString(), QDateTime()});
        doc.frameCount = 8;
        auto back = AnnotationDocument::fromJson(doc.toJson(vocab()), QStringLiteral("x.json"), vocab());
        QVERIFY2(back.ok(), qPrintable(back.error()));
        QCOMPARE(back->segments.size(), doc.segments.size());
        for (std::size_t i = 0; i < doc.segments.size(); ++i)
            QVERIFY2(back->segments[i] == doc.segments[i], qPrintable(QString::number(i)));
        QCOMPARE(back->segments[0].time, kTime); // milliseconds survive
        QVERIFY(doc.toJson(vocab()).contains("\"label\": \"b\""));
    }

    void reviewStateRoundTripsAndOldFilesAreInProgress()
    {
        AnnotationDocument doc = AnnotationDocument::fromLabels(QStringLiteral("s"), {0, 1}, Provenance::Human, QStringLiteral("ann"), kTime);
        // Never set: no "state" in the file at all, as before it existed.
        QVERIFY(!doc.toJson(vocab()).contains("\"state"));
        for (const AnnotationState state : {AnnotationState::Done, AnnotationState::Approved, AnnotationState::InProgress}) {
            doc.state = state;
            doc.stateAuthor = QStringLiteral("reviewer");
            doc.stateTime = kTime.toTimeZone(QTimeZone(3600)); // written as UTC
            const QByteArray json = doc.toJson(vocab());
            QVERIFY2(json.contains(QByteArray("\"state\": \"") + annotationStateName(state).toUtf8() + '"'), json.constData());
            QVERIFY2(json.contains("\"state_time\": \"2026-12-01T10:20:30.456Z\""), json.constData());
            auto back = AnnotationDocument::fromJson(json, QStringLiteral("x.json"), vocab());
            QVERIFY2(back.ok(), qPrintable(back.error()));
            QCOMPARE(back->state, state);
            QCOMPARE(back->stateAuthor, QStringLiteral("reviewer"));
            QCOMPARE(back->stateTime, kTime);
            QCOMPARE(back->stateTime.timeSpec(), Qt::UTC);
        }
        QCOMPARE(annotationStateName(AnnotationState::InProgress), QStringLiteral("in progress"));
        // A file of before: in progress, nobody, no time.
        auto old = AnnotationDocument::fromJson(R"({"schema": "xtas-annotation", "schema_version": 1, "stream": "s", "frames": 2,
                                                   "segments": [{"start": 0, "end": 2, "label": "a"}]})", QStringLiteral("old.json"), vocab());
        QVERIFY2(old.ok(), qPrintable(old.error()));
        QCOMPARE(old->state, AnnotationState::InProgress);
        QVERIFY(old->stateAuthor.isEmpty());
        QVERIFY(!old->stateTime.isValid());
    }

    void readStateReadsOnlyTheState()
    {
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("s.json"));
        AnnotationDocument doc = AnnotationDocument::fromLabels(QStringLiteral("s"), {0, 1}, Provenance::Human, {}, kTime);
        QVERIFY(doc.save(path, vocab()).ok());
        QCOMPARE(AnnotationDocument::readState(path), std::optional<AnnotationState>(AnnotationState::InProgress));
        doc.state = AnnotationState::Approved;
        QVERIFY(doc.save(path, vocab()).ok());
        QCOMPARE(AnnotationDocument::readState(path), std::optional<AnnotationState>(AnnotationState::Approved));
        // Without the vocabulary: a label it does not know does not matter here.
        test::writeFile(path, R"({"schema": "xtas-annotation", "frames": 1, "segments": [{"start": 0, "end": 1, "label": "zz"}], "state": "done"})");
        QCOMPARE(AnnotationDocument::readState(path), std::optional<AnnotationState>(AnnotationState::Done));
        for (const QByteArray &broken : {QByteArray("{"), QByteArray(R"({"schema": "other", "state": "done"})"),
                                         QByteArray(R"({"schema": "xtas-annotation", "state": "finished"})")}) {
            test::writeFile(path, broken);
            QVERIFY2(!AnnotationDocument::readState(path).has_value(), broken.constData());
        }
        QVERIFY(!AnnotationDocument::readState(dir.filePath(QStringLiteral("missing.json"))).has_value());
    }

    void labelsAreStoredByName()
    {
        // A mapping whose order changed still reads the same actions.
        const AnnotationDocument doc = AnnotationDocument::fromLabels(QStringLiteral("s"), {0, 2}, Provenance::Human, {}, kTime);
        const Vocabulary reordered({QStringLiteral("c"), QStringLiteral("a"), QStringLiteral("b")});
        auto back = AnnotationDocument::fromJson(doc.toJson(vocab()), QStringLiteral("x.json"), reordered);
        QVERIFY(back.ok());
        QVERIFY((back->labels() == FrameLabels{1, 0}));
    }

    void loadErrors_data()
    {
        QTest::addColumn<QByteArray>("json");
        QTest::addColumn<QString>("expected");
        QTest::newRow("syntax") << QByteArray("{") << QStringLiteral("x.json: invalid JSON");
        QTest::newRow("schema") << QByteArray(R"({"schema": "other"})") << QStringLiteral("not an xtas annotation file");
        QTest::newRow("label") << QByteArray(R"({"schema": "xtas-annotation", "frames": 2, "segments": [{"start": 0, "end": 2, "label": "zz"}]})")
                               << QStringLiteral("x.json: segments[0]: unknown label \"zz\"");
        QTest::newRow("huge") << QByteArray(R"({"schema": "xtas-annotation", "frames": 2147483647, "segments": [{"start": 0, "end": 2147483647, "label": "a"}]})")
                              << QStringLiteral("more than a stream can have");
        QTest::newRow("gap") << QByteArray(R"({"schema": "xtas-annotation", "frames": 4, "segments": [{"start": 0, "end": 2, "label": "a"}, {"start": 3, "end": 4, "label": "b"}]})")
                             << QStringLiteral("do not tile the stream: segment 1 starts at frame 3");
        QTest::newRow("source") << QByteArray(R"({"schema": "xtas-annotation", "frames": 2, "segments": [{"start": 0, "end": 2, "label": "a", "source": "robot"}]})")
                                << QStringLiteral("unknown source \"robot\"");
        QTest::newRow("state") << QByteArray(R"({"schema": "xtas-annotation", "frames": 2, "segments": [{"start": 0, "end": 2, "label": "a"}], "state": "finished"})")
                               << QStringLiteral("x.json: unknown state \"finished\" (\"in progress\", \"done\" or \"approved\")");
        QTest::newRow("state number") << QByteArray(R"({"schema": "xtas-annotation", "frames": 2, "segments": [{"start": 0, "end": 2, "label": "a"}], "state": 2})")
                                      << QStringLiteral("x.json: unknown state 2 (");
        QTest::newRow("state time") << QByteArray(R"({"schema": "xtas-annotation", "frames": 2, "segments": [{"start": 0, "end": 2, "label": "a"}], "state": "done", "state_time": "yesterday"})")
                                    << QStringLiteral("x.json: \"state_time\" is not an ISO 8601 date");
    }
    void loadErrors()
    {
        QFETCH(QByteArray, json);
        QFETCH(QString, expected);
        auto doc = AnnotationDocument::fromJson(json, QStringLiteral("x.json"), vocab());
        QVERIFY(!doc.ok());
        QVERIFY2(doc.error().contains(expected), qPrintable(doc.error()));
    }

    void saveIsAtomicAndRefusesInconsistentDocuments()
    {
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("annotations/s.json"));
        AnnotationDocument doc = AnnotationDocument::fromLabels(QStringLiteral("s"), {0, 1}, Provenance::Human, {}, kTime);
        QVERIFY(doc.save(path, vocab()).ok());
        const QByteArray saved = test::readFile(path);
        doc.segments[0].end = 5; // overlap: must not replace the good file
        auto bad = doc.save(path, vocab());
        QVERIFY(!bad.ok());
        QVERIFY(bad.error().contains(QStringLiteral("not saved")));
        QCOMPARE(test::readFile(path), saved);
        QCOMPARE(QDir(dir.filePath(QStringLiteral("annotations"))).entryList(QDir::Files).size(), 1);
        auto loaded = AnnotationDocument::load(path, vocab());
        QVERIFY(loaded.ok());
        QVERIFY((loaded->labels() == FrameLabels{0, 1}));
    }

    void exportAndImportGroundTruth()
    {
        QTemporaryDir dir;
        const QString gt = dir.filePath(QStringLiteral("groundTruth/s.txt"));
        AnnotationDocument doc = AnnotationDocument::fromLabels(QStringLiteral("s"), {0, 0, 2}, Provenance::Human, {}, kTime);
        QVERIFY(doc.exportGroundTruth(gt, vocab()).ok());
        QCOMPARE(test::readFile(gt), QByteArray("a\na\nc\n"));
        auto imported = AnnotationDocument::importGroundTruth(gt, QStringLiteral("s"), vocab(), QStringLiteral("me"));
        QVERIFY(imported.ok());
        QVERIFY(imported->labels() == doc.labels());
        QCOMPARE(imported->segments[0].source, Provenance::Import);

        doc.segments.push_back({3, 6, kUnlabelled, Provenance::Human, {}, {}});
        doc.frameCount = 6;
        auto partial = doc.exportGroundTruth(gt, vocab());
        QVERIFY(!partial.ok());
        QVERIFY2(partial.error().contains(QStringLiteral("frames 3-5 of s are unlabelled")), qPrintable(partial.error()));
        QCOMPARE(test::readFile(gt), QByteArray("a\na\nc\n")); // the earlier export is untouched
    }
};

QTEST_GUILESS_MAIN(TestAnnotationDocument)
#include "test_annotationdocument.moc"
