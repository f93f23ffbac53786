// The ground-truth editing core: every edit keeps the tiling, undo/redo restore it exactly, the
// track model reports correct row changes, autosave recovery files round-trip, the playback clock
// counts frames exactly, and prediction folders load as overlays with clear errors.
#include "annotation/annotationeditor.h"
#include "annotation/playbackclock.h"
#include "annotation/recoverystore.h"
#include "review/reviewqueue.h"
#include "review/streamoverlay.h"
#include "common/random.h"
#include "data/labelfile.h"
#include "testutil.h"

#include <QAbstractItemModelTester>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>

using namespace xtas;

namespace {

AnnotationDocument threeSegments()
{
    FrameLabels labels(100, 1);
    std::fill(labels.begin() + 30, labels.begin() + 60, 2);
    std::fill(labels.begin() + 60, labels.end(), 3);
    return AnnotationDocument::fromLabels(QStringLiteral("s"), labels, Provenance::Import, QStringLiteral("gt"), QDateTime::currentDateTimeUtc());
}

Segments plain(const AnnotationEditor &e) { return e.document().plainSegments(); }

// The model's rows must say exactly what the document says.
void verifyModelMatches(const AnnotationEditor &e)
{
    const SegmentTrackModel *m = e.model();
    QCOMPARE(m->rowCount(), int(e.document().segments.size()));
    for (int r = 0; r < m->rowCount(); ++r) {
        const AnnotatedSegment &s = e.document().segments[std::size_t(r)];
        QCOMPARE(m->index(r, SegmentTrackModel::StartColumn).data().toInt(), s.start);
        QCOMPARE(m->index(r, SegmentTrackModel::EndColumn).data().toInt(), s.end);
        QCOMPARE(m->index(r, 0).data(SegmentTrackModel::LabelIdRole).toInt(), s.label);
    }
}

} // namespace

class TestAnnotationEditor : public QObject {
    Q_OBJECT
private:
    Vocabulary m_vocab = Vocabulary::toyCarAssembly();

private Q_SLOTS:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void eachEditDoesWhatItSays()
    {
        QTemporaryDir dir;
        AnnotationEditor e(m_vocab, threeSegments(), dir.filePath(QStringLiteral("a.json")));
        e.setAuthor(QStringLiteral("ann"));
        QVERIFY(e.relabel(1, 5).ok());
        QCOMPARE(plain(e), (Segments{{0, 30, 1}, {30, 60, 5}, {60, 100, 3}}));
        QCOMPARE(e.document().segments[1].source, Provenance::Human);
        QCOMPARE(e.document().segments[1].author, QStringLiteral("ann"));
        QCOMPARE(e.document().segments[0].source, Provenance::Import); // untouched segments keep theirs
        QVERIFY(e.moveBoundary(1, 40).ok());
        QCOMPARE(plain(e), (Segments{{0, 40, 1}, {40, 60, 5}, {60, 100, 3}}));
        QVERIFY(e.split(50).ok());
        QCOMPARE(plain(e), (Segments{{0, 40, 1}, {40, 50, 5}, {50, 60, 5}, {60, 100, 3}}));
        QVERIFY(e.merge(2, true).ok());
        QCOMPARE(plain(e), (Segments{{0, 40, 1}, {40, 50, 5}, {50, 100, 5}}));
        QVERIFY(e.merge(1, false).ok()); // keeps segment 1's label
        QCOMPARE(plain(e), (Segments{{0, 50, 5}, {50, 100, 5}}));
        QVERIFY(e.remove(0).ok()); // the first segment is absorbed by the next
        QCOMPARE(plain(e), (Segments{{0, 100, 5}}));
        QVERIFY(e.remove(0).ok()); // the only one becomes unlabelled
        QCOMPARE(plain(e), (Segments{{0, 100, kUnlabelled}}));
        QCOMPARE(e.undoStack()->count(), 7);
    }

