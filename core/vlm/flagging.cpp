#include "vlm/flagging.h"

namespace xtas {

std::vector<FlaggedSegment> flagSegments(const FrameLabels &prediction, const std::vector<float> &confidence,
                                         const FlagOptions &options)
{
    std::vector<FlaggedSegment> out;
    for (const Segment &s : segmentsFromLabels(prediction)) {
        FlaggedSegment f;
        f.segment = s;
        if (!confidence.empty()) {
            double sum = 0;
            for (int t = s.start; t < s.end && t < int(confidence.size()); ++t)
                sum += confidence[std::size_t(t)];
            f.meanConfidence = sum / double(s.length());
            f.lowConfidence = f.meanConfidence < options.minConfidence;
        } else {
            f.meanConfidence = 1.0;
        }
        f.tooShort = s.length() < options.minLength;
        if (f.lowConfidence || f.tooShort)
            out.push_back(f);
    }
    return out;
}

} // namespace xtas
