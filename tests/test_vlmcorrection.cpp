// correctStream end to end: real frames from a generated video sent to a scripted
// OpenAI-compatible server, answers parsed and accepted; the simulated VLM; failures recorded.
#include "data/dataset.h"
#include "scriptedserver.h"
#include "synth/synthesizer.h"
#include "testutil.h"
#include "vlm/vlmcorrection.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QTemporaryDir>
#include <QtTest>

using namespace xtas;
using xtas::test::Reply;
using xtas::test::ScriptedServer;

class TestVlmCorrection : public QObject {
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    Dataset m_ds;
    StreamForCorrection m_stream;
    Segment m_short, m_long;

    QByteArray answer(const QString &text)
    {
        return QJsonDocument(QJsonObject{{QStringLiteral("choices"), QJsonArray{QJsonObject{
            {QStringLiteral("message"), QJsonObject{{QStringLiteral("content"), text}}}, {QStringLiteral("finish_reason"), QStringLiteral("stop")}}}}}).toJson();
    }

private Q_SLOTS:
    void initTestCase()
    {
        SynthConfig c;
        c.handTrain = 1;
        c.handVal = 0;
        c.robotTrain = c.robotVal = c.robotTest = c.robotCal = 0;
        c.lengthScale = 1.0;
        auto ds = Synthesizer(c).run(m_dir.filePath(QStringLiteral("ds")));
        QVERIFY2(ds.ok(), qPrintable(ds.error()));
        m_ds = *ds;
        const StreamRef ref{0, 0};
        m_stream.name = m_ds.stream(ref).name;
        // The truth with segments under 30 frames absorbed by their predecessor, so that only the
        // damage done below is flagged.
        FrameLabels truthLabels = *m_ds.loadLabels(ref);
        Segments segs = segmentsFromLabels(truthLabels);
        for (std::size_t i = 1; i < segs.size(); ++i)
            if (segs[i].length() < 30)
                for (int t = segs[i].start; t < segs[i].end; ++t)
                    truthLabels[std::size_t(t)] = truthLabels[std::size_t(segs[i].start - 1)];
        if (segs.front().length() < 30)
            for (int t = 0; t < segs.front().end; ++t)
                truthLabels[std::size_t(t)] = truthLabels[std::size_t(segs.front().end)];
        m_stream.truth = truthLabels;
        for (const Segment &seg : segmentsFromLabels(truthLabels))
            QVERIFY(seg.length() >= 30);
        m_stream.video = m_ds.absolutePath(m_ds.stream(ref).video);
        // The prediction: the truth with a 6-frame spurious segment inside the 3rd segment, and the
        // 5th segment relabelled wrongly with low confidence.
        const Segments truth = segmentsFromLabels(*m_stream.truth);
        m_stream.prediction = *m_stream.truth;
        m_stream.confidence.assign(m_stream.prediction.size(), 0.95f);
        // Two long truth segments to damage (the synthetic grammar has plenty).
        // The short insertion goes into the middle of a segment long enough that both remaining
        // parts stay at 30 frames or more.
        std::vector<Segment> longOnes;
        for (const Segment &seg : truth)
            if (seg.length() >= 72)
                longOnes.push_back(seg);
        QVERIFY(longOnes.size() >= 2);
        const Segment third = longOnes[0];
        const int middle = (third.start + third.end) / 2;
        m_short = {middle - 3, middle + 3, (third.label + 1) % 22};
        for (int t = m_short.start; t < m_short.end; ++t)
            m_stream.prediction[std::size_t(t)] = m_short.label;
        const Segment fifth = longOnes[1];
        m_long = {fifth.start, fifth.end, (fifth.label + 3) % 22};
        for (int t = m_long.start; t < m_long.end; ++t) {
            m_stream.prediction[std::size_t(t)] = m_long.label;
            m_stream.confidence[std::size_t(t)] = 0.3f;
        }
    }

    void serverAnswersAreApplied()
    {
        ScriptedServer server;
        const QString before = m_ds.vocabulary.name((*m_stream.truth)[std::size_t(m_short.start)]);
        const QString right = m_ds.vocabulary.name((*m_stream.truth)[std::size_t(m_long.start)]);
        // Questions go out in segment order: the short (boundary) one, then the long (classify) one.
        server.script = {{200, "application/json", answer(QStringLiteral("ACTION: %1").arg(before))},
                         {200, "application/json", answer(QStringLiteral("The robot is doing it.\nACTION: \"%1\"").arg(right))}};
        VlmOptions o;
        o.model = QStringLiteral("test-vlm");
        o.concurrency = 1;
        auto backend = makeVlmBackend(server.endpoint(), o, m_ds.vocabulary);
        QVERIFY2(backend.ok(), qPrintable(backend.error()));
        auto r = correctStream(m_stream, m_ds.vocabulary, **backend, CorrectionOptions{});
        QVERIFY2(r.ok(), qPrintable(r.error()));
        QCOMPARE(r->queries, 2);
        QCOMPARE(int(r->suggestions[0].mode), int(QueryMode::Boundary));
        QCOMPARE(int(r->suggestions[1].mode), int(QueryMode::Classify));
        QVERIFY(r->suggestions[0].suggestion.accepted && r->suggestions[1].suggestion.accepted);
        QVERIFY(r->corrected == *m_stream.truth);
        QVERIFY(*r->editAfter > *r->editBefore);
        // The requests carried 8 real frames each, 336 x 336 JPEG; the classify question withholds the label.
        QCOMPARE(int(server.requests.size()), 2);
        for (std::size_t i = 0; i < 2; ++i) {
            const QByteArray &req = server.requests[i];
            const QJsonObject body = QJsonDocument::fromJson(req.mid(req.indexOf("\r\n\r\n") + 4)).object();
            const QJsonArray content = body.value(QStringLiteral("messages")).toArray()[0].toObject().value(QStringLiteral("content")).toArray();
            QCOMPARE(content.size(), 1 + 8);
            const QString url = content[1].toObject().value(QStringLiteral("image_url")).toObject().value(QStringLiteral("url")).toString();
            QVERIFY(url.startsWith(QStringLiteral("data:image/jpeg;base64,")));
            const QImage frame = QImage::fromData(QByteArray::fromBase64(url.mid(23).toLatin1()), "JPG");
            QCOMPARE(frame.size(), QSize(336, 336));
            if (i == 1) {
                const QString prompt = content[0].toObject().value(QStringLiteral("text")).toString();
                QVERIFY(prompt.contains(m_ds.vocabulary.name(m_long.label))); // every class is listed ...
                QVERIFY(!prompt.contains(QStringLiteral("current")));          // ... but not marked as the model's
            }
        }
        const QJsonObject j = r->toJson(m_ds.vocabulary);
        QCOMPARE(j.value(QStringLiteral("flagged")).toInt(), 2);
        QCOMPARE(j.value(QStringLiteral("accepted")).toInt(), 2);
        QCOMPARE(j.value(QStringLiteral("suggestions")).toArray()[1].toObject().value(QStringLiteral("suggested")).toString(), right);
        QCOMPARE(j.value(QStringLiteral("suggestions")).toArray()[1].toObject().value(QStringLiteral("finish_reason")).toString(), QStringLiteral("stop"));
    }

