// WorkbenchSession without widgets: whole workflows (open, predictions, suggestions, review,
// accept-all, save, reopen) on a copy of the bundled sample, with predictions written here.
#include "annotation/annotationeditor.h"
#include "data/labelfile.h"
#include "data/npy.h"
#include "jobs/jobqueue.h"
#include "jobs/threadjob.h"
#include "review/predictionsinfo.h"
#include "session/workbenchsession.h"
#include "testutil.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSemaphore>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QUndoGroup>
#include <QUndoStack>
#include <QtTest>

using namespace xtas;

namespace {

const QString kStream = QStringLiteral("robot_001_left");
const QString kOther = QStringLiteral("robot_002_left");
constexpr int kWrong = 21; // adjust_part: not in the sample's ground truth

// The prediction of `stream`: its ground truth, except that the first `n` segments of 30 frames
// or more are predicted as kWrong with confidence 0.2 (flagged); a suggestions entry per such
// segment proposes the true label.
QJsonObject writePrediction(const Dataset &ds, const QString &stream, const QString &dir, int n)
{
    const FrameLabels truth = *ds.loadLabels(ds.find(stream));
    FrameLabels predicted = truth;
    std::vector<float> confidence(truth.size(), 0.9f);
    QJsonArray suggestions;
    for (const Segment &s : segmentsFromLabels(truth)) {
        if (int(suggestions.size()) == n)
            break;
        if (s.end - s.start < 30)
            continue;
        for (int t = s.start; t < s.end; ++t) {
            predicted[std::size_t(t)] = kWrong;
            confidence[std::size_t(t)] = 0.2f;
        }
        suggestions.append(QJsonObject{{QStringLiteral("start"), s.start}, {QStringLiteral("end"), s.end},
                                       {QStringLiteral("current"), ds.vocabulary.name(kWrong)},
                                       {QStringLiteral("suggested"), ds.vocabulary.name(s.label)}, {QStringLiteral("answer"), QStringLiteral("ok")}});
    }
    QDir().mkpath(dir);
    if (!writeLabelFile(QDir(dir).filePath(stream + QStringLiteral(".txt")), predicted, ds.vocabulary))
        qFatal("cannot write the prediction");
    FloatMatrix row(1, int(confidence.size()));
    std::copy(confidence.begin(), confidence.end(), row.mutableData());
    if (!writeNpy(QDir(dir).filePath(stream + QStringLiteral(".confidence.npy")), row))
        qFatal("cannot write the confidence");
    return QJsonObject{{QStringLiteral("stream"), stream}, {QStringLiteral("suggestions"), suggestions}};
}

void writeSuggestions(const QString &path, const QJsonArray &streams)
{
    test::writeFile(path, QJsonDocument(QJsonObject{{QStringLiteral("streams"), streams}}).toJson());
}

int countDecided(const ReviewQueue &queue, ReviewDecision decision)
{
    return int(std::count_if(queue.items().begin(), queue.items().end(), [&](const ReviewItem &i) { return i.decision == decision; }));
}

} // namespace

class TestSession : public QObject {
    Q_OBJECT
    QTemporaryDir m_tmp;
    QString m_data; // a fresh copy of the sample per test function

private Q_SLOTS:
    void init()
    {
        QVERIFY(m_tmp.isValid());
        m_data = QDir(m_tmp.path()).filePath(QString::fromLatin1(QTest::currentTestFunction()));
        QVERIFY(test::copyTree(QStringLiteral(XTAS_SOURCE_DIR "/samples/toycar"), m_data));
    }

