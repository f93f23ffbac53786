// predictions.json of a prediction folder (core/review/predictionsinfo.h): one record per stream,
// merged across the runs that write into the folder, so that each stream's logits are read with
// the temperature of the model that wrote them; folders from before the records keep working, a
// broken file is replaced, and the workbench's overlays read each stream's own temperature.
#include "data/npy.h"
#include "data/vocabulary.h"
#include "review/predictionsinfo.h"
#include "review/streamoverlay.h"
#include "testutil.h"
#include "uncertainty/temperaturescaling.h"

#include <QDir>
#include <QFileInfo>
#include <QJsonDocument>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>

using namespace xtas;

namespace {

QJsonObject record(const QString &bundle, double temperature)
{
    return {{QStringLiteral("bundle"), bundle}, {QStringLiteral("temperature"), temperature}};
}

QJsonObject readJson(const QString &path)
{
    return QJsonDocument::fromJson(xtas::test::readFile(path)).object();
}

} // namespace

class TestPredictionsInfo : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void eachStreamKeepsTheRecordOfItsWriter()
    {
        QTemporaryDir dir;
        const QString pred = dir.filePath(QStringLiteral("pred"));
        QVERIFY(recordPredictions(pred, {QStringLiteral("a"), QStringLiteral("b")}, record(QStringLiteral("m1"), 0.8)).ok());
        QVERIFY(recordPredictions(pred, {QStringLiteral("b")}, record(QStringLiteral("m2"), 1.5)).ok());
        QCOMPARE(predictionRecord(pred, QStringLiteral("a")).value(QStringLiteral("temperature")).toDouble(), 0.8);
        QCOMPARE(predictionRecord(pred, QStringLiteral("a")).value(QStringLiteral("bundle")).toString(), QStringLiteral("m1"));
        QCOMPARE(predictionRecord(pred, QStringLiteral("b")).value(QStringLiteral("temperature")).toDouble(), 1.5);
        QVERIFY(predictionRecord(pred, QStringLiteral("c")).isEmpty()); // nobody wrote it
        // The top level is the last writer's, for readers of the older layout; nothing else is left behind.
        const QJsonObject info = readJson(QDir(pred).filePath(QStringLiteral("predictions.json")));
        QCOMPARE(info.value(QStringLiteral("bundle")).toString(), QStringLiteral("m2"));
        QCOMPARE(info.value(QStringLiteral("schema")).toString(), QStringLiteral("xtas-predictions"));
        QCOMPARE(QDir(pred).entryList(QDir::Files), QStringList{QStringLiteral("predictions.json")});
    }

    void aFolderFromBeforeTheRecordsGivesItsStreamsTheOldFields()
    {
        QTemporaryDir dir;
        xtas::test::writeFile(dir.filePath(QStringLiteral("predictions.json")),
                              R"({"schema": "xtas-predictions", "bundle": "old", "temperature": 0.7, "split": "robot_test"})");
        xtas::test::writeFile(dir.filePath(QStringLiteral("a.txt")), "x\n");
        xtas::test::writeFile(dir.filePath(QStringLiteral("b.txt")), "x\n");
        // Read as it is: every stream has the folder's fields.
        QCOMPARE(predictionRecord(dir.path(), QStringLiteral("b")).value(QStringLiteral("temperature")).toDouble(), 0.7);
        QVERIFY(!predictionRecord(dir.path(), QStringLiteral("b")).contains(QStringLiteral("schema")));
        // b is predicted again by another model: a keeps what made it.
        QVERIFY(recordPredictions(dir.path(), {QStringLiteral("b")}, record(QStringLiteral("new"), 1.2)).ok());
        const QJsonObject a = predictionRecord(dir.path(), QStringLiteral("a"));
        QCOMPARE(a.value(QStringLiteral("bundle")).toString(), QStringLiteral("old"));
        QCOMPARE(a.value(QStringLiteral("temperature")).toDouble(), 0.7);
        QCOMPARE(a.value(QStringLiteral("split")).toString(), QStringLiteral("robot_test"));
        QCOMPARE(predictionRecord(dir.path(), QStringLiteral("b")).value(QStringLiteral("bundle")).toString(), QStringLiteral("new"));
    }

    // One read of the folder answers for every stream as predictionRecord does, in both layouts,
    // and is a snapshot: a later write does not change what was read.
    void oneReadServesEveryStream()
    {
        QTemporaryDir dir;
        const QString pred = dir.filePath(QStringLiteral("pred"));
        QVERIFY(recordPredictions(pred, {QStringLiteral("a"), QStringLiteral("b")}, record(QStringLiteral("m1"), 0.8)).ok());
        QVERIFY(recordPredictions(pred, {QStringLiteral("b")}, record(QStringLiteral("m2"), 1.5)).ok());
        const PredictionRecords records = PredictionRecords::read(pred);
        for (const QString &s : {QStringLiteral("a"), QStringLiteral("b"), QStringLiteral("c")})
            QCOMPARE(records.of(s), predictionRecord(pred, s));
        QCOMPARE(records.of(QStringLiteral("b")).value(QStringLiteral("temperature")).toDouble(), 1.5);
        QVERIFY(recordPredictions(pred, {QStringLiteral("a")}, record(QStringLiteral("m3"), 2.0)).ok());
        QCOMPARE(records.of(QStringLiteral("a")).value(QStringLiteral("bundle")).toString(), QStringLiteral("m1"));

        QTemporaryDir old;
        xtas::test::writeFile(old.filePath(QStringLiteral("predictions.json")), R"({"schema": "xtas-predictions", "bundle": "old", "temperature": 0.7})");
        const PredictionRecords before = PredictionRecords::read(old.path());
        QCOMPARE(before.of(QStringLiteral("any")).value(QStringLiteral("temperature")).toDouble(), 0.7);
        QCOMPARE(before.of(QStringLiteral("any")), predictionRecord(old.path(), QStringLiteral("any")));
        QVERIFY(PredictionRecords::read(dir.filePath(QStringLiteral("none"))).of(QStringLiteral("a")).isEmpty());
    }

    // A loader can tell that a writer changed the folder's records after it read them, and why a
    // file gave no records.
    void aSnapshotKnowsWhenItIsStale()
    {
        QTemporaryDir dir;
        const QString pred = dir.filePath(QStringLiteral("pred"));
        const PredictionRecords none = PredictionRecords::read(pred);
        QVERIFY(none.isCurrent() && none.error().isEmpty());
        QVERIFY(recordPredictions(pred, {QStringLiteral("a")}, record(QStringLiteral("m1"), 0.8)).ok());
        QVERIFY(!none.isCurrent()); // created since
        const PredictionRecords one = PredictionRecords::read(pred);
        QVERIFY(one.isCurrent());
        QVERIFY(recordPredictions(pred, {QStringLiteral("b")}, record(QStringLiteral("m2"), 1.5)).ok());
        QVERIFY(!one.isCurrent());

        xtas::test::writeFile(QDir(pred).filePath(QStringLiteral("predictions.json")), "[1, 2]");
        const PredictionRecords list = PredictionRecords::read(pred);
        QVERIFY2(list.error().contains(QDir(pred).filePath(QStringLiteral("predictions.json"))), qPrintable(list.error()));
        QVERIFY(list.of(QStringLiteral("a")).isEmpty());
        QVERIFY(QFile::remove(QDir(pred).filePath(QStringLiteral("predictions.json"))));
        QVERIFY(QDir().mkpath(QDir(pred).filePath(QStringLiteral("predictions.json")))); // cannot be read
        QVERIFY(!PredictionRecords::read(pred).error().isEmpty());
    }

    void aStreamBeingRewrittenHasNoRecord()
    {
        QTemporaryDir dir;
        QVERIFY(recordPredictions(dir.path(), {QStringLiteral("a"), QStringLiteral("b")}, record(QStringLiteral("m1"), 0.8)).ok());
        QVERIFY(forgetPredictions(dir.path(), {QStringLiteral("a")}).ok());
        QVERIFY(predictionRecord(dir.path(), QStringLiteral("a")).isEmpty()); // read with temperature 1 until recorded again
        QCOMPARE(predictionRecord(dir.path(), QStringLiteral("b")).value(QStringLiteral("temperature")).toDouble(), 0.8);
    }

    void aFolderWithOnlyLogitsKeepsItsTemperature()
    {
        QTemporaryDir dir;
        xtas::test::writeFile(dir.filePath(QStringLiteral("predictions.json")), R"({"bundle": "old", "temperature": 0.7})");
        xtas::test::writeFile(dir.filePath(QStringLiteral("a.logits.npy")), "not read here");
        QVERIFY(recordPredictions(dir.path(), {QStringLiteral("b")}, record(QStringLiteral("new"), 1.2)).ok());
        QCOMPARE(predictionRecord(dir.path(), QStringLiteral("a")).value(QStringLiteral("temperature")).toDouble(), 0.7);
    }

    void aFileThatCannotBeReadIsNotOverwritten()
    {
        // A predictions.json that is there but unreadable (here a folder of that name) holds records
        // nobody can see: writing must fail rather than replace them.
        QTemporaryDir dir;
        QVERIFY(QDir(dir.path()).mkdir(QStringLiteral("predictions.json")));
        const Expected<void> ok = recordPredictions(dir.path(), {QStringLiteral("a")}, record(QStringLiteral("m"), 2.0));
        QVERIFY(!ok.ok());
        QVERIFY2(ok.error().contains(QStringLiteral("predictions.json")), qPrintable(ok.error()));
        QVERIFY(QFileInfo(dir.filePath(QStringLiteral("predictions.json"))).isDir());
    }

    void aBrokenFileIsReplaced()
    {
        QTemporaryDir dir;
        xtas::test::writeFile(dir.filePath(QStringLiteral("predictions.json")), "{\"streams\": [tru");
        QVERIFY(predictionRecord(dir.path(), QStringLiteral("a")).isEmpty());
        QVERIFY(recordPredictions(dir.path(), {QStringLiteral("a")}, record(QStringLiteral("m"), 2.0)).ok());
        QCOMPARE(predictionRecord(dir.path(), QStringLiteral("a")).value(QStringLiteral("temperature")).toDouble(), 2.0);
    }

    void overlaysReadTheirOwnStreamsTemperature()
    {
        // Two streams with the same logits, written by models of temperature 1 and 2.
        QTemporaryDir dir;
        const Vocabulary vocab = Vocabulary::toyCarAssembly();
        const int T = 10, C = vocab.size();
        FloatMatrix logits(C, T, 0.0f);
        for (int t = 0; t < T; ++t)
            logits.set(t % C, t, 3.0f);
        for (const QString &s : {QStringLiteral("a"), QStringLiteral("b")})
            QVERIFY(writeNpy(dir.filePath(s + QStringLiteral(".logits.npy")), logits).ok());
        QVERIFY(recordPredictions(dir.path(), {QStringLiteral("a")}, record(QStringLiteral("m1"), 1.0)).ok());
        QVERIFY(recordPredictions(dir.path(), {QStringLiteral("b")}, record(QStringLiteral("m2"), 2.0)).ok());
        for (const auto &[stream, temperature] : {std::pair{QStringLiteral("a"), 1.0}, std::pair{QStringLiteral("b"), 2.0}}) {
            auto o = loadStreamOverlay(dir.path(), stream, vocab, T);
            QVERIFY2(o.ok() && o->has_value(), qPrintable(o ? QStringLiteral("nothing") : o.error()));
            const FloatMatrix probs = softmaxColumns(logits, temperature);
            for (int t = 0; t < T; ++t)
                QVERIFY2(std::fabs((*o)->probability(t % C, t) - probs.at(t % C, t)) < 1e-6f, qPrintable(stream));
        }
    }
};

QTEST_GUILESS_MAIN(TestPredictionsInfo)
#include "test_predictionsinfo.moc"
