#pragma once
// What a calibrated model says about every frame: temperature-scaled probabilities, the largest
// of them (confidence), and with conformal thresholds the prediction set and its size. Shared by
// `xtas predict` (which writes them) and the workbench's inference (which draws them).

#include "data/npy.h"
#include "uncertainty/conformal.h"

#include <optional>
#include <vector>

namespace xtas {

struct CalibratedFrames {
    FloatMatrix probabilities;        // C x T
    std::vector<float> confidence;    // T
    std::optional<ByteMatrix> sets;   // C x T, with thresholds only
    std::vector<float> setSize;       // T, with thresholds only
};

CalibratedFrames calibrateFrames(const FloatMatrix &logits, double temperature, const std::optional<ConformalThresholds> &thresholds,
                                 ConformalMethod method = ConformalMethod::Global);

} // namespace xtas
