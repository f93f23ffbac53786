// xtas synth: the paper's split shape, split by demonstration, determinism, the task grammar,
// and a domain gap that a simple classifier can measure.
#include "data/dataset.h"
#include "data/labelfile.h"
#include "data/npy.h"
#include "synth/featuregenerator.h"
#include "synth/synthesizer.h"
#include "synth/taskgrammar.h"
#include "testutil.h"

#include <QCryptographicHash>
#include <QJsonArray>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>

using namespace xtas;

namespace {

SynthConfig smallConfig()
{
    SynthConfig c;
    c.seed = 11;
    c.handTrain = 3;
    c.handVal = 1;
    c.robotTrain = 2;
    c.robotVal = 1;
    c.robotTest = 1;
    c.robotCal = 1;
    c.lengthScale = 0.3;
    c.videos = false;
    return c;
}

QByteArray folderHash(const QString &root, const QStringList &subdirs)
{
    QCryptographicHash h(QCryptographicHash::Sha256);
    for (const QString &sub : subdirs) {
        const QDir d(root + QLatin1Char('/') + sub);
        for (const QString &f : d.entryList(QDir::Files, QDir::Name)) {
            h.addData(f.toUtf8());
            h.addData(test::readFile(d.filePath(f)));
        }
    }
    return h.result().toHex();
}

// Nearest-centroid frame accuracy of centroids from `train` on `test` features.
double centroidAccuracy(const std::vector<std::pair<FloatMatrix, FrameLabels>> &train,
                        const std::vector<std::pair<FloatMatrix, FrameLabels>> &test, int classes)
{
    const int D = train.front().first.rows();
    std::vector<std::vector<double>> mean(std::size_t(classes), std::vector<double>(std::size_t(D), 0.0));
    std::vector<int> count(std::size_t(classes), 0);
    for (const auto &[x, y] : train)
        for (int t = 0; t < x.cols(); ++t) {
            ++count[std::size_t(y[std::size_t(t)])];
            for (int d = 0; d < D; ++d)
                mean[std::size_t(y[std::size_t(t)])][std::size_t(d)] += x.at(d, t);
        }
    for (int c = 0; c < classes; ++c)
        for (double &v : mean[std::size_t(c)])
            v /= std::max(1, count[std::size_t(c)]);
    long correct = 0, total = 0;
    for (const auto &[x, y] : test)
        for (int t = 0; t < x.cols(); ++t) {
            int best = -1;
            double bestDist = 0;
            for (int c = 0; c < classes; ++c) {
                if (count[std::size_t(c)] == 0)
                    continue;
                double dist = 0;
                for (int d = 0; d < D; ++d) {
                    const double diff = x.at(d, t) - mean[std::size_t(c)][std::size_t(d)];
                    dist += diff * diff;
                }
                if (best < 0 || dist < bestDist) {
                    best = c;
                    bestDist = dist;
                }
            }
            correct += best == y[std::size_t(t)];
            ++total;
        }
    return double(correct) / double(total);
}

using Streams = std::vector<std::pair<FloatMatrix, FrameLabels>>;

// `n` demonstrations from the grammar with their features: hand videos, or robot left views.
Streams sampleStreams(const FeatureGenerator &gen, const TaskGrammar &grammar, const SynthConfig &c, int n, bool robot, int base)
{
    Streams out;
    for (int i = 0; i < n; ++i) {
        Rng rng(deriveSeed(7, std::uint64_t(base + i)));
        const FrameLabels y = grammar.sample(rng, robot ? c.robotSlowdown : 1.0).labels;
        out.emplace_back(gen.generate(y, 0, int(y.size()), robot ? SynthDomain::Robot : SynthDomain::Hand,
                                      robot ? SynthView::Left : SynthView::Single, deriveSeed(8, std::uint64_t(base + i))),
                         y);
    }
    return out;
}

} // namespace

