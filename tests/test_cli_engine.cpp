// xtas train / predict / eval / score end to end on a small synthetic dataset, and their errors.
#include "data/npy.h"
#include "review/predictionsinfo.h"
#include "testutil.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QElapsedTimer>
#include <QImage>
#include <QSet>
#include <QTemporaryDir>
#include <QtTest>

using xtas::test::Run;
using xtas::test::runXtas;

class TestCliEngine : public QObject {
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QString m_data, m_bundle;
    const QStringList m_tiny{QStringLiteral("--stages"), QStringLiteral("2"), QStringLiteral("--layers"), QStringLiteral("3"),
                             QStringLiteral("--maps"), QStringLiteral("8"), QStringLiteral("--epochs"), QStringLiteral("2"),
                             QStringLiteral("--threads"), QStringLiteral("2")};

    QJsonObject readJson(const QString &path) { return QJsonDocument::fromJson(xtas::test::readFile(path)).object(); }

    // The robot_test predictions of the bundle, made on first use so every test function that
    // needs them runs alone too; empty (after a failed check) when predict failed.
    QString predictions()
    {
        const QString pred = m_dir.filePath(QStringLiteral("pred"));
        if (!QDir(pred).entryList({QStringLiteral("*.logits.npy")}).isEmpty())
            return pred;
        const Run p = runXtas({QStringLiteral("predict"), QStringLiteral("--model"), m_bundle, QStringLiteral("--data"), m_data,
                               QStringLiteral("--split"), QStringLiteral("robot_test"), QStringLiteral("--out"), pred});
        if (p.code != 0) {
            qWarning("xtas predict failed: %s", qPrintable(p.err));
            return QString();
        }
        return pred;
    }

private Q_SLOTS:
    void initTestCase()
    {
        m_data = m_dir.filePath(QStringLiteral("ds"));
        const Run synth = runXtas({QStringLiteral("synth"), QStringLiteral("--out"), m_data, QStringLiteral("--no-video"),
                                   QStringLiteral("--hand-train"), QStringLiteral("2"), QStringLiteral("--hand-val"), QStringLiteral("1"),
                                   QStringLiteral("--robot-train"), QStringLiteral("1"), QStringLiteral("--robot-val"), QStringLiteral("1"),
                                   QStringLiteral("--robot-test"), QStringLiteral("1"), QStringLiteral("--robot-cal"), QStringLiteral("1"),
                                   QStringLiteral("--length-scale"), QStringLiteral("0.3")});
        QVERIFY2(synth.code == 0, qPrintable(synth.err));
        m_bundle = m_dir.filePath(QStringLiteral("hand"));
        const Run train = runXtas(QStringList{QStringLiteral("train"), QStringLiteral("--data"), m_data, QStringLiteral("--domain"),
                                              QStringLiteral("hand"), QStringLiteral("--split"), QStringLiteral("train"), QStringLiteral("--val"),
                                              QStringLiteral("val"), QStringLiteral("--out"), m_bundle} + m_tiny);
        QVERIFY2(train.code == 0, qPrintable(train.err));
        QVERIFY2(train.err.contains(QStringLiteral("epoch 1/2 loss")), qPrintable(train.err));
        QVERIFY(train.err.contains(QStringLiteral("val_acc")));
        QVERIFY(train.err.contains(QStringLiteral("eta")));
    }

    void bundleDescribesTheRun()
    {
        const QJsonObject m = readJson(m_bundle + QStringLiteral("/model.json"));
        QCOMPARE(m.value(QStringLiteral("arch")).toString(), QStringLiteral("mstcnpp"));
        QCOMPARE(m.value(QStringLiteral("feature_dim")).toInt(), 192);
        QCOMPARE(m.value(QStringLiteral("vocabulary")).toArray().size(), 22);
        QVERIFY(m.value(QStringLiteral("parameters")).toDouble() > 1000);
        QCOMPARE(m.value(QStringLiteral("config")).toObject().value(QStringLiteral("stages")).toInt(), 2);
        QCOMPARE(m.value(QStringLiteral("recipe")).toObject().value(QStringLiteral("epochs")).toInt(), 2);
        QCOMPARE(m.value(QStringLiteral("seed")).toString(), QStringLiteral("42"));
        QVERIFY(m.value(QStringLiteral("init")).isNull());
        QCOMPARE(m.value(QStringLiteral("data")).toObject().value(QStringLiteral("split")).toString(), QStringLiteral("hand_train"));
        const QJsonArray history = m.value(QStringLiteral("history")).toArray();
        QCOMPARE(history.size(), 2);
        const QJsonObject e = history[1].toObject();
        for (const char *key : {"epoch", "train_loss", "lr", "seconds", "val"})
            QVERIFY2(e.contains(QLatin1String(key)), key);
        QVERIFY(e.value(QStringLiteral("val")).toObject().contains(QStringLiteral("edit")));
        QVERIFY(QFileInfo::exists(m_bundle + QStringLiteral("/model.pt")));
    }

