#pragma once
// Rules that decide which VLM suggestions change a prediction.
//   edit-safe (the paper's; an AUDIT mode, it needs ground truth): all suggestions of a video are
//     applied together and kept only if the video's Edit against the ground truth does not fall;
//   set-safe (deployable, no ground truth): a suggestion is kept when its label is in the conformal
//     set of more than half of the segment's frames and applying it does not add segments;
//   none: suggestions are recorded for a reviewer; nothing changes.

#include "data/npy.h"
#include "data/segments.h"

#include <QString>

#include <optional>
#include <vector>

namespace xtas {

enum class AcceptRule { EditSafe, SetSafe, None };
QString acceptRuleName(AcceptRule rule);
bool parseAcceptRule(const QString &text, AcceptRule *out);

struct Suggestion {
    Segment segment;     // the flagged segment with its current label
    int suggested = -1;  // -1: no suggestion (or KEEP)
    bool accepted = false;
};

FrameLabels applySuggestions(const FrameLabels &labels, const std::vector<Suggestion> &suggestions, bool acceptedOnly);

struct AcceptanceResult {
    FrameLabels corrected;
    std::optional<double> editBefore, editAfter; // with ground truth
};

// Sets `accepted` on each suggestion and returns the corrected labels. `sets` (C x T membership)
// is needed by set-safe; `truth` by edit-safe (and gives the Edit before/after for any rule).
AcceptanceResult applyAcceptanceRule(AcceptRule rule, const FrameLabels &prediction, std::vector<Suggestion> &suggestions,
                                     const ByteMatrix *sets, const FrameLabels *truth, const std::vector<bool> &background);

} // namespace xtas