    // Open, predictions, suggestions, Accept All, save; a new session on the same folder finds
    // every decision again (each one, not only the first).
    void acceptAllIsSavedAndReopened()
    {
        const QString preds = QDir(m_data).filePath(QStringLiteral("preds"));
        QJsonArray streams;
        {
            WorkbenchSession session;
            QVERIFY(session.openDataset(m_data));
            streams.append(writePrediction(session.dataset(), kStream, preds, 3));
            writeSuggestions(QDir(m_data).filePath(QStringLiteral("suggestions.json")), streams);
            QStringList problems;
            QCOMPARE(session.loadPredictions(preds, &problems), 1);
            QVERIFY(session.loadSuggestions(QDir(m_data).filePath(QStringLiteral("suggestions.json"))));
            session.setReviewScope({kStream});
            const auto plan = session.planAcceptAll(AcceptRule::EditSafe);
            QCOMPARE(plan.total, 3);
            QCOMPARE(plan.kept, 3);
            QVERIFY(plan.summary().contains(kStream));
            const Expected<int> written = session.applyAcceptAll(plan);
            QVERIFY2(written, written ? "" : qPrintable(written.error()));
            QCOMPARE(*written, 3);
            QCOMPARE(countDecided(session.review(), ReviewDecision::Accepted), 3);
            // The ground truth now holds the suggested labels, marked as the VLM's.
            const AnnotationEditor *e = session.workspace()->openEditor(kStream);
            QVERIFY(e && e->isModified());
            const FrameLabels truth = *session.dataset().loadLabels(session.dataset().find(kStream));
            QCOMPARE(e->document().labels(), truth);
            QCOMPARE(e->undoStack()->count(), 1); // one step for the stream
            QVERIFY(std::any_of(e->document().segments.begin(), e->document().segments.end(),
                                [](const AnnotatedSegment &s) { return s.source == Provenance::Vlm; }));
            QVERIFY(!QFileInfo::exists(session.reviewPath())); // written with the annotation
            QVERIFY(session.saveAll().isEmpty());
            QVERIFY(QFileInfo::exists(session.reviewPath()));
        }
        WorkbenchSession again;
        QVERIFY(again.openDataset(m_data));
        again.loadPredictions(preds, nullptr);
        QVERIFY(again.loadSuggestions(QDir(m_data).filePath(QStringLiteral("suggestions.json"))));
        again.setReviewScope({kStream});
        QCOMPARE(countDecided(again.review(), ReviewDecision::Accepted), 3);
        QCOMPARE(again.planAcceptAll(AcceptRule::EditSafe).total, 0); // nothing pending any more
    }

    // When one stream's part cannot be written (its items left the queue), no stream changes.
    void acceptAllWritesAllStreamsOrNone()
    {
        WorkbenchSession session;
        QVERIFY(session.openDataset(m_data));
        const QString preds = QDir(m_data).filePath(QStringLiteral("preds"));
        QJsonArray streams;
        streams.append(writePrediction(session.dataset(), kStream, preds, 2));
        streams.append(writePrediction(session.dataset(), kOther, preds, 2));
        writeSuggestions(QDir(m_data).filePath(QStringLiteral("suggestions.json")), streams);
        QCOMPARE(session.loadPredictions(preds, nullptr), 2);
        QVERIFY(session.loadSuggestions(QDir(m_data).filePath(QStringLiteral("suggestions.json"))));
        session.setReviewScope({kStream, kOther});
        const auto plan = session.planAcceptAll(AcceptRule::EditSafe);
        QCOMPARE(plan.kept, 4);
        session.setReviewScope({kStream}); // kOther's items are gone now
        const Expected<int> written = session.applyAcceptAll(plan);
        QVERIFY(!written);
        QVERIFY2(written.error().contains(kOther), qPrintable(written.error()));
        QVERIFY(session.workspace()->modifiedStreams().isEmpty());
        QCOMPARE(countDecided(session.review(), ReviewDecision::Pending), int(session.review().items().size()));
        // Planned again on the queue as it is, it goes through.
        const Expected<int> again = session.applyAcceptAll(session.planAcceptAll(AcceptRule::EditSafe));
        QVERIFY(again);
        QCOMPARE(*again, 2);
    }

