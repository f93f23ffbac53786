// Temperature scaling and conformal prediction: exactness against independent small
// computations, the coverage guarantee on exchangeable data (a statistical test), T recovery.
#include "common/random.h"
#include "uncertainty/conformal.h"
#include "uncertainty/temperaturescaling.h"

#include <QtTest>

#include <algorithm>
#include <cmath>

using namespace xtas;

namespace {

// One "video" of T frames of C-class probabilities given column by column.
FloatMatrix probsOf(const std::vector<std::vector<float>> &columns)
{
    FloatMatrix p(int(columns.front().size()), int(columns.size()));
    for (int t = 0; t < int(columns.size()); ++t)
        for (int c = 0; c < p.rows(); ++c)
            p.set(c, t, columns[std::size_t(t)][std::size_t(c)]);
    return p;
}

Alpha alpha(const char *text) { return *Alpha::parse(QString::fromLatin1(text)); }

// Random logits u (C x T) and labels drawn from softmax(u): data calibrated at T = 1 for u.
void sampleCalibrated(Rng &rng, int C, int T, double spread, FloatMatrix *logits, FrameLabels *labels)
{
    *logits = FloatMatrix(C, T);
    labels->assign(std::size_t(T), 0);
    for (int t = 0; t < T; ++t) {
        std::vector<double> p(static_cast<std::size_t>(C));
        double sum = 0;
        for (int c = 0; c < C; ++c) {
            const double u = spread * rng.normal();
            logits->set(c, t, float(u));
            p[std::size_t(c)] = std::exp(u);
            sum += p[std::size_t(c)];
        }
        double r = rng.uniform() * sum;
        int y = 0;
        while (y < C - 1 && r > p[std::size_t(y)]) {
            r -= p[std::size_t(y)];
            ++y;
        }
        (*labels)[std::size_t(t)] = y;
    }
}

} // namespace