    void predictEvalAndScoreAgree()
    {
        const QString pred = predictions();
        QVERIFY(!pred.isEmpty());
        const QStringList testStreams = QString::fromUtf8(xtas::test::readFile(m_data + QStringLiteral("/splits/robot_test.bundle")))
                                            .remove(QStringLiteral(".txt")).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
        QCOMPARE(testStreams.size(), 2);
        for (const QString &stream : testStreams) {
            auto logits = xtas::readNpyMatrix(pred + QLatin1Char('/') + stream + QStringLiteral(".logits.npy"));
            QVERIFY2(logits.ok(), qPrintable(logits.error()));
            QCOMPARE(logits->rows(), 22);
            const QList<QByteArray> labels = xtas::test::readFile(pred + QLatin1Char('/') + stream + QStringLiteral(".txt")).split('\n');
            QCOMPARE(labels.size() - 1, logits->cols());
        }
        const Run eval = runXtas({QStringLiteral("eval"), QStringLiteral("--model"), m_bundle, QStringLiteral("--data"), m_data,
                                  QStringLiteral("--split"), QStringLiteral("robot_test"), QStringLiteral("--json")});
        QVERIFY2(eval.code == 0, qPrintable(eval.err));
        const QJsonObject e = QJsonDocument::fromJson(eval.out.toUtf8()).object();
        QCOMPARE(e.value(QStringLiteral("videos")).toInt(), 2);
        const Run score = runXtas({QStringLiteral("score"), QStringLiteral("--gt"), m_data + QStringLiteral("/groundTruth"),
                                   QStringLiteral("--pred"), pred, QStringLiteral("--bg"), QString(), QStringLiteral("--json")});
        QVERIFY2(score.code == 0, qPrintable(score.err));
        const QJsonObject s = QJsonDocument::fromJson(score.out.toUtf8()).object();
        for (const char *key : {"acc", "edit", "f1_10", "f1_25", "f1_50", "frames"})
            QVERIFY2(std::abs(s.value(QLatin1String(key)).toDouble() - e.value(QLatin1String(key)).toDouble()) < 1e-9, key);
    }

    void vlmSimulatedOnPredictions()
    {
        const QString pred = predictions(), out = m_dir.filePath(QStringLiteral("vlm"));
        QVERIFY(!pred.isEmpty());
        const Run r = runXtas({QStringLiteral("vlm"), QStringLiteral("--data"), m_data, QStringLiteral("--pred"), pred, QStringLiteral("--split"),
                               QStringLiteral("robot_test"), QStringLiteral("--endpoint"), QStringLiteral("simulate:accuracy=0.6"), QStringLiteral("--out"), out,
                               QStringLiteral("--json")});
        QVERIFY2(r.code == 0, qPrintable(r.err));
        QVERIFY(r.err.contains(QStringLiteral("SIMULATED VLM")));
        const QJsonObject j = readJson(out + QStringLiteral("/suggestions.json"));
        QVERIFY(j.value(QStringLiteral("simulated")).toBool());
        QCOMPARE(j.value(QStringLiteral("rule")).toString(), QStringLiteral("edit-safe"));
        const QJsonArray streams = j.value(QStringLiteral("streams")).toArray();
        QCOMPARE(streams.size(), 2);
        for (const QJsonValue &v : streams) {
            const QJsonObject s = v.toObject();
            for (const char *key : {"stream", "flagged", "queries", "edit_before", "edit_after", "accepted", "suggestions"})
                QVERIFY2(s.contains(QLatin1String(key)), key);
            QVERIFY(s.value(QStringLiteral("edit_after")).toDouble() >= s.value(QStringLiteral("edit_before")).toDouble()); // edit-safe
            for (const QJsonValue &sv : s.value(QStringLiteral("suggestions")).toArray())
                for (const char *key : {"start", "end", "mode", "current", "suggested", "accepted", "answer"})
                    QVERIFY2(sv.toObject().contains(QLatin1String(key)), key);
            QVERIFY(QFileInfo::exists(out + QLatin1Char('/') + s.value(QStringLiteral("stream")).toString() + QStringLiteral(".txt")));
        }
        // set-safe needs conformal thresholds; a bad endpoint is a usage error.
        QCOMPARE(runXtas({QStringLiteral("vlm"), QStringLiteral("--data"), m_data, QStringLiteral("--pred"), pred, QStringLiteral("--split"), QStringLiteral("robot_test"),
                          QStringLiteral("--endpoint"), QStringLiteral("simulate:accuracy=0.6"), QStringLiteral("--accept"), QStringLiteral("set-safe"),
                          QStringLiteral("--out"), out}).code, 2);
        QCOMPARE(runXtas({QStringLiteral("vlm"), QStringLiteral("--data"), m_data, QStringLiteral("--pred"), pred, QStringLiteral("--split"), QStringLiteral("robot_test"),
                          QStringLiteral("--endpoint"), QStringLiteral("gopher://x"), QStringLiteral("--out"), out}).code, 2);
    }

    void fineTuneRecordsItsSource()
    {
        const QString ft = m_dir.filePath(QStringLiteral("ft"));
        const Run r = runXtas(QStringList{QStringLiteral("train"), QStringLiteral("--data"), m_data, QStringLiteral("--domain"), QStringLiteral("robot"),
                                          QStringLiteral("--init"), m_bundle, QStringLiteral("--out"), ft, QStringLiteral("--epochs"), QStringLiteral("1")});
        QVERIFY2(r.code == 0, qPrintable(r.err));
        QCOMPARE(readJson(ft + QStringLiteral("/model.json")).value(QStringLiteral("init")).toString(), QFileInfo(m_bundle).absoluteFilePath());
        QCOMPARE(readJson(ft + QStringLiteral("/model.json")).value(QStringLiteral("config")).toObject().value(QStringLiteral("feature_maps")).toInt(), 8);
    }

