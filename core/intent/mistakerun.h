#pragma once
// One mistake-detection run over a split (what `xtas mistakes` and the mistakes study do): the
// labels of every stream (its ground truth, or a prediction folder's labels with their
// confidences, probabilities and conformal sets), the detector offline or fed frame by frame,
// the views of each demonstration merged, and, when the dataset has mistake truth, the
// evaluation (mistakeevaluation.h).

#include "common/expected.h"
#include "data/dataset.h"
#include "intent/mistakedetector.h"
#include "intent/mistakeevaluation.h"
#include "intent/taskmodel.h"
#include "review/streamoverlay.h"

#include <optional>
#include <vector>

namespace xtas {

struct MistakeRunOptions {
    MistakeOptions detector;
    QString predictions;          // prediction folder; empty: the ground truth (or `overlays`)
    const QHash<QString, StreamOverlay> *overlays = nullptr; // predictions in memory, by stream
    bool online = false;          // feed the detector frame by frame (MistakeMonitor)
    double confirmSeconds = -1;   // a label must last this long; < 0: 0.5 s with predictions, 1 frame on ground truth
    double toleranceSeconds = 2;  // of the matching
    QString baseline;             // "", "every" (flag every demonstration) or "repeats" (repeated labels only)
};

struct StreamMistakes {
    QString stream;
    int demo = -1;
    int frameOffset = 0;
    std::vector<Mistake> mistakes; // stream frames
};

struct MistakeRun {
    std::vector<StreamMistakes> streams;
    std::vector<DemonstrationMistakes> demonstrations; // merged views, demonstration frames
    std::optional<MistakeEvaluation> evaluation;       // when the dataset has truth
    QJsonObject settings;
};

// Errors name the file: a prediction folder without some stream (checked before anything is
// run), a label file of the wrong length, unreadable truth.
Expected<MistakeRun> runMistakeDetection(const Dataset &dataset, const TaskModel &task, const QString &split, const MistakeRunOptions &options);

// The detector on what a model said about one stream (its labels, confidence, probabilities and
// sets), a label confirmed after 0.5 s; with sets, a deviation must hold for every label of them.
std::vector<Mistake> detectMistakesInOverlay(const TaskModel &task, const Vocabulary &vocabulary, const StreamOverlay &overlay, double fps);

// DIR/<stream>.mistakes.json (stream frames) for every stream and DIR/evaluation.json when there
// is an evaluation; every file is written atomically.
Expected<void> writeMistakeRun(const MistakeRun &run, const QString &outDir);

} // namespace xtas
