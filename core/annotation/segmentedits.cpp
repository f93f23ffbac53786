#include "annotation/segmentedits.h"

namespace xtas {

namespace {

void stampSegment(AnnotatedSegment &s, const EditStamp &stamp)
{
    s.source = stamp.source;
    s.author = stamp.author;
    s.time = stamp.time;
}

Expected<void> checkIndex(const AnnotationDocument &doc, int index)
{
    if (index < 0 || index >= int(doc.segments.size()))
        return makeError(QStringLiteral("%1: there is no segment %2 (the track has %3)").arg(doc.stream).arg(index + 1).arg(doc.segments.size()));
    return {};
}

// Every edit ends here: a broken tiling is a bug in the edit, never something to save.
Expected<AnnotationDocument> checked(AnnotationDocument doc)
{
    if (const QString bad = doc.checkConsistency(); !bad.isEmpty())
        return makeError(QStringLiteral("%1: internal error, the edit broke the track: %2").arg(doc.stream, bad));
    return doc;
}

} // namespace

Expected<AnnotationDocument> relabelSegment(const AnnotationDocument &doc, int index, int label, const EditStamp &stamp)
{
    if (auto ok = checkIndex(doc, index); !ok)
        return makeError(ok.error());
    if (doc.segments[std::size_t(index)].label == label)
        return doc; // nothing to change, not even the provenance
    AnnotationDocument out = doc;
    AnnotatedSegment &s = out.segments[std::size_t(index)];
    s.label = label;
    stampSegment(s, stamp);
    return checked(std::move(out));
}

std::pair<int, int> boundaryRange(const AnnotationDocument &doc, int boundary)
{
    if (boundary <= 0 || boundary >= int(doc.segments.size()))
        return {0, -1};
    return {doc.segments[std::size_t(boundary - 1)].start + 1, doc.segments[std::size_t(boundary)].end - 1};
}

Expected<AnnotationDocument> moveBoundary(const AnnotationDocument &doc, int boundary, int frame, const EditStamp &stamp)
{
    const auto [first, last] = boundaryRange(doc, boundary);
    if (first > last)
        return makeError(QStringLiteral("%1: there is no boundary %2 to move").arg(doc.stream).arg(boundary));
    if (frame < first || frame > last)
        return makeError(QStringLiteral("%1: a boundary at frame %2 would empty a segment (it may move within %3-%4)")
                             .arg(doc.stream).arg(frame).arg(first).arg(last));
    AnnotationDocument out = doc;
    AnnotatedSegment &left = out.segments[std::size_t(boundary - 1)];
    AnnotatedSegment &right = out.segments[std::size_t(boundary)];
    if (frame == right.start)
        return out; // nothing moved
    left.end = frame;
    right.start = frame;
    stampSegment(left, stamp);
    stampSegment(right, stamp);
    return checked(std::move(out));
}

Expected<AnnotationDocument> splitAt(const AnnotationDocument &doc, int frame, const EditStamp &stamp)
{
    const int index = segmentAt(doc.plainSegments(), frame);
    if (index < 0)
        return makeError(QStringLiteral("%1: frame %2 is outside the stream (0-%3)").arg(doc.stream).arg(frame).arg(doc.frameCount - 1));
    const AnnotatedSegment &s = doc.segments[std::size_t(index)];
    if (frame == s.start)
        return makeError(QStringLiteral("%1: frame %2 is already a segment boundary").arg(doc.stream).arg(frame));
    AnnotationDocument out = doc;
    AnnotatedSegment left = s;
    AnnotatedSegment right = s;
    left.end = frame;
    right.start = frame;
    stampSegment(left, stamp);
    stampSegment(right, stamp);
    out.segments[std::size_t(index)] = left;
    out.segments.insert(out.segments.begin() + index + 1, right);
    return checked(std::move(out));
}

Expected<AnnotationDocument> mergeSegment(const AnnotationDocument &doc, int index, bool withNext, const EditStamp &stamp)
{
    if (auto ok = checkIndex(doc, index); !ok)
        return makeError(ok.error());
    const int other = withNext ? index + 1 : index - 1;
    if (other < 0 || other >= int(doc.segments.size()))
        return makeError(QStringLiteral("%1: segment %2 has no %3 neighbour to merge with")
                             .arg(doc.stream).arg(index + 1).arg(withNext ? QStringLiteral("next") : QStringLiteral("previous")));
    AnnotationDocument out = doc;
    AnnotatedSegment merged = doc.segments[std::size_t(index)];
    merged.start = std::min(merged.start, doc.segments[std::size_t(other)].start);
    merged.end = std::max(merged.end, doc.segments[std::size_t(other)].end);
    stampSegment(merged, stamp);
    const int first = std::min(index, other);
    out.segments[std::size_t(first)] = merged;
    out.segments.erase(out.segments.begin() + first + 1);
    return checked(std::move(out));
}

Expected<AnnotationDocument> deleteSegment(const AnnotationDocument &doc, int index, const EditStamp &stamp)
{
    if (auto ok = checkIndex(doc, index); !ok)
        return makeError(ok.error());
    if (doc.segments.size() == 1)
        return relabelSegment(doc, 0, kUnlabelled, stamp);
    const int absorber = index > 0 ? index - 1 : 1;
    AnnotationDocument out = doc;
    AnnotatedSegment grown = doc.segments[std::size_t(absorber)];
    grown.start = std::min(grown.start, doc.segments[std::size_t(index)].start);
    grown.end = std::max(grown.end, doc.segments[std::size_t(index)].end);
    stampSegment(grown, stamp);
    out.segments[std::size_t(absorber)] = grown;
    out.segments.erase(out.segments.begin() + index);
    return checked(std::move(out));
}

Expected<AnnotationDocument> assignRange(const AnnotationDocument &doc, int start, int end, int label, const EditStamp &stamp)
{
    if (start < 0 || end > doc.frameCount || start >= end)
        return makeError(QStringLiteral("%1: frames %2-%3 are not a range inside the stream (0-%4)").arg(doc.stream).arg(start).arg(end - 1).arg(doc.frameCount - 1));
    AnnotationDocument out = doc;
    out.segments.clear();
    AnnotatedSegment inserted{start, end, label, stamp.source, stamp.author, stamp.time};
    bool placed = false;
    for (const AnnotatedSegment &s : doc.segments) {
        if (s.end <= start || s.start >= end) { // untouched
            if (s.start >= end && !placed) {
                out.segments.push_back(inserted);
                placed = true;
            }
            out.segments.push_back(s);
            continue;
        }
        if (s.start < start) { // the part before the range keeps its label
            AnnotatedSegment left = s;
            left.end = start;
            out.segments.push_back(left);
        }
        if (!placed) {
            out.segments.push_back(inserted);
            placed = true;
        }
        if (s.end > end) {
            AnnotatedSegment right = s;
            right.start = end;
            out.segments.push_back(right);
        }
    }
    if (!placed)
        out.segments.push_back(inserted);
    if (out.segments == doc.segments)
        return doc;
    return checked(std::move(out));
}

} // namespace xtas
