// The whole review workflow through WorkbenchSession with the sample's real model, without
// widgets: open, infer (kept with the dataset), review, accept all, save, reopen.
#include "annotation/annotationeditor.h"
#include "ml/overlaypredictor.h"
#include "session/workbenchsession.h"
#include "testutil.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QtTest>

using namespace xtas;

class TestSessionInference : public QObject {
    Q_OBJECT
    QTemporaryDir m_tmp;

private Q_SLOTS:
    void openInferReviewAcceptAllSaveReopen()
    {
        const QString data = m_tmp.filePath(QStringLiteral("toycar"));
        QVERIFY(test::copyTree(QStringLiteral(XTAS_SOURCE_DIR "/samples/toycar"), data));
        const QString stream = QStringLiteral("robot_001_left");
        const QString suggestions = m_tmp.filePath(QStringLiteral("suggestions.json"));
        int accepted = 0;
        FrameLabels predicted;
        {
            WorkbenchSession session;
            QVERIFY(session.openDataset(data));
            QVERIFY(session.overlays().isEmpty());
            QVERIFY(!session.bundle().isEmpty());
            auto overlays = predictOverlays(session.dataset(), session.bundle(), {stream}, 1, nullptr, {});
            QVERIFY2(overlays, overlays ? "" : qPrintable(overlays.error()));
            session.setOverlays(std::move(*overlays), true);
            predicted = session.overlay(stream)->prediction;
            session.setReviewScope({stream});
            QVERIFY(!session.review().items().empty());
            // A VLM that answers every flagged segment with the ground truth's majority label.
            const FrameLabels truth = *session.dataset().loadLabels(session.dataset().find(stream));
            QJsonArray list;
            for (const FlaggedSegment &f : session.overlay(stream)->flags) {
                std::vector<int> votes(std::size_t(session.dataset().vocabulary.size()), 0);
                for (int t = f.segment.start; t < f.segment.end; ++t)
                    ++votes[std::size_t(truth[std::size_t(t)])];
                const int majority = int(std::max_element(votes.begin(), votes.end()) - votes.begin());
                list.append(QJsonObject{{QStringLiteral("start"), f.segment.start}, {QStringLiteral("end"), f.segment.end},
                                        {QStringLiteral("current"), session.dataset().vocabulary.name(f.segment.label)},
                                        {QStringLiteral("suggested"), session.dataset().vocabulary.name(majority)}});
            }
            QVERIFY(!list.isEmpty());
            test::writeFile(suggestions, QJsonDocument(QJsonObject{{QStringLiteral("streams"),
                                                                    QJsonArray{QJsonObject{{QStringLiteral("stream"), stream}, {QStringLiteral("suggestions"), list}}}}})
                                             .toJson());
            QVERIFY(session.loadSuggestions(suggestions));
            const auto plan = session.planAcceptAll(AcceptRule::EditSafe);
            QCOMPARE(plan.total, int(list.size()));
            QVERIFY2(plan.kept > 0, qPrintable(plan.summary())); // the truth's labels cannot lower Edit
            const Expected<int> written = session.applyAcceptAll(plan);
            QVERIFY2(written, written ? "" : qPrintable(written.error()));
            accepted = *written;
            QCOMPARE(accepted, plan.kept);
            QVERIFY(session.saveAll().isEmpty());
        }
        WorkbenchSession again;
        QVERIFY(again.openDataset(data));
        const StreamOverlay *kept = again.overlay(stream); // no inference: what the last session kept
        QVERIFY(kept);
        QCOMPARE(kept->prediction, predicted);
        QVERIFY(!kept->probabilities.empty());
        QVERIFY(again.loadSuggestions(suggestions));
        again.setReviewScope({stream});
        const auto &items = again.review().items();
        QCOMPARE(int(std::count_if(items.begin(), items.end(), [](const ReviewItem &i) { return i.decision == ReviewDecision::Accepted; })), accepted);
        const AnnotationEditor *e = *again.editor(stream);
        QVERIFY(std::any_of(e->document().segments.begin(), e->document().segments.end(), [](const AnnotatedSegment &s) { return s.source == Provenance::Vlm; }));
    }
};

QTEST_GUILESS_MAIN(TestSessionInference)
#include "test_session_inference.moc"