    void invalidEditsChangeNothing()
    {
        AnnotationEditor e(m_vocab, threeSegments(), QString());
        const Segments before = plain(e);
        const auto fails = [&](Expected<void> r, const char *needle) {
            QVERIFY(!r.ok());
            QVERIFY2(r.error().contains(QLatin1String(needle)), qPrintable(r.error()));
            QCOMPARE(plain(e), before);
        };
        fails(e.moveBoundary(1, 0), "empty a segment");
        fails(e.moveBoundary(1, 60), "within 1-59");
        fails(e.moveBoundary(0, 10), "no boundary 0");
        fails(e.moveBoundary(3, 10), "no boundary 3");
        fails(e.split(30), "already a segment boundary");
        fails(e.split(100), "outside the stream");
        fails(e.merge(2, true), "no next neighbour");
        fails(e.merge(0, false), "no previous neighbour");
        fails(e.relabel(3, 1), "no segment 4");
        fails(e.remove(-1), "no segment 0");
        QCOMPARE(e.undoStack()->count(), 0);
        QVERIFY(e.relabel(0, 1).ok()); // the same label: not an undo step
        QVERIFY(e.moveBoundary(1, 30).ok());
        QCOMPARE(e.undoStack()->count(), 0);
        QVERIFY(!e.isModified());
    }

    // Random gestures on a long stream: the invariant after each, the model in step, and undo
    // all / redo all restore the first and the last document exactly.
    void randomEditsUndoAndRedoExactly()
    {
        Rng rng(7);
        FrameLabels labels(5000);
        for (std::size_t t = 0; t < labels.size(); ++t)
            labels[t] = int((t / 97) % 22);
        AnnotationDocument start = AnnotationDocument::fromLabels(QStringLiteral("long"), labels, Provenance::Import, QString(), QDateTime::currentDateTimeUtc());
        AnnotationEditor e(m_vocab, start, QString());
        QAbstractItemModelTester tester(e.model(), QAbstractItemModelTester::FailureReportingMode::QtTest);
        std::vector<AnnotationDocument> history{start};
        for (int step = 0; step < 400; ++step) {
            const int n = int(e.document().segments.size());
            const int index = int(rng.below(n));
            Expected<void> r;
            switch (rng.below(5)) {
            case 0: r = e.relabel(index, int(rng.below(23)) - 1); break;
            case 1: {
                const auto [first, last] = boundaryRange(e.document(), index);
                r = first <= last ? e.moveBoundary(index, first + int(rng.below(last - first + 1))) : e.moveBoundary(index, 0);
                break;
            }
            case 2: r = e.split(int(rng.below(5000))); break;
            case 3: r = e.merge(index, rng.below(2) == 0); break;
            default: r = e.remove(index); break;
            }
            QCOMPARE(e.document().checkConsistency(), QString());
            verifyModelMatches(e);
            if (e.undoStack()->count() > int(history.size()) - 1)
                history.push_back(e.document());
            QCOMPARE(e.undoStack()->count(), int(history.size()) - 1);
        }
        QVERIFY(history.size() > 250);
        for (int i = int(history.size()) - 2; i >= 0; --i) {
            e.undoStack()->undo();
            QCOMPARE(e.document().segments, history[std::size_t(i)].segments);
        }
        verifyModelMatches(e);
        while (e.undoStack()->canRedo())
            e.undoStack()->redo();
        QCOMPARE(e.document().segments, history.back().segments);
        verifyModelMatches(e);
    }

    void modelReportsMinimalRowChanges()
    {
        AnnotationEditor e(m_vocab, threeSegments(), QString());
        QSignalSpy inserted(e.model(), &QAbstractItemModel::rowsInserted);
        QSignalSpy removed(e.model(), &QAbstractItemModel::rowsRemoved);
        QSignalSpy changed(e.model(), &QAbstractItemModel::dataChanged);
        QVERIFY(e.split(45).ok());
        QCOMPARE(inserted.count(), 1);
        QCOMPARE(inserted.at(0).at(1).toInt(), 2); // row 1 changed in place, row 2 is new
        QCOMPARE(changed.count(), 1);
        QCOMPARE(changed.at(0).at(0).toModelIndex().row(), 1);
        e.undoStack()->undo();
        QCOMPARE(removed.count(), 1);
        QCOMPARE(removed.at(0).at(1).toInt(), 2);
        QCOMPARE(e.model()->headerData(SegmentTrackModel::LabelColumn, Qt::Horizontal).toString(), QStringLiteral("Label"));
        QCOMPARE(e.model()->index(0, SegmentTrackModel::LabelColumn).data().toString(), m_vocab.displayName(1));
    }

