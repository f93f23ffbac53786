// MS-TCN label and prediction files, including their quirks, on hand-made and real GTEA files.
#include "data/labelfile.h"
#include "data/splitbundle.h"
#include "testutil.h"

#include <QTemporaryDir>
#include <QtTest>

using namespace xtas;

namespace {
Vocabulary abc() { return Vocabulary({QStringLiteral("a"), QStringLiteral("b"), QStringLiteral("background")}); }
} // namespace

class TestLabelFile : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void onePerLine()
    {
        const ParsedLabels p = parseLabelText("a\na\nb\n", abc());
        QVERIFY(p.problems.empty());
        QVERIFY((p.labels == FrameLabels{0, 0, 1}));
        QVERIFY(p.trailingNewline);
        QVERIFY(!p.resultsForm);
    }

    void crlfAccepted()
    {
        const ParsedLabels p = parseLabelText("a\r\nb\r\n", abc());
        QVERIFY(p.problems.empty());
        QVERIFY((p.labels == FrameLabels{0, 1}));
        QVERIFY(p.crlf);
    }

    void missingFinalNewlineKeepsTheLastFrameButIsNoted()
    {
        const ParsedLabels p = parseLabelText("a\nb", abc());
        QVERIFY((p.labels == FrameLabels{0, 1}));
        QVERIFY(!p.trailingNewline);
    }

    void resultsHeaderForm()
    {
        const ParsedLabels p = parseLabelText("### Frame level recognition: ###\na a b background\n", abc());
        QVERIFY(p.problems.empty());
        QVERIFY(p.resultsForm);
        QVERIFY((p.labels == FrameLabels{0, 0, 1, 2}));
        const ParsedLabels crlf = parseLabelText("### Frame level recognition: ###\r\na  b\r\n", abc());
        QVERIFY((crlf.labels == FrameLabels{0, 1}));
    }

    void unknownLabelsNamedWithLineAndFrame()
    {
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("s1.txt"));
        test::writeFile(path, "a\nzz\nb\nqq\n");
        auto r = readLabelFile(path, abc());
        QVERIFY(!r.ok());
        QVERIFY2(r.error().startsWith(path + QStringLiteral(":2: unknown label \"zz\" at frame 1")), qPrintable(r.error()));
        QVERIFY2(r.error().contains(QStringLiteral("and 1 more")), qPrintable(r.error()));
        const ParsedLabels p = parseLabelText("a\nzz\nb\nqq\n", abc());
        QCOMPARE(p.problems.size(), std::size_t(2));
        QCOMPARE(p.problems[1].line, 4);
        QCOMPARE(p.problems[1].frame, 3);
    }

    void unknownLabelInResultsFormNamesFrame()
    {
        const ParsedLabels p = parseLabelText("### Frame level recognition: ###\na b x\n", abc());
        QCOMPARE(p.problems.size(), std::size_t(1));
        QCOMPARE(p.problems[0].line, 2);
        QCOMPARE(p.problems[0].frame, 2);
    }

    void emptyLineIsAProblem()
    {
        const ParsedLabels p = parseLabelText("a\n\nb\n", abc());
        QCOMPARE(p.problems.size(), std::size_t(1));
        QCOMPARE(p.problems[0].line, 2);
        QVERIFY((p.labels == FrameLabels{0, 1}));
    }

    void emptyAndMissingFiles()
    {
        QTemporaryDir dir;
        const QString empty = dir.filePath(QStringLiteral("e.txt"));
        test::writeFile(empty, "");
        auto r = readLabelFile(empty, abc());
        QVERIFY(!r.ok());
        QVERIFY(r.error().contains(QStringLiteral("holds no labels")));
        auto m = readLabelFile(dir.filePath(QStringLiteral("missing.txt")), abc());
        QVERIFY(!m.ok());
        QVERIFY(m.error().contains(QStringLiteral("missing.txt: file not found")));
    }

    void writeHasTrailingNewlineAndRoundTrips()
    {
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("gt/x.txt"));
        QVERIFY(writeLabelFile(path, {0, 1, 1, 2}, abc()).ok());
        QCOMPARE(test::readFile(path), QByteArray("a\nb\nb\nbackground\n"));
        const QString results = dir.filePath(QStringLiteral("x"));
        QVERIFY(writeResultsFile(results, {0, 1, 1}, abc()).ok());
        QCOMPARE(test::readFile(results), QByteArray("### Frame level recognition: ###\na b b\n"));
        auto back = readLabelFile(results, abc());
        QVERIFY(back.ok());
        QVERIFY((*back == FrameLabels{0, 1, 1}));
        auto bad = writeLabelFile(dir.filePath(QStringLiteral("bad.txt")), {0, kUnlabelled}, abc());
        QVERIFY(!bad.ok());
        QVERIFY(bad.error().contains(QStringLiteral("frame 1 has no label")));
        QVERIFY(!QFileInfo::exists(dir.filePath(QStringLiteral("bad.txt"))));
    }

    void bundles()
    {
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("s.bundle"));
        test::writeFile(path, "v1.txt\r\nv2.txt\n\nv3\n");
        auto names = readSplitBundle(path);
        QVERIFY(names.ok());
        QCOMPARE(*names, (QStringList{QStringLiteral("v1"), QStringLiteral("v2"), QStringLiteral("v3")}));
        QVERIFY(writeSplitBundle(path, *names).ok());
        QCOMPARE(test::readFile(path), QByteArray("v1.txt\nv2.txt\nv3.txt\n"));
        test::writeFile(path, "v1.txt\nv1.txt\n");
        auto twice = readSplitBundle(path);
        QVERIFY(!twice.ok());
        QVERIFY2(twice.error().contains(QStringLiteral(":2: \"v1\" is listed twice")), qPrintable(twice.error()));
    }

    void gteaGroundTruthAndPredictions()
    {
        XTAS_REQUIRE_GTEA(gtea);
        auto vocab = Vocabulary::readMapping(gtea + QStringLiteral("/mapping.txt"));
        QVERIFY(vocab.ok());
        qint64 frames = 0;
        const QDir gt(gtea + QStringLiteral("/groundTruth"));
        const QStringList files = gt.entryList({QStringLiteral("*.txt")}, QDir::Files);
        QCOMPARE(files.size(), 28);
        for (const QString &f : files) {
            const QByteArray bytes = test::readFile(gt.filePath(f));
            const ParsedLabels p = parseLabelText(bytes, *vocab);
            QVERIFY2(p.problems.empty(), qPrintable(f));
            QVERIFY(p.trailingNewline);
            frames += qint64(p.labels.size());
            // Writing back what was read gives the same bytes.
            QCOMPARE(*labelFileText(p.labels, *vocab), bytes);
        }
        QCOMPARE(frames, qint64(31225)); // data/README.md
        auto split = readSplitBundle(gtea + QStringLiteral("/splits/test.split1.bundle"));
        QVERIFY(split.ok());
        QCOMPARE(split->size(), 7);
        for (const QString &name : *split) {
            auto pred = readLabelFile(gtea + QStringLiteral("/predictions/mstcn_split1/") + name, *vocab);
            QVERIFY2(pred.ok(), qPrintable(pred.error()));
            auto truth = readLabelFile(gt.filePath(name + QStringLiteral(".txt")), *vocab);
            QVERIFY(truth.ok());
            QCOMPARE(pred->size(), truth->size());
            const ParsedLabels p = parseLabelText(test::readFile(gtea + QStringLiteral("/predictions/mstcn_split1/") + name), *vocab);
            QVERIFY(p.resultsForm);
        }
    }
};

QTEST_GUILESS_MAIN(TestLabelFile)
#include "test_labelfile.moc"
