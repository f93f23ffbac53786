#pragma once
// Segmentation metrics exactly as the MS-TCN reference evaluation (eval.py) computes them:
// frame accuracy micro-averaged over all ground-truth frames, segmental Edit averaged over videos,
// and F1@k with TP/FP/FN summed over videos. Background labels are dropped from segments.
// Where the reference is wrong or crashes this follows docs/method.md, Metrics: the last segment ends
// at T (not T-1), two empty segment sequences score Edit 100 (reference: NaN), and a video with
// no ground-truth segment counts every predicted segment as a false positive (reference: crash).

#include "common/expected.h"
#include "data/segments.h"

#include <QJsonObject>
#include <QString>

#include <array>
#include <vector>

namespace xtas {

inline constexpr std::array<double, 3> kF1Overlaps{0.10, 0.25, 0.50};

// Non-background maximal runs, half-open, last one ending at labels.size().
// `background[c]` is true for background class ids (ids outside the vector count as foreground).
Segments foregroundSegments(const FrameLabels &labels, const std::vector<bool> &background);

// Levenshtein distance between two label sequences, unit costs.
int levenshtein(const std::vector<int> &a, const std::vector<int> &b);

// (1 - Levenshtein / max(|P|, |G|)) * 100 over the segment label sequences; 100 when both are empty.
double editScore(const FrameLabels &prediction, const FrameLabels &truth, const std::vector<bool> &background);

struct F1Counts {
    double tp = 0, fp = 0, fn = 0;
    F1Counts &operator+=(const F1Counts &o)
    {
        tp += o.tp;
        fp += o.fp;
        fn += o.fn;
        return *this;
    }
    // 2PR/(P+R) * 100, 0 when undefined.
    double f1() const;
};

F1Counts f1Counts(const FrameLabels &prediction, const FrameLabels &truth, double overlap, const std::vector<bool> &background);

struct SegmentationScores {
    double accuracy = 0; // x100
    double edit = 0;
    std::array<double, 3> f1{}; // at kF1Overlaps, x100
    int videos = 0;
    long long frames = 0;
    // {"acc", "edit", "f1_10", "f1_25", "f1_50", "videos", "frames"}, as `xtas score --json` prints.
    QJsonObject toJson() const;
    // The reverse of toJson (a run record's scores): missing or odd values read as 0.
    static SegmentationScores fromJson(const QJsonObject &o);
};

// Adds videos one at a time, then reports the dataset scores.
class MetricAccumulator {
public:
    explicit MetricAccumulator(std::vector<bool> background = {}) : m_background(std::move(background)) {}

    // A prediction shorter than the truth is an error naming `name`; a longer one is cut for
    // accuracy only (Edit and F1 use it whole, as the reference does).
    Expected<void> add(const FrameLabels &prediction, const FrameLabels &truth, const QString &name = QString());
    SegmentationScores scores() const;

private:
    std::vector<bool> m_background;
    long long m_correct = 0;
    long long m_frames = 0;
    double m_editSum = 0;
    int m_videos = 0;
    std::array<F1Counts, 3> m_counts{};
};

} // namespace xtas