    void sigtermLeavesAResumableBundle()
    {
        const QString out = m_dir.filePath(QStringLiteral("interrupted"));
        QProcess p;
        p.start(QStringLiteral(XTAS_BIN), QStringList{QStringLiteral("train"), QStringLiteral("--data"), m_data, QStringLiteral("--domain"),
                                                      QStringLiteral("hand"), QStringLiteral("--out"), out, QStringLiteral("--stages"), QStringLiteral("2"),
                                                      QStringLiteral("--layers"), QStringLiteral("3"), QStringLiteral("--maps"), QStringLiteral("8"),
                                                      QStringLiteral("--epochs"), QStringLiteral("100000")});
        QByteArray err;
        QElapsedTimer timer;
        timer.start();
        while (!err.contains("epoch 2/") && timer.elapsed() < 120000) {
            p.waitForReadyRead(1000);
            err += p.readAllStandardError();
        }
        QVERIFY2(err.contains("epoch 2/"), err.constData());
        p.terminate(); // SIGTERM, as Ctrl-C's SIGINT
        QVERIFY(p.waitForFinished(60000));
        err += p.readAllStandardError();
        QCOMPARE(p.exitCode(), 130);
        QVERIFY2(err.contains("resume with --resume"), err.constData());
        const QJsonObject m = readJson(out + QStringLiteral("/model.json"));
        QCOMPARE(m.value(QStringLiteral("state")).toString(), QStringLiteral("interrupted"));
        const int done = m.value(QStringLiteral("history")).toArray().size();
        QVERIFY(done >= 2);
        // The interrupted bundle is usable as it is.
        const Run eval = runXtas({QStringLiteral("eval"), QStringLiteral("--model"), out, QStringLiteral("--data"), m_data, QStringLiteral("--split"), QStringLiteral("robot_test")});
        QVERIFY2(eval.code == 0, qPrintable(eval.err));
    }

    void errorsNameTheFile()
    {
        const Run emptySplit = runXtas({QStringLiteral("train"), QStringLiteral("--data"), m_data, QStringLiteral("--split"), QStringLiteral("nope"),
                                        QStringLiteral("--out"), m_dir.filePath(QStringLiteral("x"))});
        QCOMPARE(emptySplit.code, 1);
        QVERIFY2(emptySplit.err.contains(QStringLiteral("the split \"nope\" has no streams")), qPrintable(emptySplit.err));
        const Run again = runXtas(QStringList{QStringLiteral("train"), QStringLiteral("--data"), m_data, QStringLiteral("--domain"), QStringLiteral("hand"),
                                              QStringLiteral("--out"), m_bundle} + m_tiny);
        QCOMPARE(again.code, 1);
        QVERIFY(again.err.contains(QStringLiteral("a model bundle is already there")));
        const Run resumeDone = runXtas(QStringList{QStringLiteral("train"), QStringLiteral("--data"), m_data, QStringLiteral("--domain"), QStringLiteral("hand"),
                                                   QStringLiteral("--out"), m_bundle, QStringLiteral("--resume")} + m_tiny);
        QCOMPARE(resumeDone.code, 1);
        QVERIFY(resumeDone.err.contains(QStringLiteral("nothing to resume")));
        QCOMPARE(runXtas({QStringLiteral("train"), QStringLiteral("--data"), m_data, QStringLiteral("--out"), QStringLiteral("x"), QStringLiteral("--arch"), QStringLiteral("lstm")}).code, 2);
        const Run noVal = runXtas({QStringLiteral("train"), QStringLiteral("--data"), m_data, QStringLiteral("--out"), m_dir.filePath(QStringLiteral("x")),
                                   QStringLiteral("--validate-every"), QStringLiteral("5")});
        QCOMPARE(noVal.code, 2);
        QVERIFY2(noVal.err.contains(QStringLiteral("--validate-every: needs --val")), qPrintable(noVal.err));
        QVERIFY(!QFileInfo::exists(m_dir.filePath(QStringLiteral("x"))));

        // Features of another dimension than the model's.
        const QString other = m_dir.filePath(QStringLiteral("ds64"));
        QCOMPARE(runXtas({QStringLiteral("synth"), QStringLiteral("--out"), other, QStringLiteral("--no-video"), QStringLiteral("--feature-dim"), QStringLiteral("64"),
                          QStringLiteral("--hand-train"), QStringLiteral("1"), QStringLiteral("--hand-val"), QStringLiteral("0"), QStringLiteral("--robot-train"), QStringLiteral("0"),
                          QStringLiteral("--robot-val"), QStringLiteral("0"), QStringLiteral("--robot-test"), QStringLiteral("1"), QStringLiteral("--robot-cal"), QStringLiteral("0"),
                          QStringLiteral("--length-scale"), QStringLiteral("0.2")}).code, 0);
        const Run dim = runXtas({QStringLiteral("eval"), QStringLiteral("--model"), m_bundle, QStringLiteral("--data"), other, QStringLiteral("--split"), QStringLiteral("robot_test")});
        QCOMPARE(dim.code, 1);
        QVERIFY2(dim.err.contains(QStringLiteral("feature dimension 64, expected 192 (the model's)")), qPrintable(dim.err));
        QVERIFY(dim.err.contains(QStringLiteral("features/robot_001_")));

        // A corrupt model.pt.
        const QString broken = m_dir.filePath(QStringLiteral("broken"));
        QDir().mkpath(broken);
        QFile::copy(m_bundle + QStringLiteral("/model.json"), broken + QStringLiteral("/model.json"));
        xtas::test::writeFile(broken + QStringLiteral("/model.pt"), QByteArray(1000, 'x'));
        const Run corrupt = runXtas({QStringLiteral("eval"), QStringLiteral("--model"), broken, QStringLiteral("--data"), m_data, QStringLiteral("--split"), QStringLiteral("robot_test")});
        QCOMPARE(corrupt.code, 1);
        QVERIFY2(corrupt.err.contains(broken + QStringLiteral("/model.pt: the file does not match model.json")), qPrintable(corrupt.err));
        const Run missing = runXtas({QStringLiteral("predict"), QStringLiteral("--model"), m_dir.filePath(QStringLiteral("none")), QStringLiteral("--data"), m_data,
                                     QStringLiteral("--split"), QStringLiteral("robot_test"), QStringLiteral("--out"), m_dir.filePath(QStringLiteral("p2"))});
        QCOMPARE(missing.code, 1);
        QVERIFY(missing.err.contains(QStringLiteral("model bundle folder not found")));
    }

