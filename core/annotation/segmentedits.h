#pragma once
// The edits an annotator makes to a ground-truth track, as pure functions from one annotation
// document to the next. Each either returns a document whose segments still tile the stream
// (checkConsistency() is empty) or an error saying why the edit does not apply; the input is
// never modified, so an undo step is just the pair (before, after).

#include "common/expected.h"
#include "data/annotationdocument.h"

namespace xtas {

// Who made an edit and when; written into the provenance of every segment the edit touches.
struct EditStamp {
    Provenance source = Provenance::Human;
    QString author;
    QDateTime time; // UTC
};

// Sets the label of segment `index` (kUnlabelled clears it).
Expected<AnnotationDocument> relabelSegment(const AnnotationDocument &doc, int index, int label, const EditStamp &stamp);

// Moves the boundary between segments `boundary - 1` and `boundary` to `frame`; both must stay
// non-empty, i.e. frame in boundaryRange(doc, boundary).
Expected<AnnotationDocument> moveBoundary(const AnnotationDocument &doc, int boundary, int frame, const EditStamp &stamp);
// The frames the boundary may move to: [first, last], inclusive. {0, -1} for no such boundary.
std::pair<int, int> boundaryRange(const AnnotationDocument &doc, int boundary);

// Splits the segment containing `frame` into [start, frame) and [frame, end), both with its label.
Expected<AnnotationDocument> splitAt(const AnnotationDocument &doc, int frame, const EditStamp &stamp);

// Joins segment `index` with its next (or previous) neighbour; the result keeps segment
// `index`'s label.
Expected<AnnotationDocument> mergeSegment(const AnnotationDocument &doc, int index, bool withNext, const EditStamp &stamp);

// Removes segment `index`: the previous neighbour grows over it (the next one for the first
// segment). The only segment of a stream cannot be removed; it becomes unlabelled instead.
Expected<AnnotationDocument> deleteSegment(const AnnotationDocument &doc, int index, const EditStamp &stamp);

// Gives frames [start, end) the label `label` as one segment (splitting the segments it cuts,
// dropping those it covers); the new segment carries the stamp (e.g. provenance vlm).
Expected<AnnotationDocument> assignRange(const AnnotationDocument &doc, int start, int end, int label, const EditStamp &stamp);

} // namespace xtas
