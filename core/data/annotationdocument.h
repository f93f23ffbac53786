#pragma once
// AnnotationDocument: the annotation of one stream as segments that tile [0, frames), each with
// a label (or unlabelled) and its provenance: who or what set it and when, the mistakes a
// reviewer confirmed in it, and its review state (in progress, done, approved). Saved atomically as
// JSON (labels by name, so a reordered mapping cannot silently change them); exported to and
// imported from MS-TCN groundTruth .txt.

#include "common/expected.h"
#include "data/segments.h"
#include "data/vocabulary.h"

#include <QDateTime>
#include <QString>

#include <optional>
#include <vector>

namespace xtas {

enum class Provenance { Human, Model, Vlm, Import };
QString provenanceName(Provenance p);
bool parseProvenance(const QString &text, Provenance *out);

struct AnnotatedSegment {
    int start = 0;
    int end = 0;
    int label = kUnlabelled;
    Provenance source = Provenance::Human;
    QString author;
    QDateTime time; // UTC
    Segment segment() const { return {start, end, label}; }
    bool operator==(const AnnotatedSegment &o) const;
};

// A mistake a reviewer confirmed in this stream (the truth `xtas mistakes` is scored against):
// its type, the step concerned, its span [start, end) in stream frames, and who confirmed it.
struct AnnotatedMistake {
    QString type;
    QString step;
    int start = 0;
    int end = 0;
    QString reason;
    QString author;
    QDateTime time; // UTC
    bool operator==(const AnnotatedMistake &o) const
    {
        return type == o.type && step == o.step && start == o.start && end == o.end && reason == o.reason && author == o.author && time == o.time;
    }
};

// How far the review of a stream's annotation has come: an annotator marks it done, a reviewer
// approves it. Saved as "state" ("in progress", "done", "approved"; absent means in progress, so
// files written before it existed read as in progress).
enum class AnnotationState { InProgress, Done, Approved };
QString annotationStateName(AnnotationState s);
bool parseAnnotationState(const QString &text, AnnotationState *out);

inline constexpr int kAnnotationSchemaVersion = 1;

class AnnotationDocument {
public:
    QString stream;
    int frameCount = 0;
    std::vector<AnnotatedSegment> segments;
    std::vector<AnnotatedMistake> mistakes; // confirmed in review; saved as "mistakes" (absent when none)
    AnnotationState state = AnnotationState::InProgress;
    QString stateAuthor; // who set `state` ("state_author"; empty when nobody did)
    QDateTime stateTime; // when, UTC ("state_time")

    // One segment per maximal run of `labels`, all with the same provenance.
    static AnnotationDocument fromLabels(const QString &stream, const FrameLabels &labels, Provenance source,
                                         const QString &author, const QDateTime &time);
    // A single unlabelled segment over the whole stream.
    static AnnotationDocument empty(const QString &stream, int frameCount);

    FrameLabels labels() const;
    Segments plainSegments() const;
    int unlabelledFrames() const;
    // Empty when the segments tile [0, frameCount) without gaps or overlaps.
    QString checkConsistency() const;
    // The same frames and segments; with the confirmed mistakes too; the same review state (who, when).
    bool sameLabels(const AnnotationDocument &o) const { return frameCount == o.frameCount && segments == o.segments; }
    bool sameContent(const AnnotationDocument &o) const { return sameLabels(o) && mistakes == o.mistakes; }
    bool sameState(const AnnotationDocument &o) const { return state == o.state && stateAuthor == o.stateAuthor && stateTime == o.stateTime; }

    QByteArray toJson(const Vocabulary &vocabulary) const;
    static Expected<AnnotationDocument> fromJson(const QByteArray &json, const QString &fileName,
                                                 const Vocabulary &vocabulary);
    Expected<void> save(const QString &path, const Vocabulary &vocabulary) const;
    static Expected<AnnotationDocument> load(const QString &path, const Vocabulary &vocabulary);
    // Only the review state of annotations/<stream>.json, without reading its segments (the
    // dataset browser's status); nullopt when the file cannot be read or is not an annotation
    // document with a known state.
    static std::optional<AnnotationState> readState(const QString &path);

    // groundTruth .txt, one label per frame; refuses (naming the frames) while frames are unlabelled.
    Expected<void> exportGroundTruth(const QString &path, const Vocabulary &vocabulary) const;
    static Expected<AnnotationDocument> importGroundTruth(const QString &path, const QString &stream,
                                                          const Vocabulary &vocabulary, const QString &author);
};

} // namespace xtas