    void calibrateThenPredictWritesSets()
    {
        const QString bundle = m_dir.filePath(QStringLiteral("calibrated"));
        QVERIFY(QDir().mkpath(bundle));
        for (const QString &f : {QStringLiteral("model.json"), QStringLiteral("model.pt")})
            QVERIFY(QFile::copy(m_bundle + QLatin1Char('/') + f, bundle + QLatin1Char('/') + f));
        const Run cal = runXtas({QStringLiteral("calibrate"), QStringLiteral("--model"), bundle, QStringLiteral("--data"), m_data, QStringLiteral("--alpha"), QStringLiteral("0.1")});
        QVERIFY2(cal.code == 0, qPrintable(cal.err));
        const QJsonObject c = readJson(bundle + QStringLiteral("/model.json")).value(QStringLiteral("calibration")).toObject();
        QVERIFY(c.value(QStringLiteral("temperature")).toDouble() > 0);
        QCOMPARE(c.value(QStringLiteral("conformal")).toObject().value(QStringLiteral("alpha")).toString(), QStringLiteral("0.1"));
        QCOMPARE(c.value(QStringLiteral("conformal")).toObject().value(QStringLiteral("classwise")).toObject().value(QStringLiteral("q")).toArray().size(), 22);
        QVERIFY(c.value(QStringLiteral("nll_after")).toDouble() <= c.value(QStringLiteral("nll_before")).toDouble());

        const QString pred = m_dir.filePath(QStringLiteral("calpred"));
        const Run p = runXtas({QStringLiteral("predict"), QStringLiteral("--model"), bundle, QStringLiteral("--data"), m_data,
                               QStringLiteral("--split"), QStringLiteral("robot_test"), QStringLiteral("--out"), pred});
        QVERIFY2(p.code == 0, qPrintable(p.err));
        const QString stream = QDir(pred).entryList({QStringLiteral("*.sets.npy")}).value(0).chopped(9);
        QVERIFY(!stream.isEmpty());
        auto sets = xtas::readNpyByteMatrix(pred + QLatin1Char('/') + stream + QStringLiteral(".sets.npy"));
        auto size = xtas::readNpyMatrix(pred + QLatin1Char('/') + stream + QStringLiteral(".setsize.npy"));
        auto conf = xtas::readNpyMatrix(pred + QLatin1Char('/') + stream + QStringLiteral(".confidence.npy"));
        QVERIFY(sets.ok() && size.ok() && conf.ok());
        QCOMPARE(sets->rows, 22);
        QCOMPARE(size->cols(), sets->cols);
        for (int t = 0; t < sets->cols; ++t) {
            int members = 0;
            for (int k = 0; k < 22; ++k)
                members += sets->at(k, t);
            QCOMPARE(size->at(0, t), float(members));
            QVERIFY(conf->at(0, t) > 1.0f / 22 - 1e-6f && conf->at(0, t) <= 1.0f + 1e-6f);
        }
        // Another model (uncalibrated) into the same folder on another split: each stream keeps the
        // record of the model that wrote it, the temperature its logits are read with included.
        const Run other = runXtas({QStringLiteral("predict"), QStringLiteral("--model"), m_bundle, QStringLiteral("--data"), m_data,
                                   QStringLiteral("--split"), QStringLiteral("robot_val"), QStringLiteral("--out"), pred});
        QVERIFY2(other.code == 0, qPrintable(other.err));
        const QJsonObject streams = readJson(pred + QStringLiteral("/predictions.json")).value(QStringLiteral("streams")).toObject();
        QCOMPARE(streams.size(), 4); // the two views of one robot_test and of one robot_val demonstration
        int testStreams = 0;
        for (const QString &name : streams.keys()) {
            const QJsonObject r = streams.value(name).toObject();
            const bool test = r.value(QStringLiteral("split")).toString() == QLatin1String("robot_test");
            testStreams += test;
            QCOMPARE(QFileInfo::exists(pred + QLatin1Char('/') + name + QStringLiteral(".sets.npy")), test);
            QCOMPARE(r.value(QStringLiteral("bundle")).toString(), test ? bundle : m_bundle);
            QCOMPARE(r.value(QStringLiteral("temperature")).toDouble(), test ? c.value(QStringLiteral("temperature")).toDouble() : 1.0);
            QCOMPARE(r.value(QStringLiteral("sets")).toString(), test ? QStringLiteral("global") : QString());
            QCOMPARE(r.value(QStringLiteral("split")).toString(), test ? QStringLiteral("robot_test") : QStringLiteral("robot_val"));
        }
        QCOMPARE(testStreams, 2);
    }