    void nonsenseAndSilenceAreRecorded()
    {
        ScriptedServer server;
        server.script = {{200, "application/json", answer(QStringLiteral("I cannot tell."))}};
        VlmOptions o;
        o.model = QStringLiteral("test-vlm");
        auto backend = makeVlmBackend(server.endpoint(), o, m_ds.vocabulary);
        auto r = correctStream(m_stream, m_ds.vocabulary, **backend, CorrectionOptions{});
        QVERIFY(r.ok());
        for (const SuggestionRecord &s : r->suggestions) {
            QCOMPARE(s.suggestion.suggested, -1);
            QCOMPARE(s.answer, QStringLiteral("I cannot tell."));
        }
        QVERIFY(r->corrected == m_stream.prediction);
        QVERIFY(r->toJson(m_ds.vocabulary).value(QStringLiteral("suggestions")).toArray()[0].toObject().value(QStringLiteral("suggested")).isNull());
        // No server at all: every question is answered "(no answer: ...)".
        o.retries = 0;
        o.timeoutMs = 500;
        auto down = makeVlmBackend(QStringLiteral("http://127.0.0.1:1/v1"), o, m_ds.vocabulary);
        auto none = correctStream(m_stream, m_ds.vocabulary, **down, CorrectionOptions{});
        QVERIFY(none.ok());
        QVERIFY(none->suggestions[0].answer.startsWith(QStringLiteral("(no answer:")));
        QVERIFY(none->corrected == m_stream.prediction);
    }

    void simulatedVlm()
    {
        auto perfect = makeVlmBackend(QStringLiteral("simulate:accuracy=1"), {}, m_ds.vocabulary);
        QVERIFY(perfect.ok());
        QVERIFY((*perfect)->describe().contains(QStringLiteral("SIMULATED")));
        auto r = correctStream(m_stream, m_ds.vocabulary, **perfect, CorrectionOptions{});
        QVERIFY(r.ok());
        QVERIFY(r->corrected == *m_stream.truth);
        auto wrong = makeVlmBackend(QStringLiteral("simulate:accuracy=0,seed=3"), {}, m_ds.vocabulary);
        CorrectionOptions none;
        none.rule = AcceptRule::None;
        auto w = correctStream(m_stream, m_ds.vocabulary, **wrong, none);
        QVERIFY(w.ok());
        QVERIFY(w->suggestions[1].suggestion.suggested != (*m_stream.truth)[std::size_t(m_long.start)]);
        auto again = correctStream(m_stream, m_ds.vocabulary, **wrong, none);
        QCOMPARE(again->suggestions[1].suggestion.suggested, w->suggestions[1].suggestion.suggested); // deterministic
        // Bad endpoints and a simulation without ground truth.
        QVERIFY(!makeVlmBackend(QStringLiteral("simulate:accuracy=2"), {}, m_ds.vocabulary).ok());
        VlmOptions named;
        named.model = QStringLiteral("m");
        QVERIFY(!makeVlmBackend(QStringLiteral("ftp://x"), named, m_ds.vocabulary).ok());
        QVERIFY(makeVlmBackend(QStringLiteral("http://127.0.0.1:8000/v1"), {}, m_ds.vocabulary).error().contains(QStringLiteral("--vlm-model")));
        StreamForCorrection blind = m_stream;
        blind.truth.reset();
        QVERIFY(correctStream(blind, m_ds.vocabulary, **perfect, CorrectionOptions{}).error().contains(QStringLiteral("ground truth")));
    }

    void missingVideoIsAnError()
    {
        VlmOptions o;
        o.model = QStringLiteral("m");
        auto backend = makeVlmBackend(QStringLiteral("http://127.0.0.1:1/v1"), o, m_ds.vocabulary);
        StreamForCorrection s = m_stream;
        s.video = m_dir.filePath(QStringLiteral("nope.mp4"));
        auto r = correctStream(s, m_ds.vocabulary, **backend, CorrectionOptions{});
        QVERIFY(!r.ok());
        QVERIFY2(r.error().contains(QStringLiteral("nope.mp4: video not found")), qPrintable(r.error()));
    }
};

QTEST_GUILESS_MAIN(TestVlmCorrection)
#include "test_vlmcorrection.moc"