class TestUncertainty : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void alphaParsing()
    {
        QCOMPARE(alpha("0.07").num, std::int64_t(7));
        QCOMPARE(alpha("0.07").den, std::int64_t(100));
        QCOMPARE(alpha(".1").toString(), QStringLiteral("0.1"));
        QCOMPARE(alpha("0.125").toString(), QStringLiteral("0.125"));
        QCOMPARE(Alpha::fromTargetPercent(93).toString(), QStringLiteral("0.07"));
        for (const char *bad : {"1.5", "0", "0.0", "abc", "0.07x", "1", "-0.1", "0.1234567891"})
            QVERIFY2(!Alpha::parse(QString::fromLatin1(bad)).ok(), bad);
    }

    void rankIsExactInteger_data()
    {
        QTest::addColumn<QString>("a");
        QTest::addColumn<int>("n");
        QTest::addColumn<int>("k");
        QTest::newRow("0.07, n=100") << QStringLiteral("0.07") << 100 << 94;  // 93.93 -> 94
        QTest::newRow("0.07, n=99 integer") << QStringLiteral("0.07") << 99 << 93;  // exactly 93
        QTest::newRow("0.45, n=99 float slips") << QStringLiteral("0.45") << 99 << 55; // 100 * 0.55 = 55.000000000000007 in doubles
        QTest::newRow("0.45, n=179") << QStringLiteral("0.45") << 179 << 99;
        QTest::newRow("0.1, n=9") << QStringLiteral("0.1") << 9 << 9;
        QTest::newRow("0.01, n=50: k > n") << QStringLiteral("0.01") << 50 << 51;
    }
    void rankIsExactInteger()
    {
        QFETCH(QString, a);
        QFETCH(int, n);
        QFETCH(int, k);
        QCOMPARE(conformalRank(n, *Alpha::parse(a)), std::int64_t(k));
    }

    void globalThresholdIsTheKthSmallestScore()
    {
        // 9 calibration frames, 3 classes; alpha 0.2 -> k = ceil(10 * 0.8) = 8.
        const std::vector<std::vector<float>> cols{{0.7f, 0.2f, 0.1f}, {0.1f, 0.8f, 0.1f}, {0.3f, 0.3f, 0.4f},
                                                   {0.5f, 0.4f, 0.1f}, {0.2f, 0.2f, 0.6f}, {0.9f, 0.05f, 0.05f},
                                                   {0.4f, 0.4f, 0.2f}, {0.25f, 0.5f, 0.25f}, {0.6f, 0.3f, 0.1f}};
        const FrameLabels y{0, 1, 2, 1, 2, 0, 0, 2, 1};
        std::vector<double> scores;
        for (std::size_t t = 0; t < y.size(); ++t)
            scores.push_back(1.0 - cols[t][std::size_t(y[t])]);
        std::sort(scores.begin(), scores.end());
        const ConformalThresholds th = calibrateConformal({probsOf(cols)}, {y}, alpha("0.2"));
        QCOMPARE(th.calibrationFrames, 9LL);
        QCOMPARE(th.qGlobal, scores[7]);
        // alpha 0.05 -> k = ceil(9.5) = 10 > 9: every class is in every set.
        const ConformalThresholds all = calibrateConformal({probsOf(cols)}, {y}, alpha("0.05"));
        QCOMPARE(all.qGlobal, 1.0);
        const ByteMatrix sets = predictionSets(probsOf({{0.0f, 0.0f, 1.0f}}), all, ConformalMethod::Global);
        QCOMPARE(int(sets.at(0, 0) + sets.at(1, 0) + sets.at(2, 0)), 3);
    }

    void classwiseRegularisation()
    {
        // Class 0: 6 frames, class 1: 2 frames, class 2: absent, class 3: 4 frames. alpha 0.25.
        std::vector<std::vector<float>> cols;
        FrameLabels y;
        const float p0[] = {0.9f, 0.8f, 0.7f, 0.6f, 0.5f, 0.4f};
        for (float p : p0) {
            cols.push_back({p, (1 - p) / 3, (1 - p) / 3, (1 - p) / 3});
            y.push_back(0);
        }
        for (float p : {0.3f, 0.6f}) {
            cols.push_back({(1 - p) / 3, p, (1 - p) / 3, (1 - p) / 3});
            y.push_back(1);
        }
        for (float p : {0.2f, 0.5f, 0.8f, 0.9f}) {
            cols.push_back({(1 - p) / 3, (1 - p) / 3, (1 - p) / 3, p});
            y.push_back(3);
        }
        const ConformalThresholds th = calibrateConformal({probsOf(cols)}, {y}, alpha("0.25"));
        // Independent computation. Global: n = 12, k = ceil(13 * 0.75) = 10.
        std::vector<double> all;
        for (std::size_t t = 0; t < y.size(); ++t)
            all.push_back(1.0 - double(cols[t][std::size_t(y[t])]));
        std::sort(all.begin(), all.end());
        const double qg = all[9];
        QCOMPARE(th.qGlobal, qg);
        // kappa: median of the nonzero counts {6, 2, 4} = 4.
        QCOMPARE(th.kappa, 4.0);
        // Class 0: k = ceil(7 * 0.75) = 6 -> the largest of its 6 scores (1 - 0.4 = 0.6).
        const double raw0 = 1.0 - double(0.4f), l0 = 6.0 / 10.0;
        QCOMPARE(th.qClassRaw[0], raw0);
        QCOMPARE(th.qClass[0], std::max(raw0, l0 * raw0 + (1 - l0) * qg));
        // Class 1: k = ceil(3 * 0.75) = 3 > 2: raw threshold 1 (all classes), and the max keeps it.
        QCOMPARE(th.qClassRaw[1], 1.0);
        QCOMPARE(th.qClass[1], 1.0);
        // Class 2 is absent: the global threshold.
        QCOMPARE(th.qClass[2], qg);
        // Class 3: k = ceil(5 * 0.75) = 4 -> the largest of its scores (1 - 0.2); shrinkage only raises.
        const double raw3 = 1.0 - double(0.2f), l3 = 4.0 / 8.0;
        QCOMPARE(th.qClass[3], std::max(raw3, l3 * raw3 + (1 - l3) * qg));
        for (std::size_t c = 0; c < 4; ++c)
            QVERIFY(th.qClass[c] >= th.qClassRaw[c]);
        // JSON round trip.
        auto back = ConformalThresholds::fromJson(th.toJson(), 4, QStringLiteral("model.json"));
        QVERIFY2(back.ok(), qPrintable(back.error()));
        QCOMPARE(back->qClass, th.qClass);
        QCOMPARE(back->qGlobal, th.qGlobal);
        QCOMPARE(back->alpha.toString(), QStringLiteral("0.25"));
        QCOMPARE(back->classCounts, th.classCounts);
        // Counts that are no counts are refused (8.9e39 was undefined behaviour on the cast: a
        // finding of fuzz_model_json).
        for (const QJsonValue &bad : {QJsonValue(8.93e39), QJsonValue(-3), QJsonValue(2.5), QJsonValue(QStringLiteral("7"))}) {
            QJsonObject o = th.toJson();
            QJsonObject classwise = o.value(QStringLiteral("classwise")).toObject();
            QJsonArray counts = classwise.value(QStringLiteral("counts")).toArray();
            counts[1] = bad;
            classwise.insert(QStringLiteral("counts"), counts);
            o.insert(QStringLiteral("classwise"), classwise);
            auto refused = ConformalThresholds::fromJson(o, 4, QStringLiteral("model.json"));
            QVERIFY(!refused.ok());
            QCOMPARE(refused.error(), QStringLiteral("model.json: classwise.counts[1] is not a frame count"));
            o = th.toJson();
            o.insert(QStringLiteral("calibration_frames"), bad);
            QVERIFY(!ConformalThresholds::fromJson(o, 4, QStringLiteral("model.json")).ok());
        }
    }

    void setsAndEmptySets()
    {
        ConformalThresholds th;
        th.qGlobal = 0.5;
        th.qClass = {0.2, 0.9, 0.5};
        const FloatMatrix p = probsOf({{0.6f, 0.3f, 0.1f}, {0.34f, 0.33f, 0.33f}});
        const ByteMatrix g = predictionSets(p, th, ConformalMethod::Global);
        QVERIFY(g.at(0, 0) && !g.at(1, 0) && !g.at(2, 0));   // p >= 0.5
        QVERIFY(!g.at(0, 1) && !g.at(1, 1) && !g.at(2, 1)); // an empty set
        const ByteMatrix c = predictionSets(p, th, ConformalMethod::Classwise);
        QVERIFY(!c.at(0, 0) && c.at(1, 0) && !c.at(2, 0));  // p0 >= 0.8? no; p1 >= 0.1 yes; p2 >= 0.5 no
        const CoverageReport r = evaluateCoverage({p}, {{0, 2}}, th, ConformalMethod::Global);
        QCOMPARE(r.coverage, 0.5);
        QCOMPARE(r.emptyRate, 0.5);
        QCOMPARE(r.meanSetSize, 0.5);
        QCOMPARE(r.classCoverage[1], -1.0);
        QCOMPARE(r.classCoverage[0], 1.0);
        QCOMPARE(r.classCoverage[2], 0.0);
    }

    void apsAndRapsScores()
    {
        const FloatMatrix p = probsOf({{0.5f, 0.3f, 0.15f, 0.05f}});
        ScoreOptions aps{ScoreKind::Aps, 0.0, 0};
        QCOMPARE(float(conformalScore(p, 0, 0, aps)), 0.5f);
        QCOMPARE(float(conformalScore(p, 0, 2, aps)), 0.95f);
        ScoreOptions raps{ScoreKind::Raps, 0.1, 1};
        QCOMPARE(float(conformalScore(p, 0, 2, raps)), 0.95f + 0.2f); // rank 3, two ranks beyond k = 1
        ConformalThresholds th;
        th.score = aps;
        th.qGlobal = 0.85;
        const ByteMatrix s = predictionSets(p, th, ConformalMethod::Global);
        QVERIFY(s.at(0, 0) && s.at(1, 0) && !s.at(2, 0) && !s.at(3, 0)); // cumulative 0.5, 0.8 <= 0.85
    }

    void coverageHoldsOnExchangeableData()
    {
        // 200 random calibration/test splits of exchangeable frames. Split conformal guarantees
        // 1 - alpha <= E[coverage] <= 1 - alpha + 1/(n + 1). The mean over 200 splits has a
        // standard error below 0.002 here, so the test allows 0.006 (3 standard errors).
        Rng rng(31);
        const int C = 8, nCal = 400, nTest = 400, splitsCount = 200;
        for (const char *a : {"0.1", "0.07"}) {
            for (ScoreKind kind : {ScoreKind::Lac, ScoreKind::Aps}) {
                double sumGlobal = 0, sumClass = 0;
                for (int s = 0; s < splitsCount; ++s) {
                    FloatMatrix zc, zt;
                    FrameLabels yc, yt;
                    sampleCalibrated(rng, C, nCal, 1.5, &zc, &yc);
                    sampleCalibrated(rng, C, nTest, 1.5, &zt, &yt);
                    const ConformalThresholds th = calibrateConformal({softmaxColumns(zc)}, {yc}, alpha(a), {kind});
                    sumGlobal += evaluateCoverage({softmaxColumns(zt)}, {yt}, th, ConformalMethod::Global).coverage;
                    sumClass += evaluateCoverage({softmaxColumns(zt)}, {yt}, th, ConformalMethod::Classwise).coverage;
                }
                const double target = 1.0 - alpha(a).value();
                const double meanGlobal = sumGlobal / splitsCount, meanClass = sumClass / splitsCount;
                qInfo("alpha %s %s: mean coverage global %.4f, classwise %.4f (target %.2f)", a,
                      qPrintable(scoreKindName(kind)), meanGlobal, meanClass, target);
                QVERIFY(meanGlobal >= target - 0.006);
                QVERIFY(meanGlobal <= target + 1.0 / (nCal + 1) + 0.006);
                // Class-conditional thresholds cover each class at >= 1 - alpha, hence marginally too.
                QVERIFY(meanClass >= target - 0.006);
            }
        }
    }

    void temperatureIsRecovered()
    {
        // Labels drawn from softmax(u); the model reports z = u * T: the fit must find T.
        for (double trueT : {0.5, 2.5}) {
            Rng rng(5);
            LabelledLogits data;
            for (int v = 0; v < 4; ++v) {
                FloatMatrix u;
                FrameLabels y;
                sampleCalibrated(rng, 10, 3000, 1.2, &u, &y);
                FloatMatrix z(u.rows(), u.cols());
                for (int c = 0; c < u.rows(); ++c)
                    for (int t = 0; t < u.cols(); ++t)
                        z.set(c, t, float(u.at(c, t) * trueT));
                data.logits.push_back(z);
                data.labels.push_back(y);
            }
            const TemperatureFit fit = fitTemperature(data);
            qInfo("true T %.2f: fitted %.4f, NLL %.4f -> %.4f, ECE %.4f -> %.4f", trueT, fit.temperature, fit.nllBefore,
                  fit.nllAfter, fit.eceBefore, fit.eceAfter);
            QVERIFY(std::abs(fit.temperature - trueT) / trueT < 0.05);
            QVERIFY(fit.nllAfter <= fit.nllBefore);
            QVERIFY(fit.eceAfter < fit.eceBefore);
            QVERIFY(fit.eceAfter < 0.02);
            QCOMPARE(fit.frames, 12000LL);
        }
    }

    void nllAndEceByHand()
    {
        // Two frames, two classes: logits (0, ln 3) with label 1 (p = 0.75) and (0, 0) with label 0 (p = 0.5).
        LabelledLogits d;
        FloatMatrix z(2, 2);
        z.set(1, 0, float(std::log(3.0)));
        d.logits.push_back(z);
        d.labels.push_back({1, 0});
        QVERIFY(std::abs(meanNll(d, 1.0) - (-std::log(0.75) - std::log(0.5)) / 2) < 1e-6);
        // Confidences 0.75 (correct) and 0.5 (argmax is class 0 on a tie: correct) in different bins.
        QVERIFY(std::abs(expectedCalibrationError(d, 1.0) - (0.25 + 0.5) / 2) < 1e-6);
        const FloatMatrix p = softmaxColumns(z, 1.0);
        QVERIFY(std::abs(p.at(1, 0) - 0.75f) < 1e-6f);
    }
};

QTEST_GUILESS_MAIN(TestUncertainty)
#include "test_uncertainty.moc"