    // A decision is one undo step: undo takes it back, redo brings it again, and each time the
    // session says which item changed (so the view can select it).
    void undoTakesTheDecisionBack()
    {
        WorkbenchSession session;
        QVERIFY(session.openDataset(m_data));
        const QString preds = QDir(m_data).filePath(QStringLiteral("preds"));
        writeSuggestions(QDir(m_data).filePath(QStringLiteral("suggestions.json")), {writePrediction(session.dataset(), kStream, preds, 2)});
        session.loadPredictions(preds, nullptr);
        QVERIFY(session.loadSuggestions(QDir(m_data).filePath(QStringLiteral("suggestions.json"))));
        session.setReviewScope({kStream});
        int index = -1;
        for (int i = 0; i < int(session.review().items().size()); ++i)
            if (session.review().items()[std::size_t(i)].suggested >= 0)
                index = i;
        QVERIFY(index >= 0);
        const QString key = session.review().items()[std::size_t(index)].key();
        QSignalSpy changed(&session, &WorkbenchSession::decisionChanged);
        QVERIFY(session.accept(index));
        QCOMPARE(changed.count(), 1);
        QCOMPARE(changed.last().at(0).toString(), key);
        QCOMPARE(session.review().items()[std::size_t(session.review().indexOf(key))].decision, ReviewDecision::Accepted);
        QUndoStack *stack = session.workspace()->openEditor(kStream)->undoStack();
        QVERIFY(session.undoGroup()->stacks().contains(stack));
        session.undoGroup()->setActiveStack(stack);
        session.undoGroup()->undo();
        QCOMPARE(changed.count(), 2);
        QCOMPARE(changed.last().at(0).toString(), key);
        QCOMPARE(session.review().items()[std::size_t(session.review().indexOf(key))].decision, ReviewDecision::Pending);
        QVERIFY(!session.workspace()->openEditor(kStream)->isModified());
        session.undoGroup()->redo();
        QCOMPARE(session.review().items()[std::size_t(session.review().indexOf(key))].decision, ReviewDecision::Accepted);
        // Rejecting the accepted item is another step; relabel with a class that does not exist is refused.
        QVERIFY(session.reject(session.review().indexOf(key)));
        QCOMPARE(stack->count(), 2);
        QVERIFY(!session.relabel(session.review().indexOf(key), 99));
        QCOMPARE(stack->count(), 2);
    }

    void requestsOnItemsThatDoNotExistChangeNothing()
    {
        WorkbenchSession session;
        QVERIFY(session.openDataset(m_data));
        session.setReviewScope({kStream});
        const Expected<void> accepted = session.accept(5);
        QVERIFY(!accepted);
        QVERIFY2(accepted.error().contains(QStringLiteral("5")), qPrintable(accepted.error()));
        QVERIFY(!session.reject(-1));
        QVERIFY(!session.relabel(0, 1));
        QVERIFY(!session.confirmMistake(0));
        QVERIFY(session.workspace()->modifiedStreams().isEmpty());
    }

    // Results of the workbench's own inference are kept with the dataset: the next session on it
    // shows them again, probabilities and set sizes included.
    void keptPredictionsComeBackOnOpen()
    {
        StreamOverlay kept;
        {
            WorkbenchSession session;
            QVERIFY(session.openDataset(m_data));
            const int frames = int(session.dataset().loadLabels(session.dataset().find(kStream))->size());
            const int classes = session.dataset().vocabulary.size();
            kept.stream = kStream;
            kept.prediction.assign(std::size_t(frames), 3);
            FloatMatrix probs(classes, frames);
            ByteMatrix sets{classes, frames, std::vector<std::uint8_t>(std::size_t(classes) * std::size_t(frames), 0)};
            for (int t = 0; t < frames; ++t) {
                for (int c = 0; c < classes; ++c)
                    probs.set(c, t, c == 3 ? 0.58f : 0.02f);
                sets.data[std::size_t(3) * std::size_t(frames) + std::size_t(t)] = 1;
                sets.data[std::size_t(t % classes) * std::size_t(frames) + std::size_t(t)] = 1;
            }
            kept.setProbabilities(probs);
            kept.confidence.assign(std::size_t(frames), 0.58f);
            kept.sets = sets;
            kept.setSize.assign(std::size_t(frames), 0.0f);
            for (int t = 0; t < frames; ++t)
                kept.setSize[std::size_t(t)] = t % classes == 3 ? 1.0f : 2.0f;
            session.setOverlays({kept}, true);
            QVERIFY(session.overlay(kStream));
        }
        QVERIFY(QFileInfo::exists(WorkbenchSession::keptPredictionsFolder(m_data) + QStringLiteral("/") + kStream + QStringLiteral(".txt")));
        WorkbenchSession again;
        QVERIFY(again.openDataset(m_data));
        const StreamOverlay *o = again.overlay(kStream);
        QVERIFY(o);
        QCOMPARE(o->prediction, kept.prediction);
        QCOMPARE(o->setSize, kept.setSize);
        QVERIFY(o->sets && o->sets->data == kept.sets->data);
        QCOMPARE(o->classes, kept.classes);
        for (int t = 0; t < o->frameCount(); t += 97)
            for (int c = 0; c < o->classes; ++c)
                QVERIFY(std::abs(o->probability(c, t) - kept.probability(c, t)) < 1e-5f);
        QVERIFY(!again.overlay(kOther));
    }