    void saveIsAtomicAndMarksClean()
    {
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("annotations/s.json"));
        AnnotationEditor e(m_vocab, threeSegments(), path);
        QSignalSpy modified(&e, &AnnotationEditor::modifiedChanged);
        QVERIFY(e.relabel(0, 4).ok());
        QVERIFY(e.isModified());
        QCOMPARE(modified.count(), 1);
        QVERIFY(e.save().ok());
        QVERIFY(!e.isModified());
        auto back = AnnotationDocument::load(path, m_vocab);
        QVERIFY2(back.ok(), qPrintable(back.error()));
        QCOMPARE(back->plainSegments(), plain(e));
        e.undoStack()->undo(); // back before the save: modified again
        QVERIFY(e.isModified());
        QCOMPARE(QDir(dir.filePath(QStringLiteral("annotations"))).entryList(QDir::Files), QStringList{QStringLiteral("s.json")});
    }

    void exportAndImportGroundTruth()
    {
        QTemporaryDir dir;
        AnnotationEditor e(m_vocab, threeSegments(), QString());
        const QString txt = dir.filePath(QStringLiteral("s.txt"));
        QVERIFY(e.exportGroundTruth(txt).ok());
        auto labels = readLabelFile(txt, m_vocab);
        QVERIFY(labels.ok());
        QCOMPARE(*labels, threeSegments().labels());
        QVERIFY(e.relabel(2, kUnlabelled).ok());
        const Expected<void> refused = e.exportGroundTruth(dir.filePath(QStringLiteral("partial.txt")));
        QVERIFY(!refused.ok());
        QVERIFY2(refused.error().contains(QStringLiteral("unlabelled")), qPrintable(refused.error()));
        QVERIFY(!QFileInfo::exists(dir.filePath(QStringLiteral("partial.txt"))));
        // A mistake confirmed in review is not part of a label file: the import keeps it.
        AnnotationDocument withMistake = e.document();
        const AnnotatedMistake confirmed{QStringLiteral("skipped_step"), QStringLiteral("attach_wheel"), 10, 20, QString(), QStringLiteral("rev"), QDateTime()};
        withMistake.mistakes.push_back(confirmed);
        QVERIFY(e.pushStep(withMistake, QStringLiteral("Confirm"), {}).ok());
        QVERIFY(e.importGroundTruth(txt).ok()); // one undo step restores the file's labels
        QCOMPARE(e.document().labels(), threeSegments().labels());
        QCOMPARE(e.document().segments[0].source, Provenance::Import);
        QCOMPARE(e.document().mistakes, std::vector<AnnotatedMistake>{confirmed});
        e.undoStack()->undo();
        QCOMPARE(e.document().segments[2].label, kUnlabelled);
        QCOMPARE(e.document().mistakes.size(), std::size_t(1));
        FrameLabels shorter(99, 1);
        QVERIFY(writeLabelFile(dir.filePath(QStringLiteral("short.txt")), shorter, m_vocab).ok());
        const Expected<void> wrong = e.importGroundTruth(dir.filePath(QStringLiteral("short.txt")));
        QVERIFY(!wrong.ok());
        QVERIFY2(wrong.error().contains(QStringLiteral("99 frames")), qPrintable(wrong.error()));
    }

    void assignRangeOverwritesFramesAsOneSegment()
    {
        AnnotationEditor e(m_vocab, threeSegments(), QString());
        QVERIFY(e.assign(20, 70, 9, Provenance::Vlm, QStringLiteral("Accept")).ok());
        QCOMPARE(plain(e), (Segments{{0, 20, 1}, {20, 70, 9}, {70, 100, 3}}));
        QCOMPARE(e.document().segments[1].source, Provenance::Vlm);
        QCOMPARE(e.document().segments[0].source, Provenance::Import);
        QVERIFY(e.assign(40, 50, 4, Provenance::Vlm, QStringLiteral("inside")).ok()); // inside one segment: split in three
        QCOMPARE(plain(e), (Segments{{0, 20, 1}, {20, 40, 9}, {40, 50, 4}, {50, 70, 9}, {70, 100, 3}}));
        QVERIFY(e.assign(0, 100, 2, Provenance::Human, QStringLiteral("all")).ok());
        QCOMPARE(plain(e), (Segments{{0, 100, 2}}));
        QVERIFY(!e.assign(90, 101, 2, Provenance::Vlm, QStringLiteral("past the end")).ok());
        QVERIFY(!e.assign(10, 10, 2, Provenance::Vlm, QStringLiteral("empty")).ok());
        for (int i = 0; i < 3; ++i)
            e.undoStack()->undo();
        QCOMPARE(plain(e), threeSegments().plainSegments());
    }

    // Done and approved are undo steps saved with the document; an edit of the labels after them
    // puts the document back in progress in its own step, so undoing the edit brings them back.
    void markingDoneAndApprovedIsAnUndoStep()
    {
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("annotations/s.json"));
        AnnotationEditor e(m_vocab, threeSegments(), path);
        e.setAuthor(QStringLiteral("ann"));
        QCOMPARE(e.document().state, AnnotationState::InProgress);
        QVERIFY(e.setState(AnnotationState::Done).ok());
        QCOMPARE(e.document().state, AnnotationState::Done);
        QCOMPARE(e.document().stateAuthor, QStringLiteral("ann"));
        QVERIFY(qAbs(e.document().stateTime.secsTo(QDateTime::currentDateTimeUtc())) < 60);
        QCOMPARE(e.document().stateTime.timeSpec(), Qt::UTC);
        QCOMPARE(e.undoStack()->count(), 1);
        QVERIFY(e.isModified());
        QVERIFY(e.setState(AnnotationState::Done).ok()); // so already: no second step
        QCOMPARE(e.undoStack()->count(), 1);
        QVERIFY(e.setState(AnnotationState::Approved, QStringLiteral("rev")).ok());
        QCOMPARE(e.document().stateAuthor, QStringLiteral("rev"));
        QCOMPARE(plain(e), threeSegments().plainSegments()); // the labels are untouched
        QVERIFY(e.save().ok());
        auto saved = AnnotationDocument::load(path, m_vocab);
        QVERIFY2(saved.ok(), qPrintable(saved.error()));
        QCOMPARE(saved->state, AnnotationState::Approved);
        QCOMPARE(saved->stateAuthor, QStringLiteral("rev"));
        e.undoStack()->undo();
        QCOMPARE(e.document().state, AnnotationState::Done);
        QCOMPARE(e.document().stateAuthor, QStringLiteral("ann"));
        e.undoStack()->undo();
        QCOMPARE(e.document().state, AnnotationState::InProgress);
        e.undoStack()->redo();
        e.undoStack()->redo();
        QCOMPARE(e.document().state, AnnotationState::Approved);
        QVERIFY(!e.isModified()); // back where it was saved
    }

    void editingAnApprovedAnnotationPutsItBackInProgress()
    {
        AnnotationEditor e(m_vocab, threeSegments(), QString());
        QVERIFY(e.setState(AnnotationState::Approved, QStringLiteral("rev")).ok());
        const int steps = e.undoStack()->count();
        QVERIFY(e.relabel(1, 5).ok());
        QCOMPARE(e.undoStack()->count(), steps + 1); // one step: the edit and the lost approval
        QCOMPARE(e.document().state, AnnotationState::InProgress);
        QVERIFY(e.document().stateAuthor.isEmpty());
        QVERIFY(!e.document().stateTime.isValid());
        e.undoStack()->undo();
        QCOMPARE(e.document().state, AnnotationState::Approved);
        QCOMPARE(e.document().stateAuthor, QStringLiteral("rev"));
        QCOMPARE(e.document().segments[1].label, 2);
        e.undoStack()->redo();
        QCOMPARE(e.document().state, AnnotationState::InProgress);
        e.undoStack()->undo();
        // Every kind of edit does so; a gesture that changes nothing keeps it.
        const std::function<Expected<void>()> edits[] = {
            [&] { return e.moveBoundary(1, 40); }, [&] { return e.split(50); }, [&] { return e.merge(0, true); },
            [&] { return e.remove(1); }, [&] { return e.assign(10, 20, 4, Provenance::Vlm, QStringLiteral("accept")); }};
        for (const auto &edit : edits) {
            QVERIFY(edit().ok());
            QCOMPARE(e.document().state, AnnotationState::InProgress);
            e.undoStack()->undo();
            QCOMPARE(e.document().state, AnnotationState::Approved);
        }
        QVERIFY(e.relabel(1, 2).ok()); // its own label: nothing changes
        QCOMPARE(e.document().state, AnnotationState::Approved);
        // A confirmed mistake is a change of what was approved; a step that changes nothing is not.
        AnnotationDocument withMistake = e.document();
        withMistake.mistakes.push_back({QStringLiteral("skipped_step"), QString(), 10, 20, QString(), QStringLiteral("rev"), QDateTime()});
        QVERIFY(e.pushStep(withMistake, QStringLiteral("Confirm"), {}).ok());
        QCOMPARE(e.document().state, AnnotationState::InProgress);
        e.undoStack()->undo();
        QVERIFY(e.pushStep(std::nullopt, QStringLiteral("Reject"), {}).ok());
        QCOMPARE(e.document().state, AnnotationState::Approved);
        // An import says nothing of the state: the same labels keep it, others put it in progress.
        AnnotationDocument same = e.document();
        same.state = AnnotationState::InProgress;
        same.stateAuthor.clear();
        same.stateTime = QDateTime();
        QVERIFY(e.replace(same, QStringLiteral("Import same")).ok());
        QCOMPARE(e.document().state, AnnotationState::Approved);
        FrameLabels other = threeSegments().labels();
        other[0] = 4;
        QVERIFY(e.replace(AnnotationDocument::fromLabels(QStringLiteral("s"), other, Provenance::Import, {}, QDateTime()), QStringLiteral("Import")).ok());
        QCOMPARE(e.document().state, AnnotationState::InProgress);
        e.undoStack()->undo();
        // A recovered autosave brings its own state, even with the same labels.
        AnnotationDocument recovered = e.document();
        recovered.state = AnnotationState::Done;
        recovered.stateAuthor = QStringLiteral("ann");
        QVERIFY(e.replace(recovered, QStringLiteral("Recover")).ok());
        QCOMPARE(e.document().state, AnnotationState::Done);
        QCOMPARE(e.document().stateAuthor, QStringLiteral("ann"));
    }

    void reviewQueueSortsByUncertaintyAndKeepsDecisions()
    {
        const int C = m_vocab.size();
        StreamOverlay o;
        o.stream = QStringLiteral("s");
        o.prediction.assign(100, 1);
        std::fill(o.prediction.begin() + 40, o.prediction.begin() + 50, 2); // a short segment
        std::fill(o.prediction.begin() + 50, o.prediction.end(), 3);
        o.confidence.assign(100, 0.9f);
        std::fill(o.confidence.begin() + 50, o.confidence.end(), 0.3f);
        ByteMatrix sets{C, 100, std::vector<std::uint8_t>(std::size_t(C) * 100, 0)};
        for (int t = 0; t < 100; ++t) {
            sets.data[std::size_t(o.prediction[std::size_t(t)]) * 100 + std::size_t(t)] = 1;
            if (t >= 40 && t < 50) // the short one has the larger sets
                sets.data[std::size_t(7) * 100 + std::size_t(t)] = sets.data[std::size_t(8) * 100 + std::size_t(t)] = 1;
        }
        o.sets = sets;
        o.setSize.assign(100, 1.0f);
        std::fill(o.setSize.begin() + 40, o.setSize.begin() + 50, 3.0f);
        o.flags = flagSegments(o.prediction, o.confidence);
        o.suggestions.push_back({{50, 100, 3}, 5, true, QStringLiteral("attach_wheel")});
        QHash<QString, StreamOverlay> overlays{{QStringLiteral("s"), o}};
        ReviewQueue q = ReviewQueue::build(overlays, {QStringLiteral("s"), QStringLiteral("absent")});
        QCOMPARE(int(q.items().size()), 2);
        QCOMPARE(q.items()[0].segment, (Segment{40, 50, 2})); // set size 3 first
        QCOMPARE(q.items()[0].meanSetSize, 3.0);
        QCOMPARE(int(q.items()[0].setMembers.size()), 3);
        QCOMPARE(q.items()[1].segment, (Segment{50, 100, 3}));
        QCOMPARE(q.items()[1].suggested, 5);
        QCOMPARE(q.items()[1].answer, QStringLiteral("attach_wheel"));
        QVERIFY(q.items()[1].lowConfidence);
        QCOMPARE(q.pendingCount(), 2);
        q.items()[1].decision = ReviewDecision::Accepted;
        q.items()[1].finalLabel = 5;
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("annotations/review.json"));
        QVERIFY(q.saveDecisions(path, m_vocab).ok());
        ReviewQueue again = ReviewQueue::build(overlays, {QStringLiteral("s")});
        QVERIFY(again.loadDecisions(path, m_vocab).ok());
        QCOMPARE(again.pendingCount(), 1);
        QCOMPARE(again.items()[1].decision, ReviewDecision::Accepted);
        QCOMPARE(again.items()[1].finalLabel, 5);
        // A queue over other streams keeps these decisions when it saves.
        ReviewQueue other = ReviewQueue::build(overlays, {});
        QVERIFY(other.loadDecisions(path, m_vocab).ok());
        QVERIFY(other.saveDecisions(path, m_vocab).ok());
        ReviewQueue third = ReviewQueue::build(overlays, {QStringLiteral("s")});
        QVERIFY(third.loadDecisions(path, m_vocab).ok());
        QCOMPARE(third.pendingCount(), 1);
        xtas::test::writeFile(path, "{\"schema\": \"nope\"}");
        const Expected<void> bad = third.loadDecisions(path, m_vocab);
        QVERIFY(!bad.ok() && bad.error().contains(QStringLiteral("review.json")));
    }

    void recoveryFilesRoundTrip()
    {
        QTemporaryDir dir;
        RecoveryStore store(dir.filePath(QStringLiteral("recovery")));
        const QString dataset = dir.filePath(QStringLiteral("my dataset"));
        auto none = store.read(dataset, QStringLiteral("s"), m_vocab);
        QVERIFY(none.ok() && !none->has_value());
        AnnotationDocument doc = threeSegments();
        doc.segments[1].label = 7;
        QVERIFY(store.write(dataset, doc, m_vocab).ok());
        QVERIFY(store.pathFor(dataset, QStringLiteral("s")).contains(QStringLiteral("my dataset-")));
        QVERIFY(store.pathFor(dataset, QStringLiteral("s")) != store.pathFor(dir.filePath(QStringLiteral("other")), QStringLiteral("s")));
        auto back = store.read(dataset, QStringLiteral("s"), m_vocab);
        QVERIFY2(back.ok(), qPrintable(back.error()));
        QVERIFY(back->has_value());
        QCOMPARE((*back)->document.plainSegments(), doc.plainSegments());
        QVERIFY(qAbs((*back)->written.secsTo(QDateTime::currentDateTimeUtc())) < 60);
        xtas::test::writeFile(store.pathFor(dataset, QStringLiteral("bad")), "{\"schema\": \"something else\"}");
        auto bad = store.read(dataset, QStringLiteral("bad"), m_vocab);
        QVERIFY(!bad.ok());
        QVERIFY2(bad.error().contains(QStringLiteral("not an XTAS recovery file")), qPrintable(bad.error()));
        store.remove(dataset, QStringLiteral("s"));
        QVERIFY(!QFileInfo::exists(store.pathFor(dataset, QStringLiteral("s"))));
        QVERIFY(RecoveryStore().dir().contains(QStringLiteral("recovery")));
    }

    void playbackClockCountsExactFrames()
    {
        PlaybackClock clock;
        clock.setFps({30000, 1001});
        clock.start(100, 1000);
        QCOMPARE(clock.frameAt(1000), qint64(100));
        QCOMPARE(clock.frameAt(1000 + 1001), qint64(130)); // 1.001 s at 29.97 fps: exactly 30 frames
        QCOMPARE(clock.frameAt(1000 + 1000), qint64(129));
        clock.setSpeedQuarters(1, 100, 0); // 0.25x
        QCOMPARE(clock.frameAt(4004), qint64(130));
        clock.setSpeedQuarters(16, 100, 0); // 4x
        QCOMPARE(clock.frameAt(1001), qint64(220));
        clock.setFps({15, 1});
        clock.setSpeedQuarters(4, 10, 0);
        clock.setLoop(10, 20);
        QCOMPARE(clock.frameAt(600), qint64(19));
        QCOMPARE(clock.frameAt(667), qint64(10)); // frame 20 wraps to the loop start
        QCOMPARE(clock.frameAt(2000), qint64(10));
        QCOMPARE(PlaybackClock::fasterQuarters(4), 8);
        QCOMPARE(PlaybackClock::fasterQuarters(16), 16);
        QCOMPARE(PlaybackClock::slowerQuarters(4), 2);
        QCOMPARE(PlaybackClock::slowerQuarters(1), 1);
        QCOMPARE(formatFrameTime(30, {15, 1}), QStringLiteral("00:02.000"));
        QCOMPARE(formatFrameTime(30000, {30000, 1001}), QStringLiteral("16:41.000"));
        QCOMPARE(formatFrameTime(15 * 3725, {15, 1}), QStringLiteral("1:02:05.000"));
        QCOMPARE(formatFrameTime(-3, {15, 1}), QStringLiteral("-00:00.200")); // not "00:00.-200"
        QCOMPARE(formatFrameTime(-15 * 61, {15, 1}), QStringLiteral("-01:01.000"));
    }

    void predictionFolderLoadsAsOverlay()
    {
        QTemporaryDir dir;
        const int T = 50, C = m_vocab.size();
        FloatMatrix logits(C, T, 0.0f);
        for (int t = 0; t < T; ++t)
            logits.mutableData()[std::size_t(t < 20 ? 3 : 5) * T + std::size_t(t)] = t < 20 ? 6.0f : 0.5f;
        QVERIFY(writeNpy(dir.filePath(QStringLiteral("s.logits.npy")), logits).ok());
        ByteMatrix sets{C, T, std::vector<std::uint8_t>(std::size_t(C * T), 0)};
        for (int t = 0; t < T; ++t) {
            sets.data[std::size_t(t < 20 ? 3 : 5) * T + std::size_t(t)] = 1;
            if (t >= 20)
                sets.data[std::size_t(1) * T + std::size_t(t)] = 1;
        }
        QVERIFY(writeNpy(dir.filePath(QStringLiteral("s.sets.npy")), sets).ok());
        auto o = loadStreamOverlay(dir.path(), QStringLiteral("s"), m_vocab, T);
        QVERIFY2(o.ok(), qPrintable(o.error()));
        QVERIFY(o->has_value());
        const StreamOverlay &ov = **o;
        QCOMPARE(ov.prediction[0], 3);
        QCOMPARE(ov.prediction[30], 5);
        QCOMPARE(ov.setSize[0], 1.0f);
        QCOMPARE(ov.setSize[30], 2.0f);
        QCOMPARE(ov.setMembers(30), (std::vector<int>{5, 1})); // most probable first
        QVERIFY(ov.confidence[0] > 0.9f && ov.confidence[30] < 0.2f);
        QCOMPARE(int(ov.flags.size()), 2); // both segments shorter than 30 frames
        QVERIFY(ov.flags[1].lowConfidence);
        auto absent = loadStreamOverlay(dir.path(), QStringLiteral("other"), m_vocab, T);
        QVERIFY(absent.ok() && !absent->has_value());
        auto wrong = loadStreamOverlay(dir.path(), QStringLiteral("s"), m_vocab, T + 1);
        QVERIFY(!wrong.ok());
        QVERIFY2(wrong.error().contains(QStringLiteral("s.logits.npy")) && wrong.error().contains(QStringLiteral("51")), qPrintable(wrong.error()));
        xtas::test::writeFile(dir.filePath(QStringLiteral("s.setsize.npy")), "\x93NUMPY garbage");
        auto broken = loadStreamOverlay(dir.path(), QStringLiteral("s"), m_vocab, T);
        QVERIFY(!broken.ok());
        QVERIFY2(broken.error().contains(QStringLiteral("s.setsize.npy")), qPrintable(broken.error()));
    }

    void vlmSuggestionsLoad()
    {
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("suggestions.json"));
        xtas::test::writeFile(path, R"json({"streams": [{"stream": "s", "suggestions": [
            {"start": 10, "end": 20, "current": "idle", "suggested": "pick_wheel", "accepted": true, "answer": "pick_wheel"},
            {"start": 20, "end": 25, "current": "idle", "suggested": null, "accepted": false, "answer": "(no answer)"}]}]})json");
        auto s = loadVlmSuggestions(path, m_vocab);
        QVERIFY2(s.ok(), qPrintable(s.error()));
        QCOMPARE(int(s->value(QStringLiteral("s")).size()), 2);
        QCOMPARE(s->value(QStringLiteral("s"))[0].suggested, m_vocab.id(QStringLiteral("pick_wheel")));
        QVERIFY(s->value(QStringLiteral("s"))[0].accepted);
        QCOMPARE(s->value(QStringLiteral("s"))[1].suggested, -1);
        xtas::test::writeFile(path, R"json({"streams": [{"stream": "s", "suggestions": [{"start": 1, "end": 2, "current": "flying"}]}]})json");
        auto bad = loadVlmSuggestions(path, m_vocab);
        QVERIFY(!bad.ok());
        QVERIFY2(bad.error().contains(QStringLiteral("streams[0].suggestions[0]")) && bad.error().contains(QStringLiteral("flying")), qPrintable(bad.error()));
    }
};

QTEST_GUILESS_MAIN(TestAnnotationEditor)
#include "test_annotationeditor.moc"