    // predict writes and records its streams 64 at a time (predictions.json is rewritten per batch,
    // not per stream): a split of 66 streams crosses that boundary, and every stream of both
    // batches has its files and its record.
    void predictRecordsStreamsPastOneBatch()
    {
        const QString data = m_dir.filePath(QStringLiteral("ds66"));
        const Run synth = runXtas({QStringLiteral("synth"), QStringLiteral("--out"), data, QStringLiteral("--no-video"),
                                   QStringLiteral("--hand-train"), QStringLiteral("1"), QStringLiteral("--hand-val"), QStringLiteral("0"),
                                   QStringLiteral("--robot-train"), QStringLiteral("0"), QStringLiteral("--robot-val"), QStringLiteral("0"),
                                   QStringLiteral("--robot-test"), QStringLiteral("33"), QStringLiteral("--robot-cal"), QStringLiteral("0"),
                                   QStringLiteral("--length-scale"), QStringLiteral("0.05")});
        QVERIFY2(synth.code == 0, qPrintable(synth.err));
        const QString pred = m_dir.filePath(QStringLiteral("pred66"));
        const Run predict = runXtas({QStringLiteral("predict"), QStringLiteral("--model"), m_bundle, QStringLiteral("--data"), data,
                                     QStringLiteral("--split"), QStringLiteral("robot_test"), QStringLiteral("--out"), pred});
        QVERIFY2(predict.code == 0, qPrintable(predict.err));
        QVERIFY2(predict.err.contains(QStringLiteral("[66/66]")), qPrintable(predict.err.right(300)));
        const QJsonObject streams = readJson(pred + QStringLiteral("/predictions.json")).value(QStringLiteral("streams")).toObject();
        QCOMPARE(streams.size(), 66);
        for (const QString &name : streams.keys()) {
            QVERIFY2(QFileInfo::exists(pred + QLatin1Char('/') + name + QStringLiteral(".logits.npy")), qPrintable(name));
            QVERIFY2(QFileInfo::exists(pred + QLatin1Char('/') + name + QStringLiteral(".txt")), qPrintable(name));
            QCOMPARE(streams.value(name).toObject().value(QStringLiteral("split")).toString(), QStringLiteral("robot_test"));
        }
    }

