#include "uncertainty/calibratedframes.h"

#include "uncertainty/temperaturescaling.h"

namespace xtas {

CalibratedFrames calibrateFrames(const FloatMatrix &logits, double temperature, const std::optional<ConformalThresholds> &thresholds,
                                 ConformalMethod method)
{
    CalibratedFrames out;
    out.probabilities = softmaxColumns(logits, temperature);
    out.confidence = frameConfidence(out.probabilities);
    if (thresholds) {
        out.sets = predictionSets(out.probabilities, *thresholds, method);
        out.setSize.assign(std::size_t(logits.cols()), 0.0f);
        for (int c = 0; c < out.sets->rows; ++c)
            for (int t = 0; t < out.sets->cols; ++t)
                out.setSize[std::size_t(t)] += out.sets->at(c, t);
    }
    return out;
}

} // namespace xtas
