#pragma once
// Synthesizer: writes a whole synthetic cross-embodiment dataset (hand videos and two-view robot
// demonstrations) as dataset.json AND the MS-TCN layout in one folder: features/<stream>.npy,
// groundTruth/<stream>.txt, mapping.txt, splits/<split>.bundle, and videos/<stream>.mp4.
// Deterministic for a seed; every file is written atomically and dataset.json last, so an
// interrupted run never looks like a complete dataset.

#include "common/expected.h"
#include "data/dataset.h"
#include "synth/synthconfig.h"

#include <QString>

#include <atomic>
#include <functional>

namespace xtas {

struct SynthProgress {
    int done = 0;
    int total = 0;
    QString stream; // the stream just finished
};

// The split names the synthesizer writes (and the later commands read).
namespace splits {
inline const QString handTrain = QStringLiteral("hand_train");
inline const QString handVal = QStringLiteral("hand_val");
inline const QString robotTrain = QStringLiteral("robot_train");
inline const QString robotVal = QStringLiteral("robot_val");
inline const QString robotTest = QStringLiteral("robot_test");
inline const QString robotCal = QStringLiteral("robot_cal");
} // namespace splits

class Synthesizer {
public:
    explicit Synthesizer(SynthConfig config);

    // The dataset's structure (demonstrations, streams, splits, frame counts, notes) without
    // writing anything; `run` writes exactly this.
    Dataset plan(const QString &outDir) const;

    // Writes the dataset. `threads` workers render in parallel (0: all cores). A non-empty
    // `outDir` is refused unless it holds an earlier synthetic dataset, which is replaced.
    Expected<Dataset> run(const QString &outDir, const std::function<void(const SynthProgress &)> &progress = {},
                          const std::atomic<bool> *cancel = nullptr, int threads = 0) const;

private:
    SynthConfig m_config;
};

} // namespace xtas
