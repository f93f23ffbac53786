#pragma once
// AnnotationDocument: the annotation of one stream as segments that tile [0, frames), each with
// a label (or unlabelled) and its provenance: who or what set it and when. Saved atomically as
// JSON (labels by name, so a reordered mapping cannot silently change them); exported to and
// imported from MS-TCN groundTruth .txt.

#include "common/expected.h"
#include "data/segments.h"
#include "data/vocabulary.h"

#include <QDateTime>
#include <QString>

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

inline constexpr int kAnnotationSchemaVersion = 1;

class AnnotationDocument {
public:
    QString stream;
    int frameCount = 0;
    std::vector<AnnotatedSegment> segments;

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

    QByteArray toJson(const Vocabulary &vocabulary) const;
    static Expected<AnnotationDocument> fromJson(const QByteArray &json, const QString &fileName,
                                                 const Vocabulary &vocabulary);
    Expected<void> save(const QString &path, const Vocabulary &vocabulary) const;
    static Expected<AnnotationDocument> load(const QString &path, const Vocabulary &vocabulary);

    // groundTruth .txt, one label per frame; refuses (naming the frames) while frames are unlabelled.
    Expected<void> exportGroundTruth(const QString &path, const Vocabulary &vocabulary) const;
    static Expected<AnnotationDocument> importGroundTruth(const QString &path, const QString &stream,
                                                          const Vocabulary &vocabulary, const QString &author);
};

} // namespace xtas