    // xtas vlm reads each stream's logits with the temperature its predictions.json record gives
    // (with or without --model), else --model's, else 1; it warns when --model did not predict the
    // stream. The same temperature gives the same flags and answers.
    void vlmReadsEachStreamsTemperature()
    {
        const QString bundle = m_dir.filePath(QStringLiteral("vlmcal"));
        QVERIFY(QDir().mkpath(bundle));
        for (const QString &f : {QStringLiteral("model.json"), QStringLiteral("model.pt")})
            QVERIFY(QFile::copy(m_bundle + QLatin1Char('/') + f, bundle + QLatin1Char('/') + f));
        const Run cal = runXtas({QStringLiteral("calibrate"), QStringLiteral("--model"), bundle, QStringLiteral("--data"), m_data});
        QVERIFY2(cal.code == 0, qPrintable(cal.err));
        const double t = readJson(bundle + QStringLiteral("/model.json")).value(QStringLiteral("calibration")).toObject().value(QStringLiteral("temperature")).toDouble();
        QVERIFY(t > 0 && std::abs(t - 1.0) > 1e-6);
        const QString pred = m_dir.filePath(QStringLiteral("vlmcalpred"));
        const Run p = runXtas({QStringLiteral("predict"), QStringLiteral("--model"), bundle, QStringLiteral("--data"), m_data,
                               QStringLiteral("--split"), QStringLiteral("robot_test"), QStringLiteral("--out"), pred});
        QVERIFY2(p.code == 0, qPrintable(p.err));
        // The same predictions without their records (a folder from elsewhere).
        const QString bare = m_dir.filePath(QStringLiteral("vlmbarepred"));
        QVERIFY(QDir().mkpath(bare));
        for (const QString &f : QDir(pred).entryList({QStringLiteral("*.txt"), QStringLiteral("*.logits.npy")}, QDir::Files))
            QVERIFY(QFile::copy(pred + QLatin1Char('/') + f, bare + QLatin1Char('/') + f));
        const auto vlm = [&](const QString &folder, const QStringList &extra, const QString &out) {
            return runXtas(QStringList{QStringLiteral("vlm"), QStringLiteral("--data"), m_data, QStringLiteral("--pred"), folder, QStringLiteral("--split"),
                                       QStringLiteral("robot_test"), QStringLiteral("--endpoint"), QStringLiteral("simulate:accuracy=0.6"),
                                       QStringLiteral("--out"), m_dir.filePath(out)} + extra);
        };
        const auto streams = [&](const QString &out) {
            return readJson(m_dir.filePath(out) + QStringLiteral("/suggestions.json")).value(QStringLiteral("streams")).toArray();
        };
        const auto temperatures = [&](const QString &out) {
            QList<double> ts;
            for (const QJsonValue &v : streams(out))
                ts.append(v.toObject().value(QStringLiteral("temperature")).toDouble(-1));
            return ts;
        };
        const Run own = vlm(pred, {}, QStringLiteral("vlm-recorded"));
        QVERIFY2(own.code == 0 && !own.err.contains(QStringLiteral("warning")), qPrintable(own.err));
        QCOMPARE(temperatures(QStringLiteral("vlm-recorded")), QList<double>({t, t}));
        // --model named another way (a trailing slash): the same bundle, no warning, the same answers.
        const Run same = vlm(pred, {QStringLiteral("--model"), bundle + QLatin1Char('/')}, QStringLiteral("vlm-same"));
        QVERIFY2(same.code == 0 && !same.err.contains(QStringLiteral("warning")), qPrintable(same.err));
        QCOMPARE(temperatures(QStringLiteral("vlm-same")), QList<double>({t, t}));
        QCOMPARE(streams(QStringLiteral("vlm-same")), streams(QStringLiteral("vlm-recorded")));
        // Another --model: the recorded temperature still reads the logits; its thresholds would
        // make the sets, so each stream is named in a warning.
        const Run other = vlm(pred, {QStringLiteral("--model"), m_bundle}, QStringLiteral("vlm-other"));
        QVERIFY2(other.code == 0, qPrintable(other.err));
        QCOMPARE(other.err.count(QStringLiteral("warning:")), 2);
        QVERIFY2(other.err.contains(QStringLiteral("was predicted by ") + bundle), qPrintable(other.err));
        QCOMPARE(temperatures(QStringLiteral("vlm-other")), QList<double>({t, t}));
        // No records: --model's temperature, else 1.
        const Run bareModel = vlm(bare, {QStringLiteral("--model"), bundle}, QStringLiteral("vlm-bare-model"));
        QVERIFY2(bareModel.code == 0, qPrintable(bareModel.err));
        QCOMPARE(temperatures(QStringLiteral("vlm-bare-model")), QList<double>({t, t}));
        QCOMPARE(streams(QStringLiteral("vlm-bare-model")), streams(QStringLiteral("vlm-recorded")));
        const Run bareAlone = vlm(bare, {}, QStringLiteral("vlm-bare"));
        QVERIFY2(bareAlone.code == 0, qPrintable(bareAlone.err));
        QCOMPARE(temperatures(QStringLiteral("vlm-bare")), QList<double>({1.0, 1.0}));
        // A record that makes no sense is named and not used.
        xtas::test::writeFile(pred + QStringLiteral("/predictions.json"), R"({"streams": {}})");
        QVERIFY(xtas::recordPredictions(pred, QDir(pred).entryList({QStringLiteral("*.txt")}, QDir::Files).replaceInStrings(QStringLiteral(".txt"), QString()),
                                  QJsonObject{{QStringLiteral("temperature"), -2}}));
        const Run broken = vlm(pred, {}, QStringLiteral("vlm-broken"));
        QVERIFY2(broken.code == 0 && broken.err.contains(QStringLiteral("predictions.json: stream")), qPrintable(broken.err));
        QCOMPARE(temperatures(QStringLiteral("vlm-broken")), QList<double>({1.0, 1.0}));
    }

