// VLM correction logic: answer parsing, flagging, context frames, prompts, acceptance rules.
#include "data/vocabulary.h"
#include "vlm/acceptance.h"
#include "vlm/answerparser.h"
#include "vlm/contextwindow.h"
#include "vlm/flagging.h"
#include "vlm/prompts.h"

#include <QtTest>

using namespace xtas;

namespace {
const QStringList kCandidates{QStringLiteral("pick_wheel"), QStringLiteral("mount_wheel"), QStringLiteral("insert_bolt"),
                              QStringLiteral("pick_bolt"), QStringLiteral("idle")};
} // namespace

class TestVlm : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void parsing_data()
    {
        QTest::addColumn<QString>("answer");
        QTest::addColumn<int>("kind"); // 0 label, 1 keep, 2 none
        QTest::addColumn<int>("candidate");
        QTest::newRow("exact") << QStringLiteral("ACTION: mount_wheel") << 0 << 1;
        QTest::newRow("case and spaces") << QStringLiteral("action:   Mount Wheel") << 0 << 1;
        QTest::newRow("quotes and period") << QStringLiteral("ACTION: \"pick_bolt\".") << 0 << 3;
        QTest::newRow("markdown") << QStringLiteral("**ACTION:** `insert_bolt`") << 0 << 2;
        QTest::newRow("hyphen") << QStringLiteral("ACTION: pick-wheel") << 0 << 0;
        QTest::newRow("extra text after") << QStringLiteral("ACTION: idle. The gripper rests near the tray.") << 0 << 4;
        QTest::newRow("reasoning before") << QStringLiteral("The hand reaches the tray and grasps a wheel.\nACTION: pick_wheel") << 0 << 0;
        QTest::newRow("last marker wins") << QStringLiteral("Answer as ACTION: <label>\nACTION: pick_bolt") << 0 << 3;
        QTest::newRow("keep") << QStringLiteral("ACTION: KEEP") << 1 << -1;
        QTest::newRow("equals sign") << QStringLiteral("Action = mount wheel") << 0 << 1;
        QTest::newRow("unknown label") << QStringLiteral("ACTION: fly_away") << 2 << -1;
        QTest::newRow("no marker") << QStringLiteral("mount_wheel") << 2 << -1;
        QTest::newRow("empty") << QString() << 2 << -1;
        QTest::newRow("marker without label") << QStringLiteral("ACTION:") << 2 << -1;
        QTest::newRow("prefix of a longer word") << QStringLiteral("ACTION: idlewhile") << 2 << -1;
        QTest::newRow("nonsense") << QStringLiteral("\xF0\x9F\xA4\x96 ??? ACTION: !!!") << 2 << -1;
    }
    void parsing()
    {
        QFETCH(QString, answer);
        QFETCH(int, kind);
        QFETCH(int, candidate);
        const ParsedAnswer p = parseActionAnswer(answer, kCandidates, true);
        QCOMPARE(int(p.kind), kind);
        QCOMPARE(p.candidate, candidate);
        QCOMPARE(p.raw, answer);
    }

    void keepOnlyWhenAllowed()
    {
        QCOMPARE(int(parseActionAnswer(QStringLiteral("ACTION: keep"), kCandidates, false).kind), int(ParsedAnswer::Kind::None));
        QCOMPARE(normaliseLabelText(QStringLiteral(" `Pick  Wheel` ")), QStringLiteral("pick_wheel"));
    }

    void flagging()
    {
        // Segments: 0 x40 (confident), 1 x10 (short), 2 x50 (low confidence).
        FrameLabels pred(40, 0);
        pred.insert(pred.end(), 10, 1);
        pred.insert(pred.end(), 50, 2);
        std::vector<float> conf(100, 0.9f);
        for (int t = 50; t < 100; ++t)
            conf[std::size_t(t)] = 0.4f;
        const auto flagged = flagSegments(pred, conf);
        QCOMPARE(flagged.size(), std::size_t(2));
        QVERIFY(flagged[0].tooShort && !flagged[0].lowConfidence);
        QCOMPARE(flagged[0].segment.start, 40);
        QVERIFY(flagged[1].lowConfidence && !flagged[1].tooShort);
        QCOMPARE(flagged[1].meanConfidence, double(0.4f));
        // Both thresholds are parameters.
        QCOMPARE(flagSegments(pred, conf, {0.3, 5}).size(), std::size_t(0));
        QCOMPARE(flagSegments(pred, conf, {0.95, 5}).size(), std::size_t(3));
    }

    void contextFrames()
    {
        // Segment [100, 110) in a 1000-frame stream: window [85, 125), 8 frames at the middle of 5-frame parts.
        const ContextWindow w = contextWindow({100, 110, 3}, 1000, 40, 8);
        QCOMPARE(w.start, 85);
        QCOMPARE(w.end, 125);
        const int expected[] = {87, 92, 97, 102, 107, 112, 117, 122};
        for (int i = 0; i < 8; ++i)
            QCOMPARE(w.frames[std::size_t(i)].frame, expected[i]);
        QCOMPARE(int(w.frames[0].part), int(ContextPart::Before));
        QCOMPARE(int(w.frames[2].part), int(ContextPart::Before));
        QCOMPARE(int(w.frames[3].part), int(ContextPart::Flagged));
        QCOMPARE(int(w.frames[4].part), int(ContextPart::Flagged));
        QCOMPARE(int(w.frames[5].part), int(ContextPart::After));
        // At the start of a stream the window shifts inside it; a short stream is used whole.
        const ContextWindow first = contextWindow({0, 6, 1}, 1000);
        QCOMPARE(first.start, 0);
        QCOMPARE(first.end, 40);
        const ContextWindow tiny = contextWindow({2, 4, 1}, 5, 40, 8);
        QCOMPARE(tiny.start, 0);
        QCOMPARE(tiny.end, 5);
        QCOMPARE(tiny.frames.size(), std::size_t(5));
        for (const ContextFrame &f : tiny.frames)
            QVERIFY(f.frame >= 0 && f.frame < 5);
    }

    void promptsWithholdTheModelsLabel()
    {
        const ContextWindow w = contextWindow({100, 160, 3}, 1000);
        QCOMPARE(int(queryModeFor({100, 160, 3})), int(QueryMode::Classify));
        QCOMPARE(int(queryModeFor({100, 119, 3})), int(QueryMode::Boundary));
        QCOMPARE(int(queryModeFor({100, 120, 3})), int(QueryMode::Classify));
        const Vocabulary v = Vocabulary::toyCarAssembly();
        const QString classify = classifyPrompt(w, v.names(), QStringLiteral("a toy-car assembly"));
        QVERIFY(classify.contains(QStringLiteral("ACTION: <label>")));
        for (const QString &name : v.names())
            QVERIFY(classify.contains(name));
        QVERIFY(classify.contains(QStringLiteral("Frame 1 (FLAGGED)")));
        QVERIFY(!classify.contains(QStringLiteral("current")));
        const QString boundary = boundaryPrompt(contextWindow({100, 110, 3}, 1000), QStringLiteral("pick_wheel"), QStringLiteral("mount_wheel"));
        QVERIFY(boundary.contains(QStringLiteral("- pick_wheel")));
        QVERIFY(boundary.contains(QStringLiteral("- mount_wheel")));
        QVERIFY(boundary.contains(QStringLiteral("KEEP")));
        QVERIFY(boundary.contains(QStringLiteral("Frame 1 (BEFORE)")));
        QVERIFY(!boundaryPrompt(contextWindow({0, 10, 3}, 1000), QString(), QStringLiteral("x")).contains(QStringLiteral("action BEFORE")));
    }

    void editSafeKeepsOnlyWhenEditDoesNotFall()
    {
        // Truth: 0 0 0 0 1 1 1 1. Prediction has a spurious 2 at frames 2-3.
        const FrameLabels truth{0, 0, 0, 0, 1, 1, 1, 1};
        const FrameLabels pred{0, 0, 2, 2, 1, 1, 1, 1};
        std::vector<Suggestion> good{{{2, 4, 2}, 0, false}};
        AcceptanceResult r = applyAcceptanceRule(AcceptRule::EditSafe, pred, good, nullptr, &truth, {});
        QVERIFY(good[0].accepted);
        QVERIFY(r.corrected == truth);
        QVERIFY(*r.editAfter > *r.editBefore);
        // Jointly harmful suggestions are all rejected.
        std::vector<Suggestion> bad{{{2, 4, 2}, 0, false}, {{4, 8, 1}, 3, false}};
        r = applyAcceptanceRule(AcceptRule::EditSafe, pred, bad, nullptr, &truth, {});
        QVERIFY(!bad[0].accepted && !bad[1].accepted);
        QVERIFY(r.corrected == pred);
        // Without ground truth the audit rule accepts nothing.
        r = applyAcceptanceRule(AcceptRule::EditSafe, pred, good, nullptr, nullptr, {});
        QVERIFY(!good[0].accepted);
        QVERIFY(!r.editBefore.has_value());
    }

    void setSafeNeedsTheSetAndNoNewSegments()
    {
        const FrameLabels pred{0, 0, 2, 2, 1, 1, 1, 1};
        ByteMatrix sets;
        sets.rows = 4;
        sets.cols = 8;
        sets.data.assign(32, 0);
        const auto member = [&sets](int c, int t) { sets.data[std::size_t(c) * 8 + std::size_t(t)] = 1; };
        member(0, 2);
        member(0, 3); // label 0 in the set on both flagged frames
        member(3, 3); // label 3 on one of two frames: not a majority
        std::vector<Suggestion> s{{{2, 4, 2}, 0, false}};
        AcceptanceResult r = applyAcceptanceRule(AcceptRule::SetSafe, pred, s, &sets, nullptr, {});
        QVERIFY(s[0].accepted);
        QVERIFY((r.corrected == FrameLabels{0, 0, 0, 0, 1, 1, 1, 1}));
        std::vector<Suggestion> minority{{{2, 4, 2}, 3, false}};
        applyAcceptanceRule(AcceptRule::SetSafe, pred, minority, &sets, nullptr, {});
        QVERIFY(!minority[0].accepted);
        // A relabel that splits nothing but creates an extra segment is refused: 1 1 1 1 -> 1 3 3 1 style.
        const FrameLabels longer{0, 0, 1, 1, 1, 1, 1, 1};
        ByteMatrix all = sets;
        all.data.assign(32, 1);
        std::vector<Suggestion> grows{{{3, 5, 1}, 2, false}};
        applyAcceptanceRule(AcceptRule::SetSafe, longer, grows, &all, nullptr, {});
        QVERIFY(!grows[0].accepted);
        // "none" records only.
        std::vector<Suggestion> none{{{2, 4, 2}, 0, false}};
        r = applyAcceptanceRule(AcceptRule::None, pred, none, &sets, nullptr, {});
        QVERIFY(!none[0].accepted);
        QVERIFY(r.corrected == pred);
        AcceptRule parsed;
        QVERIFY(parseAcceptRule(QStringLiteral("set-safe"), &parsed) && parsed == AcceptRule::SetSafe);
        QVERIFY(!parseAcceptRule(QStringLiteral("yolo"), &parsed));
    }
};

QTEST_GUILESS_MAIN(TestVlm)
#include "test_vlm.moc"
