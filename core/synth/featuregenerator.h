#pragma once
// FeatureGenerator: per-frame features (D x T) for a synthetic stream. Class prototypes live in a
// low-dimensional signal subspace and share components between actions with the same verb or the
// same object (so related actions are confusable); a per-class drift follows the progress through
// an action; neighbouring actions blend over a few frames. The robot domain sees the shared part
// of the subspace (SynthConfig::sharedSignal) as the hand does and the embodiment's part through a
// rotation, plus an offset and more noise (docs/synthetic-data.md); each wrist view has its own rotation
// and dims the actions it sees poorly. Noise is temporally correlated (AR(1)) plus white.

#include "data/npy.h"
#include "data/segments.h"
#include "data/vocabulary.h"
#include "synth/synthconfig.h"

#include <cstdint>
#include <memory>

namespace xtas {

enum class SynthDomain { Hand, Robot };
enum class SynthView { Single, Left, Right };

class FeatureGenerator {
public:
    FeatureGenerator(const Vocabulary &vocabulary, const SynthConfig &config);
    ~FeatureGenerator();
    FeatureGenerator(const FeatureGenerator &) = delete;
    FeatureGenerator &operator=(const FeatureGenerator &) = delete;

    // Features of demonstration frames [firstFrame, firstFrame + frames) as a (D, frames) matrix.
    FloatMatrix generate(const FrameLabels &demoLabels, int firstFrame, int frames, SynthDomain domain,
                         SynthView view, std::uint64_t streamSeed) const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

} // namespace xtas
