// Vocabulary: mapping.txt parsing and writing, the toy-car default, display names, colours, steps.
#include "data/vocabulary.h"
#include "testutil.h"

#include <QTemporaryDir>
#include <QtTest>

using namespace xtas;

class TestVocabulary : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void toyCarHas22DistinctActionsInSteps()
    {
        const Vocabulary v = Vocabulary::toyCarAssembly();
        QCOMPARE(v.size(), 22);
        QVERIFY(v.contains(QStringLiteral("screw_bolt")));
        QCOMPARE(v.displayName(v.id(QStringLiteral("pick_wheel"))), QStringLiteral("Pick wheel"));
        // Every action is in exactly one step.
        std::vector<int> count(22, 0);
        for (const TaskStep &s : v.steps())
            for (int a : s.actions) {
                QVERIFY(a >= 0 && a < 22);
                ++count[std::size_t(a)];
            }
        for (int c : count)
            QCOMPARE(c, 1);
        QCOMPARE(v.steps()[std::size_t(v.stepOf(v.id(QStringLiteral("mount_wheel"))))].name, QStringLiteral("wheels"));
        // Colours differ between neighbouring ids.
        for (int i = 1; i < 22; ++i)
            QVERIFY(v.color(i) != v.color(i - 1));
    }

    void mappingRoundTrip()
    {
        const Vocabulary v = Vocabulary::toyCarAssembly();
        auto parsed = Vocabulary::parseMapping(v.mappingText(), QStringLiteral("m.txt"));
        QVERIFY2(parsed.ok(), qPrintable(parsed.error()));
        QVERIFY(*parsed == v);
        QVERIFY(v.mappingText().startsWith("0 idle\n1 pick_chassis\n"));
    }

    void mappingQuirksAccepted()
    {
        auto crlf = Vocabulary::parseMapping("0 take\r\n1 open\r\n", QStringLiteral("m.txt"));
        QVERIFY(crlf.ok());
        QCOMPARE(crlf->name(1), QStringLiteral("open"));
        auto noNewline = Vocabulary::parseMapping("0 take\n1 open", QStringLiteral("m.txt"));
        QVERIFY(noNewline.ok());
        QCOMPARE(noNewline->size(), 2);
        QCOMPARE(noNewline->id(QStringLiteral("nope")), -1);
        QVERIFY(noNewline->name(7).isEmpty());
    }

    void mappingErrorsNameFileAndLine_data()
    {
        QTest::addColumn<QByteArray>("text");
        QTest::addColumn<QString>("expected");
        QTest::newRow("gap in ids") << QByteArray("0 a\n2 b\n") << QStringLiteral("m.txt:2: expected id 1, got 2");
        QTest::newRow("not a number") << QByteArray("0 a\nx b\n") << QStringLiteral("m.txt:2: the id \"x\" is not an integer");
        QTest::newRow("duplicate") << QByteArray("0 a\n1 a\n") << QStringLiteral("m.txt:2: the class name \"a\" appears twice");
        QTest::newRow("no name") << QByteArray("0 a\n1\n") << QStringLiteral("m.txt:2: expected \"<id> <name>\"");
        QTest::newRow("empty line") << QByteArray("0 a\n\n1 b\n") << QStringLiteral("m.txt:2: empty line");
        QTest::newRow("empty file") << QByteArray("") << QStringLiteral("m.txt: the mapping holds no classes");
        // Bad UTF-8 is the mapping's fault, not the label files' that cannot name the class.
        QTest::newRow("bad utf-8") << QByteArray("0 idle\n1 pick\xff\xfewheel\n") << QStringLiteral("m.txt:2: not valid UTF-8 text");
    }
    void mappingErrorsNameFileAndLine()
    {
        QFETCH(QByteArray, text);
        QFETCH(QString, expected);
        auto v = Vocabulary::parseMapping(text, QStringLiteral("m.txt"));
        QVERIFY(!v.ok());
        QVERIFY2(v.error().startsWith(expected), qPrintable(v.error()));
    }

    void gteaMapping()
    {
        XTAS_REQUIRE_GTEA(gtea);
        auto v = Vocabulary::readMapping(gtea + QStringLiteral("/mapping.txt"));
        QVERIFY2(v.ok(), qPrintable(v.error()));
        QCOMPARE(v->size(), 11);
        QCOMPARE(v->id(QStringLiteral("background")), 10);
        QCOMPARE(v->name(0), QStringLiteral("take"));
    }

    void writeIsAtomicAndReadable()
    {
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("sub/mapping.txt"));
        QVERIFY(Vocabulary::toyCarAssembly().writeMapping(path).ok());
        auto back = Vocabulary::readMapping(path);
        QVERIFY(back.ok());
        QCOMPARE(back->size(), 22);
        QVERIFY(!QFileInfo::exists(path + QStringLiteral(".tmp")));
        auto missing = Vocabulary::readMapping(dir.filePath(QStringLiteral("none.txt")));
        QVERIFY(!missing.ok());
        QVERIFY(missing.error().contains(QStringLiteral("none.txt: file not found")));
    }

    void defaultStepsAreOnePerAction()
    {
        Vocabulary v({QStringLiteral("a"), QStringLiteral("b")});
        QVERIFY(!v.hasSteps());
        QCOMPARE(v.steps().size(), std::size_t(2));
        QCOMPARE(v.stepOf(1), 1);
        v.setBackground({QStringLiteral("b")});
        QVERIFY(v.isBackground(1));
        QVERIFY(!v.isBackground(0));
    }
};

QTEST_GUILESS_MAIN(TestVocabulary)
#include "test_vocabulary.moc"
