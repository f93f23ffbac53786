#pragma once
// Frame labels <-> segments. A segment is the half-open frame range [start, end) of one label.
// Label -1 means "unlabelled" (partial annotation).

#include <QString>

#include <vector>

namespace xtas {

constexpr int kUnlabelled = -1;

struct Segment {
    int start = 0;
    int end = 0;
    int label = kUnlabelled;
    int length() const { return end - start; }
    bool operator==(const Segment &o) const { return start == o.start && end == o.end && label == o.label; }
    bool operator!=(const Segment &o) const { return !(*this == o); }
};

using FrameLabels = std::vector<int>;
using Segments = std::vector<Segment>;

// Maximal runs of equal labels, tiling [0, labels.size()).
Segments segmentsFromLabels(const FrameLabels &labels);
// The frame labels of a tiling of [0, frameCount); frames not covered stay kUnlabelled.
FrameLabels labelsFromSegments(const Segments &segments, int frameCount);

// Empty string when `segments` tile [0, frameCount) in order with non-empty segments and no
// overlap or gap; otherwise what is wrong and where. With `requireMaximal`, adjacent segments
// must also differ in label (as produced by segmentsFromLabels).
QString checkTiling(const Segments &segments, int frameCount, bool requireMaximal = false);

// Index of the segment containing `frame`, or -1.
int segmentAt(const Segments &segments, int frame);

} // namespace xtas