    void conformalFromPredictionFolders()
    {
        for (const QString &split : {QStringLiteral("robot_val"), QStringLiteral("robot_cal"), QStringLiteral("robot_test")})
            QCOMPARE(runXtas({QStringLiteral("predict"), QStringLiteral("--model"), m_bundle, QStringLiteral("--data"), m_data, QStringLiteral("--split"), split,
                              QStringLiteral("--out"), m_dir.filePath(QStringLiteral("cp/") + split)}).code, 0);
        const QStringList common{QStringLiteral("conformal"), QStringLiteral("--cal"), m_dir.filePath(QStringLiteral("cp/robot_cal")),
                                 QStringLiteral("--test"), m_dir.filePath(QStringLiteral("cp/robot_test")), QStringLiteral("--gt"),
                                 m_data + QStringLiteral("/groundTruth"), QStringLiteral("--mapping"), m_data + QStringLiteral("/mapping.txt")};
        const Run one = runXtas(common + QStringList{QStringLiteral("--val"), m_dir.filePath(QStringLiteral("cp/robot_val")), QStringLiteral("--alpha"),
                                                     QStringLiteral("0.07"), QStringLiteral("--method"), QStringLiteral("both"), QStringLiteral("--json")});
        QVERIFY2(one.code == 0, qPrintable(one.err));
        const QJsonObject j = QJsonDocument::fromJson(one.out.toUtf8()).object();
        QCOMPARE(j.value(QStringLiteral("alpha")).toDouble(), 0.07);
        QVERIFY(j.value(QStringLiteral("temperature")).toDouble() > 0);
        for (const char *method : {"global", "classwise"}) {
            const QJsonObject m = j.value(QLatin1String(method)).toObject();
            for (const char *key : {"q", "coverage", "mean_set_size", "empty_rate", "per_video_coverage"})
                QVERIFY2(m.contains(QLatin1String(key)), key);
            const QJsonObject spread = m.value(QStringLiteral("per_video_coverage")).toObject();
            QVERIFY(spread.value(QStringLiteral("min")).toDouble() <= spread.value(QStringLiteral("median")).toDouble());
            QVERIFY(spread.value(QStringLiteral("median")).toDouble() <= spread.value(QStringLiteral("max")).toDouble());
        }
        QCOMPARE(j.value(QStringLiteral("classwise")).toObject().value(QStringLiteral("q")).toArray().size(), 22);
        QVERIFY(j.value(QStringLiteral("classwise")).toObject().contains(QStringLiteral("kappa")));

        const QString out = m_dir.filePath(QStringLiteral("cpout"));
        const Run levels = runXtas(common + QStringList{QStringLiteral("--temperature"), QStringLiteral("1.5"), QStringLiteral("--levels"),
                                                        QStringLiteral("0.80,0.90,0.99"), QStringLiteral("--out"), out, QStringLiteral("--json")});
        QVERIFY2(levels.code == 0, qPrintable(levels.err));
        const QJsonArray all = QJsonDocument::fromJson(levels.out.toUtf8()).object().value(QStringLiteral("levels")).toArray();
        QCOMPARE(all.size(), 3);
        // Coverage does not fall as the target rises.
        QVERIFY(all[2].toObject().value(QStringLiteral("global")).toObject().value(QStringLiteral("coverage")).toDouble() >=
                all[0].toObject().value(QStringLiteral("global")).toObject().value(QStringLiteral("coverage")).toDouble());
        QCOMPARE(QString::fromUtf8(xtas::test::readFile(out + QStringLiteral("/conformal.csv"))).count(QLatin1Char('\n')), 1 + 3 * 2);
        for (const char *plot : {"coverage.png", "set_size.png"}) {
            const QImage image(out + QLatin1Char('/') + QLatin1String(plot));
            QVERIFY2(image.width() > 600, plot);
            QSet<QRgb> colours;
            for (int y = 0; y < image.height(); y += 3)
                for (int x = 0; x < image.width(); x += 3)
                    colours.insert(image.pixel(x, y));
            QVERIFY(colours.size() > 5); // axes, curves, text: not a blank image
        }
        QVERIFY(xtas::test::readFile(out + QStringLiteral("/coverage.svg")).contains("<polyline"));

        // Usage errors and bad inputs.
        QCOMPARE(runXtas(common + QStringList{QStringLiteral("--alpha"), QStringLiteral("0.1")}).code, 2); // neither --val nor --temperature
        QCOMPARE(runXtas(common + QStringList{QStringLiteral("--temperature"), QStringLiteral("1"), QStringLiteral("--alpha"), QStringLiteral("1.5")}).code, 2);
        xtas::test::writeFile(m_dir.filePath(QStringLiteral("cp/robot_cal/ghost.logits.npy")), xtas::test::readFile(
            m_dir.filePath(QStringLiteral("cp/robot_test/")) + QDir(m_dir.filePath(QStringLiteral("cp/robot_test"))).entryList({QStringLiteral("*.logits.npy")}).value(0)));
        const Run ghost = runXtas(common + QStringList{QStringLiteral("--temperature"), QStringLiteral("1"), QStringLiteral("--alpha"), QStringLiteral("0.1")});
        QCOMPARE(ghost.code, 1);
        QVERIFY2(ghost.err.contains(QStringLiteral("groundTruth/ghost.txt: file not found")), qPrintable(ghost.err));
    }

