// Inter-annotator agreement: Cohen's kappa and the per-class counts on hand-checked cases, the
// folder reader (label files, results form, annotation documents; streams only one side has), and
// GTEA ground truth against real MS-TCN predictions, where accuracy, Edit and F1 must equal the
// reference evaluation and kappa the value computed independently with NumPy.
#include "data/annotationdocument.h"
#include "eval/agreement.h"
#include "eval/folderscoring.h"
#include "testutil.h"

#include <QJsonObject>
#include <QTemporaryDir>
#include <QtTest>

using namespace xtas;

namespace {

AgreementScores agreementOf(const std::vector<std::pair<FrameLabels, FrameLabels>> &pairs, int classes)
{
    AgreementCounter counter(classes, std::vector<bool>(size_t(classes), false));
    for (const auto &[a, b] : pairs)
        if (auto ok = counter.add(a, b, QStringLiteral("s")); !ok)
            qWarning("%s", qPrintable(ok.error()));
    return counter.scores();
}

void writeLines(const QString &path, const QStringList &labels) { test::writeFile(path, (labels.join(QLatin1Char('\n')) + QLatin1Char('\n')).toUtf8()); }

} // namespace

class TestAgreement : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void kappaOnHandCheckedCases()
    {
        // p_o = 3/4; a uses 0,1 twice each, b uses 0 once and 1 three times: p_e = 1/2, kappa = 1/2.
        AgreementScores s = agreementOf({{{0, 0, 1, 1}, {0, 1, 1, 1}}}, 2);
        QCOMPARE(s.accuracy, 75.0);
        QVERIFY(s.kappa);
        QCOMPARE(*s.kappa, 0.5);
        QCOMPARE(s.perClass[0].framesA, qint64(2));
        QCOMPARE(s.perClass[0].framesB, qint64(1));
        QCOMPARE(s.perClass[0].both, qint64(1));
        QCOMPARE(s.perClass[0].dice(), 2.0 / 3.0);
        QCOMPARE(s.perClass[1].dice(), 4.0 / 5.0);
        // Complete disagreement between two balanced annotators is below chance.
        s = agreementOf({{{0, 1}, {1, 0}}}, 2);
        QCOMPARE(*s.kappa, -1.0);
        // Identical labels: kappa 1, Edit and F1 100.
        s = agreementOf({{{0, 0, 2, 2, 1}, {0, 0, 2, 2, 1}}}, 3);
        QCOMPARE(*s.kappa, 1.0);
        QCOMPARE(s.edit, 100.0);
        QCOMPARE(s.f1[2], 100.0);
        QCOMPARE(s.perClass[1].dice(), 1.0);
        // One class everywhere on both sides: chance agreement is 1, kappa undefined (not 0, not 1).
        s = agreementOf({{{1, 1, 1}, {1, 1, 1}}}, 2);
        QVERIFY(!s.kappa);
        QVERIFY(s.toJson(Vocabulary({QStringLiteral("a"), QStringLiteral("b")}))[QStringLiteral("kappa")].isNull());
        QCOMPARE(s.perClass[0].dice(), 1.0); // unused by both: agree
    }

    void kappaIsPooledOverStreams()
    {
        // Each stream alone has one class per side (kappa undefined); pooled they differ in use.
        const AgreementScores s = agreementOf({{{0, 0}, {0, 0}}, {{1, 1}, {1, 0}}}, 2);
        // p_o = 3/4; a: 2 x 0, 2 x 1; b: 3 x 0, 1 x 1 -> p_e = 1/2, kappa = 1/2.
        QCOMPARE(*s.kappa, 0.5);
        QCOMPARE(s.streams, 2);
        QCOMPARE(s.frames, qint64(4));
    }

    void differentLengthsAreAnError()
    {
        AgreementCounter counter(2, {false, false});
        auto added = counter.add({0, 1, 1}, {0, 1}, QStringLiteral("a/s1.txt vs b/s1.txt"));
        QVERIFY(!added);
        QCOMPARE(added.error(), QStringLiteral("a/s1.txt vs b/s1.txt: a has 3 frames and b 2; agreement needs the same frames"));
    }

    void foldersOfEveryFormat()
    {
        QTemporaryDir dir;
        const QString a = dir.filePath(QStringLiteral("a")), b = dir.filePath(QStringLiteral("b"));
        writeLines(a + QStringLiteral("/s1.txt"), {QStringLiteral("cut"), QStringLiteral("cut"), QStringLiteral("fry"), QStringLiteral("fry")});
        writeLines(a + QStringLiteral("/s2.txt"), {QStringLiteral("fry"), QStringLiteral("fry")});
        writeLines(a + QStringLiteral("/only_a.txt"), {QStringLiteral("fry")});
        // b: s1 in the results form (no extension), s2 as an annotation document, review.json ignored.
        test::writeFile(b + QStringLiteral("/s1"), "### Frame level recognition: ###\ncut fry fry fry\n");
        const Vocabulary v({QStringLiteral("cut"), QStringLiteral("fry")});
        const AnnotationDocument doc = AnnotationDocument::fromLabels(QStringLiteral("s2"), {1, 0}, Provenance::Human, QStringLiteral("b"), QDateTime());
        QVERIFY(doc.save(b + QStringLiteral("/s2.json"), v));
        test::writeFile(b + QStringLiteral("/review.json"), "{\"schema\": \"xtas-review\"}");
        auto result = measureAgreement({a, b, QString(), {}});
        QVERIFY2(result, qPrintable(result.error()));
        QCOMPARE(result->vocabulary.names(), (QStringList{QStringLiteral("cut"), QStringLiteral("fry")}));
        QCOMPARE(result->streams.size(), size_t(2));
        QCOMPARE(result->total.frames, qint64(6));
        QCOMPARE(result->total.accuracy, 100.0 * 4 / 6);
        QCOMPARE(result->notes, QStringList{QStringLiteral("1 streams only in a, not compared: only_a")});
        QCOMPARE(result->streams[1].name, QStringLiteral("s2"));
        QCOMPARE(result->streams[1].scores.accuracy, 50.0);

        // An annotation document with unlabelled frames cannot be compared frame by frame.
        AnnotationDocument partial = AnnotationDocument::empty(QStringLiteral("s2"), 2);
        QVERIFY(partial.save(b + QStringLiteral("/s2.json"), v));
        auto refused = measureAgreement({a, b, QString(), {}});
        QVERIFY(!refused);
        QVERIFY2(refused.error().endsWith(QStringLiteral("s2.json: 2 frames are unlabelled; agreement needs every frame labelled")),
                 qPrintable(refused.error()));
        QVERIFY(!measureAgreement({a, dir.filePath(QStringLiteral("none")), QString(), {}}));
        QTemporaryDir empty;
        auto nothing = measureAgreement({a, empty.path(), QString(), {}});
        QVERIFY(!nothing);
        QVERIFY2(nothing.error().endsWith(QStringLiteral("have no stream in common")), qPrintable(nothing.error()));
    }

    void gteaAgainstMsTcnPredictions()
    {
        XTAS_REQUIRE_GTEA(gtea);
        const QString gt = gtea + QStringLiteral("/groundTruth"), pred = gtea + QStringLiteral("/predictions/mstcn_split1");
        // b's streams are a's subset: agree compares the 7 both have, as score does.
        auto result = measureAgreement({gt, pred, QString(), {QStringLiteral("background")}});
        QVERIFY2(result, qPrintable(result.error()));
        FolderScoringOptions scoring;
        scoring.groundTruthDir = gt;
        scoring.predictionDir = pred;
        scoring.background = {QStringLiteral("background")};
        auto reference = scoreFolders(scoring);
        QVERIFY(reference);
        QCOMPARE(result->total.streams, 7);
        QCOMPARE(result->total.frames, qint64(9110));
        QCOMPARE(result->total.accuracy, reference->total.accuracy);
        QCOMPARE(result->total.edit, reference->total.edit);
        for (int k = 0; k < 3; ++k)
            QCOMPARE(result->total.f1[k], reference->total.f1[k]);
        // NumPy over the same files: p_o = 0.757739, p_e = 0.137968.
        QVERIFY(result->total.kappa);
        QVERIFY2(std::abs(*result->total.kappa - 0.7189649763957793) < 1e-12, qPrintable(QString::number(*result->total.kappa, 'g', 17)));
        QCOMPARE(result->notes.size(), 1); // 21 ground-truth streams have no prediction
    }
};

QTEST_GUILESS_MAIN(TestAgreement)
#include "test_agreement.moc"
