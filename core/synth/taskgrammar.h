#pragma once
// TaskGrammar: the toy-car assembly as ordered steps of actions, with optional and repeated
// actions and occasional mistakes (a skipped step, a repeated action, two steps out of order),
// sampled into a sequence of segments with gamma-distributed durations.

#include "common/random.h"
#include "data/segments.h"
#include "data/vocabulary.h"
#include "synth/synthconfig.h"

#include <QJsonArray>

namespace xtas {

struct SampledTask {
    FrameLabels labels;   // the demonstration timeline
    QJsonArray mistakes;  // [{"type", "step", "frame"}] as injected by the generator
};

class TaskGrammar {
public:
    TaskGrammar(const Vocabulary &vocabulary, const SynthConfig &config);

    // `durationFactor` scales every duration (e.g. robot teleoperation is slower).
    SampledTask sample(Rng &rng, double durationFactor) const;

    // Mean duration in frames of an action before scaling.
    double meanDuration(int action) const;

private:
    struct InjectedMistake {
        QString type;
        QString step;
        std::size_t stepIndex;
    };
    std::vector<std::vector<int>> sampleSteps(Rng &rng, std::vector<InjectedMistake> *mistakes,
                                              std::vector<QString> *stepNames) const;
    int id(const char *name) const;
    const Vocabulary &m_vocab;
    SynthConfig m_config;
    std::vector<double> m_meanDuration;
};

} // namespace xtas