    // A stream whose kept files cannot all be rewritten loses its old record: the temperature
    // another writer recorded must not pass for the files the workbench half replaced.
    void keptPredictionsThatFailHalfwayKeepNoOldRecord()
    {
        WorkbenchSession session;
        QVERIFY(session.openDataset(m_data));
        const QString folder = WorkbenchSession::keptPredictionsFolder(m_data);
        QVERIFY(recordPredictions(folder, {kStream, kOther}, QJsonObject{{QStringLiteral("temperature"), 2.0}}));
        // Its logits cannot be written: a folder stands where the file goes.
        QVERIFY(QDir().mkpath(QDir(folder).filePath(kStream + QStringLiteral(".logits.npy"))));
        const int frames = int(session.dataset().loadLabels(session.dataset().find(kStream))->size());
        StreamOverlay o;
        o.stream = kStream;
        o.prediction.assign(std::size_t(frames), 1);
        FloatMatrix probs(session.dataset().vocabulary.size(), frames);
        for (int t = 0; t < frames; ++t)
            for (int c = 0; c < probs.rows(); ++c)
                probs.set(c, t, 1.0f / float(probs.rows()));
        o.setProbabilities(probs);
        QStringList problems;
        connect(&session, &WorkbenchSession::problem, this, [&](const QString &p) { problems << p; });
        session.setOverlays({o}, true);
        QVERIFY(session.overlay(kStream)); // shown all the same
        QCOMPARE(problems.size(), 1);
        QVERIFY2(problems[0].contains(kStream), qPrintable(problems[0]));
        QVERIFY(predictionRecord(folder, kStream).isEmpty());
        QCOMPARE(predictionRecord(folder, kOther).value(QStringLiteral("temperature")).toDouble(), 2.0); // untouched
    }

    // Another dataset: the jobs started for this one are cancelled, its results would be dropped
    // (the generation moved on), and nothing of its overlays or review stays.
    void openingAnotherDatasetCancelsItsJobs()
    {
        WorkbenchSession session;
        QVERIFY(session.openDataset(m_data));
        const QString preds = QDir(m_data).filePath(QStringLiteral("preds"));
        writePrediction(session.dataset(), kStream, preds, 2);
        session.loadPredictions(preds, nullptr);
        session.setReviewScope({kStream});
        QVERIFY(!session.review().items().empty());
        auto gate = std::make_shared<QSemaphore>();
        auto *job = new ThreadJob(QStringLiteral("blocked"), [gate](const JobContext &context) {
            while (!context.cancelled())
                gate->tryAcquire(1, 5); // released by the cancel below
            return QString();
        });
        session.jobs()->enqueue(job);
        QTRY_COMPARE(job->state(), Job::State::Running);
        const quint64 generation = session.generation();
        const QString other = QDir(m_tmp.path()).filePath(QStringLiteral("other"));
        QVERIFY(test::copyTree(QStringLiteral(XTAS_SOURCE_DIR "/samples/toycar"), other));
        QVERIFY(session.openDataset(other));
        QVERIFY(session.generation() > generation);
        QVERIFY(session.overlays().isEmpty());
        QVERIFY(session.review().items().empty());
        QTRY_COMPARE(job->state(), Job::State::Cancelled);
    }

    void aBundleIsChosenAndCheckedForCalibration()
    {
        WorkbenchSession session;
        QVERIFY(session.openDataset(m_data));
        QVERIFY2(session.bundle().startsWith(QDir(m_data).filePath(QStringLiteral("models"))), qPrintable(session.bundle()));
        const Expected<void> bad = session.setBundle(m_data); // a dataset, not a bundle
        QVERIFY(!bad);
        QVERIFY(bad.error().contains(QStringLiteral("model.json")));
        QVERIFY(session.bundle().startsWith(QDir(m_data).filePath(QStringLiteral("models"))));
    }
};

QTEST_GUILESS_MAIN(TestSession)
#include "test_session.moc"
