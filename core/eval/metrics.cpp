#include "eval/metrics.h"

#include "common/jsonnumber.h"

#include <algorithm>

namespace xtas {

namespace {
bool isBackground(int label, const std::vector<bool> &background)
{
    return label >= 0 && label < int(background.size()) && background[std::size_t(label)];
}
} // namespace

Segments foregroundSegments(const FrameLabels &labels, const std::vector<bool> &background)
{
    Segments out;
    for (const Segment &s : segmentsFromLabels(labels))
        if (!isBackground(s.label, background))
            out.push_back(s);
    return out;
}

int levenshtein(const std::vector<int> &a, const std::vector<int> &b)
{
    // One rolling row: O(|a||b|) time, O(|b|) memory.
    std::vector<int> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j)
        row[j] = int(j);
    for (std::size_t i = 1; i <= a.size(); ++i) {
        int diagonal = row[0];
        row[0] = int(i);
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const int above = row[j];
            row[j] = std::min({above + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diagonal = above;
        }
    }
    return row[b.size()];
}

namespace {
std::vector<int> segmentLabels(const Segments &segments)
{
    std::vector<int> out;
    out.reserve(segments.size());
    for (const Segment &s : segments)
        out.push_back(s.label);
    return out;
}
} // namespace

double editScore(const FrameLabels &prediction, const FrameLabels &truth, const std::vector<bool> &background)
{
    const std::vector<int> p = segmentLabels(foregroundSegments(prediction, background));
    const std::vector<int> g = segmentLabels(foregroundSegments(truth, background));
    const std::size_t longest = std::max(p.size(), g.size());
    if (longest == 0)
        return 100.0;
    return (1.0 - double(levenshtein(p, g)) / double(longest)) * 100.0;
}

double F1Counts::f1() const
{
    const double precision = tp + fp > 0 ? tp / (tp + fp) : 0.0;
    const double recall = tp + fn > 0 ? tp / (tp + fn) : 0.0;
    if (precision + recall <= 0)
        return 0.0;
    return 2.0 * precision * recall / (precision + recall) * 100.0;
}

F1Counts f1Counts(const FrameLabels &prediction, const FrameLabels &truth, double overlap, const std::vector<bool> &background)
{
    const Segments p = foregroundSegments(prediction, background);
    const Segments g = foregroundSegments(truth, background);
    std::vector<bool> used(g.size(), false);
    F1Counts c;
    for (const Segment &ps : p) {
        // The first GT segment of the same label with the largest IoU (argmax in the reference).
        double best = 0.0;
        int bestIndex = -1;
        for (std::size_t j = 0; j < g.size(); ++j) {
            if (g[j].label != ps.label)
                continue;
            const double intersection = std::min(ps.end, g[j].end) - std::max(ps.start, g[j].start);
            const double unionLength = std::max(ps.end, g[j].end) - std::min(ps.start, g[j].start);
            const double iou = intersection / unionLength;
            if (bestIndex < 0 || iou > best) {
                best = iou;
                bestIndex = int(j);
            }
        }
        if (bestIndex >= 0 && best >= overlap && !used[std::size_t(bestIndex)]) {
            c.tp += 1;
            used[std::size_t(bestIndex)] = true;
        } else {
            c.fp += 1;
        }
    }
    c.fn = double(std::count(used.begin(), used.end(), false));
    return c;
}

Expected<void> MetricAccumulator::add(const FrameLabels &prediction, const FrameLabels &truth, const QString &name)
{
    if (prediction.size() < truth.size())
        return makeError(QStringLiteral("%1: the prediction has %2 frames, the ground truth %3")
                             .arg(name.isEmpty() ? QStringLiteral("prediction") : name)
                             .arg(prediction.size()).arg(truth.size()));
    for (std::size_t t = 0; t < truth.size(); ++t)
        m_correct += prediction[t] == truth[t];
    m_frames += qint64(truth.size());
    m_editSum += editScore(prediction, truth, m_background);
    for (std::size_t k = 0; k < kF1Overlaps.size(); ++k)
        m_counts[k] += f1Counts(prediction, truth, kF1Overlaps[k], m_background);
    ++m_videos;
    return {};
}

QJsonObject SegmentationScores::toJson() const
{
    return {{QStringLiteral("acc"), accuracy},   {QStringLiteral("edit"), edit},     {QStringLiteral("f1_10"), f1[0]},
            {QStringLiteral("f1_25"), f1[1]},    {QStringLiteral("f1_50"), f1[2]},   {QStringLiteral("videos"), videos},
            {QStringLiteral("frames"), double(frames)}};
}

SegmentationScores SegmentationScores::fromJson(const QJsonObject &o)
{
    SegmentationScores s;
    s.accuracy = o.value(QStringLiteral("acc")).toDouble();
    s.edit = o.value(QStringLiteral("edit")).toDouble();
    s.f1 = {o.value(QStringLiteral("f1_10")).toDouble(), o.value(QStringLiteral("f1_25")).toDouble(), o.value(QStringLiteral("f1_50")).toDouble()};
    s.videos = o.value(QStringLiteral("videos")).toInt();
    qint64 frames = 0;
    if (jsonCount(o.value(QStringLiteral("frames")), &frames)) // 0 unless a count
        s.frames = frames;
    return s;
}

SegmentationScores MetricAccumulator::scores() const
{
    SegmentationScores s;
    s.videos = m_videos;
    s.frames = m_frames;
    s.accuracy = m_frames > 0 ? 100.0 * double(m_correct) / double(m_frames) : 0.0;
    s.edit = m_videos > 0 ? m_editSum / m_videos : 0.0;
    for (std::size_t k = 0; k < kF1Overlaps.size(); ++k)
        s.f1[k] = m_counts[k].f1();
    return s;
}

} // namespace xtas