class TestSynth : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void paperShape()
    {
        const Dataset ds = Synthesizer(SynthConfig{}).plan(QStringLiteral("/tmp/x"));
        QCOMPARE(ds.vocabulary.size(), 22);
        QCOMPARE(ds.streamsInSplit(splits::handTrain).size(), std::size_t(51));
        QCOMPARE(ds.streamsInSplit(splits::handVal).size(), std::size_t(10));
        QCOMPARE(ds.streamsInSplit(splits::robotTrain).size(), std::size_t(32));
        QCOMPARE(ds.streamsInSplit(splits::robotVal).size(), std::size_t(20));
        QCOMPARE(ds.streamsInSplit(splits::robotTest).size(), std::size_t(16));
        QCOMPARE(ds.streamsInSplit(splits::robotCal).size(), std::size_t(12));
        QVERIFY(ds.splitLeaks().isEmpty());
        int robotDemos = 0;
        for (const Demonstration &d : ds.demonstrations) {
            if (d.domain == Domain::Hand) {
                QCOMPARE(d.streams.size(), std::size_t(1));
                continue;
            }
            ++robotDemos;
            QCOMPARE(d.streams.size(), std::size_t(2));
            QCOMPARE(d.streams[0].name, d.id + QStringLiteral("_left"));
            QCOMPARE(d.streams[1].name, d.id + QStringLiteral("_right"));
            QCOMPARE(d.streams[0].splits, d.streams[1].splits);
            QCOMPARE(d.streams[0].frameOffset, 0);
            QVERIFY(d.streams[1].frameOffset >= 0 && d.streams[1].frameOffset <= 4);
            QCOMPARE(d.streams[0].frames - d.streams[1].frames, d.streams[1].frameOffset);
        }
        QCOMPARE(robotDemos, 40);
    }

    void grammarStructure()
    {
        const Vocabulary v = Vocabulary::toyCarAssembly();
        const SynthConfig config;
        const TaskGrammar grammar(v, config);
        int mistakes = 0, longSegments = 0, segments = 0;
        for (int i = 0; i < 200; ++i) {
            Rng rng(deriveSeed(99, std::uint64_t(i)));
            const SampledTask task = grammar.sample(rng, 1.4);
            const Segments segs = segmentsFromLabels(task.labels);
            // The assembly starts with the chassis (after an optional idle) and ends inspected.
            const Segment &first = segs[v.name(segs[0].label) == QLatin1String("idle") ? 1 : 0];
            QCOMPARE(v.name(first.label), QStringLiteral("pick_chassis"));
            bool inspected = false;
            for (const Segment &s : segs) {
                inspected |= v.name(s.label) == QLatin1String("inspect_car");
                longSegments += s.length() >= 30;
                ++segments;
            }
            QVERIFY(inspected);
            mistakes += task.mistakes.isEmpty() ? 0 : 1;
            for (const QJsonValue &m : task.mistakes) {
                const int frame = m.toObject().value(QStringLiteral("frame")).toInt(-1);
                QVERIFY(frame >= 0 && frame < int(task.labels.size()));
            }
        }
        QVERIFY2(mistakes > 25 && mistakes < 80, qPrintable(QString::number(mistakes))); // rate 0.25 of 200
        QVERIFY2(longSegments > segments * 7 / 10, qPrintable(QStringLiteral("%1 of %2").arg(longSegments).arg(segments)));
    }

    void writesBothLayoutsDeterministically()
    {
        QTemporaryDir dir;
        const QString a = dir.filePath(QStringLiteral("a")), b = dir.filePath(QStringLiteral("b")), c = dir.filePath(QStringLiteral("c"));
        auto dsA = Synthesizer(smallConfig()).run(a, {}, nullptr, 2);
        QVERIFY2(dsA.ok(), qPrintable(dsA.error()));
        auto dsB = Synthesizer(smallConfig()).run(b, {}, nullptr, 1);
        QVERIFY(dsB.ok());
        SynthConfig other = smallConfig();
        other.seed = 12;
        QVERIFY(Synthesizer(other).run(c, {}, nullptr, 2).ok());
        const QStringList subs{QStringLiteral("features"), QStringLiteral("groundTruth"), QStringLiteral("splits")};
        QCOMPARE(folderHash(a, subs), folderHash(b, subs)); // thread count does not matter
        QVERIFY(folderHash(a, subs) != folderHash(c, subs));

        // Opened through dataset.json and as a bare MS-TCN folder, the same streams and splits.
        auto manifest = Dataset::open(a);
        QVERIFY(manifest.ok());
        QFile::rename(a + QStringLiteral("/dataset.json"), a + QStringLiteral("/dataset.json.off"));
        auto mstcn = Dataset::open(a);
        QVERIFY2(mstcn.ok(), qPrintable(mstcn.error()));
        QCOMPARE(mstcn->source, Dataset::Source::MsTcnFolder);
        QCOMPARE(mstcn->streamCount(), manifest->streamCount());
        QCOMPARE(mstcn->splitNames(), manifest->splitNames());
        for (const StreamRef &r : manifest->allStreams()) {
            const StreamRef m = mstcn->find(manifest->stream(r).name);
            QVERIFY(m.isValid());
            QCOMPARE(mstcn->stream(m).splits, manifest->stream(r).splits);
            QCOMPARE(mstcn->demonstration(m).domain, manifest->demonstration(r).domain);
        }
        QFile::rename(a + QStringLiteral("/dataset.json.off"), a + QStringLiteral("/dataset.json"));

        // Streams: (192, T) finite features, T labels; the right view is the left one shifted.
        for (const Demonstration &d : manifest->demonstrations)
            for (const StreamInfo &s : d.streams) {
                auto x = readNpyMatrix(manifest->absolutePath(s.features));
                QVERIFY(x.ok());
                QCOMPARE(x->rows(), 192);
                QCOMPARE(x->cols(), s.frames);
                for (int i = 0; i < x->rows() * x->cols(); ++i)
                    QVERIFY(std::isfinite(x->data()[i]));
            }
        const StreamRef left = manifest->find(QStringLiteral("robot_001_left"));
        const StreamRef right = manifest->find(QStringLiteral("robot_001_right"));
        const FrameLabels l = *manifest->loadLabels(left), r = *manifest->loadLabels(right);
        const int offset = manifest->stream(right).frameOffset;
        QVERIFY(FrameLabels(l.begin() + offset, l.end()) == r);
        // The two views see the same action differently.
        const FloatMatrix fl = *manifest->loadFeatures(left), fr = *manifest->loadFeatures(right);
        double diff = 0;
        for (int dd = 0; dd < 192; ++dd)
            diff += std::abs(fl.at(dd, offset + 10) - fr.at(dd, 10));
        QVERIFY(diff > 10.0);
        QCOMPARE(manifest->metadata.value(QStringLiteral("generator")).toString(), QStringLiteral("xtas synth"));
    }

    void refusesForeignFoldersButReplacesItsOwn()
    {
        QTemporaryDir dir;
        test::writeFile(dir.filePath(QStringLiteral("foreign/notes.txt")), "mine");
        auto refused = Synthesizer(smallConfig()).run(dir.filePath(QStringLiteral("foreign")));
        QVERIFY(!refused.ok());
        QVERIFY2(refused.error().contains(QStringLiteral("refusing to write")), qPrintable(refused.error()));
        QCOMPARE(test::readFile(dir.filePath(QStringLiteral("foreign/notes.txt"))), QByteArray("mine"));

        const QString own = dir.filePath(QStringLiteral("own"));
        QVERIFY(Synthesizer(smallConfig()).run(own).ok());
        SynthConfig fewer = smallConfig();
        fewer.handTrain = 1;
        QVERIFY(Synthesizer(fewer).run(own).ok());
        QVERIFY(!QFileInfo::exists(own + QStringLiteral("/groundTruth/hand_004.txt"))); // stale output removed
        QCOMPARE(Dataset::open(own)->streamCount(), 2 + 2 * 5);
    }

    void cancelLeavesNoManifest()
    {
        QTemporaryDir dir;
        std::atomic<bool> cancel{false};
        int seen = 0;
        auto r = Synthesizer(smallConfig()).run(dir.filePath(QStringLiteral("x")), [&](const SynthProgress &) {
            if (++seen == 2)
                cancel = true;
        }, &cancel, 1);
        QVERIFY(!r.ok());
        QVERIFY(r.error().contains(QStringLiteral("cancelled")));
        QVERIFY(!QFileInfo::exists(dir.filePath(QStringLiteral("x/dataset.json"))));
    }

    void interruptedRerunLeavesNoValidDataset()
    {
        // A finished dataset, then a rerun into the same folder cancelled half-way: the old
        // mapping must not turn the new run's partial files into a dataset that opens.
        QTemporaryDir dir;
        const QString out = dir.filePath(QStringLiteral("x"));
        QVERIFY(Synthesizer(smallConfig()).run(out, {}, nullptr, 1).ok());
        QVERIFY(Dataset::open(out).ok());
        std::atomic<bool> cancel{false};
        int seen = 0;
        SynthConfig other = smallConfig();
        other.seed = 9;
        auto r = Synthesizer(other).run(out, [&](const SynthProgress &) {
            if (++seen == 2)
                cancel = true;
        }, &cancel, 1);
        QVERIFY(!r.ok());
        QVERIFY(!QFileInfo::exists(out + QStringLiteral("/mapping.txt")));
        QVERIFY(!Dataset::open(out).ok());
    }

    void domainGapIsMeasurable()
    {
        // Oracle nearest-centroid accuracy: hand->hand is clearly better than hand->robot
        // (zero-shot), and robot->robot recovers part of the gap. Documented in docs/synthetic-data.md.
        SynthConfig c = smallConfig();
        c.handTrain = 6;
        c.handVal = 3;
        c.robotTrain = 4;
        c.robotTest = 3;
        c.lengthScale = 1.0;
        const Vocabulary v = Vocabulary::toyCarAssembly();
        const FeatureGenerator gen(v, c);
        const TaskGrammar grammar(v, c);
        const auto make = [&](int n, bool robot, int base) { return sampleStreams(gen, grammar, c, n, robot, base); };
        const auto handTrain = make(c.handTrain, false, 0), handVal = make(c.handVal, false, 100);
        const auto robotTrain = make(c.robotTrain, true, 200), robotTest = make(c.robotTest, true, 300);
        const double handAcc = centroidAccuracy(handTrain, handVal, 22);
        const double zeroShot = centroidAccuracy(handTrain, robotTest, 22);
        const double robotAcc = centroidAccuracy(robotTrain, robotTest, 22);
        qInfo("nearest-centroid frame accuracy: hand->hand %.3f, hand->robot %.3f, robot->robot %.3f", handAcc, zeroShot, robotAcc);
        QVERIFY(handAcc > 2.0 * zeroShot);
        QVERIFY(zeroShot < 0.1);              // near chance (1/22) on single robot frames
        QVERIFY(robotAcc > 1.5 * zeroShot);   // robot data help ...
        QVERIFY(handAcc > 3.0 * robotAcc);    // ... but are far noisier than the hand's
        QVERIFY(handAcc < 0.97); // not trivially separable frame by frame
    }

    void sharedSignalIsWhatTransfers()
    {
        // The share of the signal both embodiments see alike is what hand centroids can still
        // classify on robot frames; the hand's own features do not depend on it.
        SynthConfig c = smallConfig();
        c.lengthScale = 1.0;
        c.domainRotation = 1.0;
        c.domainOffset = 0.0; // an offset alone would hide the effect from centroids
        c.robotNoise = 1.5;   // at the default 3.0 single frames are too noisy to show it
        const Vocabulary v = Vocabulary::toyCarAssembly();
        const TaskGrammar grammar(v, c);
        std::vector<double> zeroShot;
        QByteArray firstHand;
        for (const double shared : {0.0, 0.5, 1.0}) {
            c.sharedSignal = shared;
            const FeatureGenerator gen(v, c);
            const Streams hand = sampleStreams(gen, grammar, c, 6, false, 0);
            const Streams robot = sampleStreams(gen, grammar, c, 3, true, 300);
            const QByteArray handBytes(reinterpret_cast<const char *>(hand.front().first.data()),
                                       qsizetype(std::size_t(hand.front().first.rows()) * std::size_t(hand.front().first.cols()) * sizeof(float)));
            if (firstHand.isEmpty())
                firstHand = handBytes;
            QCOMPARE(handBytes, firstHand);
            zeroShot.push_back(centroidAccuracy(hand, robot, 22));
        }
        qInfo("hand->robot nearest-centroid accuracy at shared signal 0 / 0.5 / 1: %.3f / %.3f / %.3f", zeroShot[0], zeroShot[1],
              zeroShot[2]);
        QVERIFY(zeroShot[1] > zeroShot[0] + 0.05);
        QVERIFY(zeroShot[2] > zeroShot[1] + 0.05);
    }
};

QTEST_GUILESS_MAIN(TestSynth)
#include "test_synth.moc"
