#pragma once
// LabelTrack: labelled frame spans as exchange formats hold them (ELAN tiers, CSV rows, Label
// Studio ranges) before they become an annotation: spans may leave gaps, and their labels are
// plain strings. Frames and milliseconds convert through the stream's exact fps so an exported
// boundary imports as the same frame (docs/interchange.md).

#include "common/expected.h"
#include "data/annotationdocument.h"
#include "data/dataset.h"

#include <QString>

#include <vector>

namespace xtas {

struct TrackSpan {
    int start = 0; // frames, end exclusive
    int end = 0;
    QString label;
    QString where; // where the span came from, for messages ("line 4", "annotation a12")
};

struct LabelTrack {
    QString name;
    std::vector<TrackSpan> spans; // in time order
};

// round(frame x 1000 / fps) and round(ms x fps / 1000), in integer arithmetic (halves round up).
// For any fps up to 1000 the pair round-trips every frame exactly.
qint64 frameToMs(qint64 frame, const Rational &fps);
qint64 msToFrame(qint64 ms, const Rational &fps);

// One span per maximal run of labelled frames (unlabelled frames leave a gap).
LabelTrack trackFromLabels(const QString &name, const FrameLabels &labels, const Vocabulary &vocabulary);

// What turning a track into an annotation changed, so the user is told.
struct TrackImportReport {
    int spans = 0;
    int emptySkipped = 0;   // spans of 0 frames (e.g. shorter than a frame in an ELAN file)
    int clippedAtEnd = 0;   // spans reaching past the stream's last frame, cut there
    int gaps = 0;           // uncovered stretches, filled with the gap label
    int gapFrames = 0;
    QString toText(const QString &gapLabel) const; // one line
};

struct TrackImportOptions {
    int gapLabel = kUnlabelled; // a class id, or kUnlabelled (the default: nothing is invented)
    QString author;
    QDateTime time;             // UTC
};

// The annotation document of `stream` (`frames` long) whose segments are the track's spans, with
// provenance `import`. Errors name `fileName` and the span: a label not in the vocabulary (all of
// them, once each), a span starting at or after the stream's end, spans that overlap.
Expected<AnnotationDocument> documentFromTrack(const LabelTrack &track, const QString &fileName, const QString &stream, int frames,
                                               const Vocabulary &vocabulary, const TrackImportOptions &options,
                                               TrackImportReport *report);

} // namespace xtas
