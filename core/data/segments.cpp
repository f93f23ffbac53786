#include "data/segments.h"

#include <algorithm>

namespace xtas {

Segments segmentsFromLabels(const FrameLabels &labels)
{
    Segments out;
    const int n = int(labels.size());
    int start = 0;
    for (int t = 1; t <= n; ++t) {
        if (t == n || labels[t] != labels[start]) {
            out.push_back({start, t, labels[start]});
            start = t;
        }
    }
    return out;
}

FrameLabels labelsFromSegments(const Segments &segments, int frameCount)
{
    FrameLabels labels(std::size_t(std::max(frameCount, 0)), kUnlabelled);
    for (const Segment &s : segments) {
        const int a = std::clamp(s.start, 0, frameCount);
        const int b = std::clamp(s.end, 0, frameCount);
        std::fill(labels.begin() + a, labels.begin() + b, s.label);
    }
    return labels;
}

QString checkTiling(const Segments &segments, int frameCount, bool requireMaximal)
{
    if (frameCount == 0)
        return segments.empty() ? QString() : QStringLiteral("segments given for an empty stream");
    if (segments.empty())
        return QStringLiteral("no segments for %1 frames").arg(frameCount);
    if (segments.front().start != 0)
        return QStringLiteral("the first segment starts at frame %1, not 0").arg(segments.front().start);
    for (std::size_t i = 0; i < segments.size(); ++i) {
        const Segment &s = segments[i];
        if (s.end <= s.start)
            return QStringLiteral("segment %1 [%2, %3) is empty").arg(i).arg(s.start).arg(s.end);
        if (i > 0) {
            const Segment &p = segments[i - 1];
            if (s.start != p.end)
                return QStringLiteral("segment %1 starts at frame %2 but the previous one ends at %3")
                    .arg(i).arg(s.start).arg(p.end);
            if (requireMaximal && s.label == p.label)
                return QStringLiteral("segments %1 and %2 have the same label").arg(i - 1).arg(i);
        }
    }
    if (segments.back().end != frameCount)
        return QStringLiteral("the last segment ends at frame %1, not %2").arg(segments.back().end).arg(frameCount);
    return QString();
}

int segmentAt(const Segments &segments, int frame)
{
    auto it = std::upper_bound(segments.begin(), segments.end(), frame,
                               [](int f, const Segment &s) { return f < s.end; });
    if (it == segments.end() || frame < it->start)
        return -1;
    return int(it - segments.begin());
}

} // namespace xtas