    void transferExperimentWritesTheTable()
    {
        const QString out = m_dir.filePath(QStringLiteral("transfer"));
        const Run r = runXtas({QStringLiteral("experiment"), QStringLiteral("transfer"), QStringLiteral("--data"), m_data, QStringLiteral("--seeds"),
                               QStringLiteral("1,2"), QStringLiteral("--epochs"), QStringLiteral("1"), QStringLiteral("--out"), out,
                               QStringLiteral("--vlm"), QStringLiteral("simulate:accuracy=0.8")});
        QVERIFY2(r.code == 0, qPrintable(r.err));
        QVERIFY(r.out.contains(QStringLiteral("| Hand-Only |")));
        QVERIFY(r.out.contains(QStringLiteral("| Human-to-Robot |")));
        QVERIFY(r.out.contains(QStringLiteral("synthetic data")));
        const QJsonObject j = readJson(out + QStringLiteral("/transfer.json"));
        const QJsonArray rows = j.value(QStringLiteral("rows")).toArray();
        QCOMPARE(rows.size(), 4);
        QCOMPARE(rows[3].toObject().value(QStringLiteral("method")).toString(), QStringLiteral("+ VLM (simulated)"));
        QVERIFY(j.value(QStringLiteral("vlm")).toString().contains(QStringLiteral("SIMULATED")));
        QVERIFY(r.out.contains(QStringLiteral("| + VLM (simulated) |")));
        QCOMPARE(rows[2].toObject().value(QStringLiteral("seeds")).toArray().size(), 2);
        QVERIFY(rows[2].toObject().value(QStringLiteral("seeds")).toArray()[0].toObject().value(QStringLiteral("command")).toString().contains(QStringLiteral("--init")));
        // The fine-tuned run starts from that seed's Hand-Only bundle.
        QCOMPARE(readJson(out + QStringLiteral("/bundles/human_to_robot_s1/model.json")).value(QStringLiteral("init")).toString(),
                 QFileInfo(out + QStringLiteral("/bundles/hand_only_s1")).absoluteFilePath());
        const QString csv = QString::fromUtf8(xtas::test::readFile(out + QStringLiteral("/transfer.csv")));
        QCOMPARE(csv.count(QLatin1Char('\n')), 1 + 4 * 2);
        // Rerunning reuses the finished runs.
        const Run again = runXtas({QStringLiteral("experiment"), QStringLiteral("transfer"), QStringLiteral("--data"), m_data, QStringLiteral("--seeds"),
                                   QStringLiteral("1,2"), QStringLiteral("--epochs"), QStringLiteral("1"), QStringLiteral("--out"), out,
                                   QStringLiteral("--vlm"), QStringLiteral("simulate:accuracy=0.8")});
        QCOMPARE(again.code, 0);
        QCOMPARE(again.err.count(QStringLiteral("reusing the finished")), 6);
        QCOMPARE(again.out.section(QStringLiteral("Produced by"), 0, 0), r.out.section(QStringLiteral("Produced by"), 0, 0));

        // The conformal study over the transfer experiment's two robot regimes.
        const QString study = m_dir.filePath(QStringLiteral("cstudy"));
        const Run c = runXtas({QStringLiteral("experiment"), QStringLiteral("conformal"), QStringLiteral("--data"), m_data, QStringLiteral("--transfer"), out,
                               QStringLiteral("--seed"), QStringLiteral("2"), QStringLiteral("--out"), study});
        QVERIFY2(c.code == 0, qPrintable(c.err));
        QVERIFY(c.out.contains(QStringLiteral("## Robot-Only")));
        QVERIFY(c.out.contains(QStringLiteral("## Human-to-Robot")));
        QCOMPARE(c.out.count(QStringLiteral("| 93% |")), 2);
        QCOMPARE(QString::fromUtf8(xtas::test::readFile(study + QStringLiteral("/conformal.csv"))).count(QLatin1Char('\n')), 1 + 2 * 7 * 2);
        QVERIFY(QFileInfo::exists(study + QStringLiteral("/set_size.png")));
        const Run missing = runXtas({QStringLiteral("experiment"), QStringLiteral("conformal"), QStringLiteral("--data"), m_data, QStringLiteral("--transfer"), out,
                                     QStringLiteral("--seed"), QStringLiteral("9"), QStringLiteral("--out"), study});
        QCOMPARE(missing.code, 1);
        QVERIFY(missing.err.contains(QStringLiteral("run `xtas experiment transfer`")));

        // The mistakes study over the Human-to-Robot bundles, with the detector alone on a second dataset.
        const QString mstudy = m_dir.filePath(QStringLiteral("mstudy"));
        const Run m = runXtas({QStringLiteral("experiment"), QStringLiteral("mistakes"), QStringLiteral("--data"), m_data, QStringLiteral("--transfer"), out,
                               QStringLiteral("--seeds"), QStringLiteral("1,2"), QStringLiteral("--detector-data"), m_data, QStringLiteral("--out"), mstudy});
        QVERIFY2(m.code == 0, qPrintable(m.err));
        QVERIFY(m.out.contains(QStringLiteral("## Robot test split")));
        QVERIFY(m.out.contains(QStringLiteral("## The detector alone on a mistake-rich dataset")));
        const QJsonObject mj = readJson(mstudy + QStringLiteral("/mistakes.json"));
        QCOMPARE(mj.value(QStringLiteral("mistake_rich")).toObject().value(QStringLiteral("robot_test")).toArray().size(), 3);
        QVERIFY(QFileInfo::exists(mstudy + QStringLiteral("/TASK_rich_robot_train.json")));

        // The intention study: causal models per seed beside the transfer bundles' offline ones.
        const QString istudy = m_dir.filePath(QStringLiteral("istudy"));
        const Run i = runXtas({QStringLiteral("experiment"), QStringLiteral("intention"), QStringLiteral("--data"), m_data, QStringLiteral("--transfer"), out,
                               QStringLiteral("--seeds"), QStringLiteral("1,2"), QStringLiteral("--epochs"), QStringLiteral("1"), QStringLiteral("--out"), istudy});
        QVERIFY2(i.code == 0, qPrintable(i.err));
        QVERIFY(i.out.contains(QStringLiteral("## The price of going online")));
        QVERIFY(i.out.contains(QStringLiteral("| Causal |")));
        QVERIFY(QFileInfo::exists(istudy + QStringLiteral("/intention.json")));
        QVERIFY(QFileInfo::exists(istudy + QStringLiteral("/intention_next_coverage.png")));
        // Offline bundles trained otherwise (epochs or dropout masks) are refused, naming both.
        for (const QStringList &other : {QStringList{QStringLiteral("--epochs"), QStringLiteral("2")},
                                         QStringList{QStringLiteral("--epochs"), QStringLiteral("1"), QStringLiteral("--dropout-masks"), QStringLiteral("fast")}}) {
            const Run refused = runXtas(QStringList{QStringLiteral("experiment"), QStringLiteral("intention"), QStringLiteral("--data"), m_data,
                                                    QStringLiteral("--transfer"), out, QStringLiteral("--seeds"), QStringLiteral("1"),
                                                    QStringLiteral("--out"), m_dir.filePath(QStringLiteral("istudy-") + other.join(QString()))} + other);
            QCOMPARE(refused.code, 1);
            QVERIFY2(refused.err.contains(QStringLiteral("was trained as mstcnpp for 1 epoch with torch dropout masks and batch 1, this experiment trains mstcnpp for")), qPrintable(refused.err));
        }
    }
};

QTEST_GUILESS_MAIN(TestCliEngine)
#include "test_cli_engine.moc"
