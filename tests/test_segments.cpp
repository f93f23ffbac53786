// Frame labels <-> segments: the half-open tiling invariants.
#include "data/segments.h"

#include <QtTest>

using namespace xtas;

class TestSegments : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void runsBecomeSegments()
    {
        const Segments s = segmentsFromLabels({0, 0, 1, 1, 1, 0, 2});
        const Segments expected{{0, 2, 0}, {2, 5, 1}, {5, 6, 0}, {6, 7, 2}};
        QCOMPARE(s.size(), expected.size());
        for (std::size_t i = 0; i < s.size(); ++i)
            QVERIFY(s[i] == expected[i]);
        QVERIFY(checkTiling(s, 7, true).isEmpty());
    }

    void emptyAndSingle()
    {
        QVERIFY(segmentsFromLabels({}).empty());
        const Segments one = segmentsFromLabels({3});
        QCOMPARE(one.size(), std::size_t(1));
        QCOMPARE(one[0].end, 1);
        QVERIFY(checkTiling({}, 0).isEmpty());
        QVERIFY(!checkTiling({}, 5).isEmpty());
    }

    void roundTripRandom()
    {
        // Many random label sequences: segments tile, are maximal, and give the labels back.
        quint32 state = 12345;
        for (int trial = 0; trial < 200; ++trial) {
            FrameLabels labels(std::size_t(1 + trial % 57));
            for (int &l : labels) {
                state = state * 1664525u + 1013904223u;
                l = int(state >> 29) - 1; // -1 .. 6, unlabelled included
            }
            const Segments s = segmentsFromLabels(labels);
            QVERIFY2(checkTiling(s, int(labels.size()), true).isEmpty(), qPrintable(checkTiling(s, int(labels.size()), true)));
            QVERIFY(labelsFromSegments(s, int(labels.size())) == labels);
            for (int t = 0; t < int(labels.size()); ++t) {
                const int i = segmentAt(s, t);
                QVERIFY(i >= 0);
                QVERIFY(s[std::size_t(i)].start <= t && t < s[std::size_t(i)].end);
            }
        }
    }

    void tilingViolationsAreNamed_data()
    {
        QTest::addColumn<QString>("expectedPart");
        QTest::addColumn<int>("which");
        QTest::newRow("gap") << QStringLiteral("starts at frame 4 but the previous one ends at 3") << 0;
        QTest::newRow("overlap") << QStringLiteral("starts at frame 2 but the previous one ends at 3") << 1;
        QTest::newRow("empty") << QStringLiteral("is empty") << 2;
        QTest::newRow("short") << QStringLiteral("ends at frame 8, not 10") << 3;
        QTest::newRow("late start") << QStringLiteral("starts at frame 1, not 0") << 4;
        QTest::newRow("not maximal") << QStringLiteral("have the same label") << 5;
    }
    void tilingViolationsAreNamed()
    {
        QFETCH(QString, expectedPart);
        QFETCH(int, which);
        const Segments cases[] = {
            {{0, 3, 0}, {4, 10, 1}},
            {{0, 3, 0}, {2, 10, 1}},
            {{0, 3, 0}, {3, 3, 1}, {3, 10, 2}},
            {{0, 3, 0}, {3, 8, 1}},
            {{1, 10, 0}},
            {{0, 3, 1}, {3, 10, 1}},
        };
        const QString message = checkTiling(cases[which], 10, true);
        QVERIFY2(message.contains(expectedPart), qPrintable(message));
        if (which == 5)
            QVERIFY(checkTiling(cases[which], 10, false).isEmpty()); // allowed in annotation documents
    }

    void segmentAtOutside()
    {
        const Segments s{{0, 2, 0}, {2, 5, 1}};
        QCOMPARE(segmentAt(s, -1), -1);
        QCOMPARE(segmentAt(s, 5), -1);
        QCOMPARE(segmentAt(s, 2), 1);
        QCOMPARE(segmentAt(s, 1), 0);
    }

    void labelsFromPartialSegments()
    {
        const FrameLabels l = labelsFromSegments({{1, 3, 4}}, 5);
        QVERIFY((l == FrameLabels{kUnlabelled, 4, 4, kUnlabelled, kUnlabelled}));
    }
};

QTEST_GUILESS_MAIN(TestSegments)
#include "test_segments.moc"
