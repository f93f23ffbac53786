#include "vlm/acceptance.h"

#include "eval/metrics.h"

namespace xtas {

QString acceptRuleName(AcceptRule rule)
{
    switch (rule) {
    case AcceptRule::EditSafe: return QStringLiteral("edit-safe");
    case AcceptRule::SetSafe: return QStringLiteral("set-safe");
    case AcceptRule::None: return QStringLiteral("none");
    }
    return QString();
}

bool parseAcceptRule(const QString &text, AcceptRule *out)
{
    for (AcceptRule r : {AcceptRule::EditSafe, AcceptRule::SetSafe, AcceptRule::None})
        if (acceptRuleName(r) == text) {
            *out = r;
            return true;
        }
    return false;
}

FrameLabels applySuggestions(const FrameLabels &labels, const std::vector<Suggestion> &suggestions, bool acceptedOnly)
{
    FrameLabels out = labels;
    for (const Suggestion &s : suggestions) {
        if (s.suggested < 0 || (acceptedOnly && !s.accepted))
            continue;
        for (int t = s.segment.start; t < s.segment.end && t < int(out.size()); ++t)
            out[std::size_t(t)] = s.suggested;
    }
    return out;
}

AcceptanceResult applyAcceptanceRule(AcceptRule rule, const FrameLabels &prediction, std::vector<Suggestion> &suggestions,
                                     const ByteMatrix *sets, const FrameLabels *truth, const std::vector<bool> &background)
{
    AcceptanceResult r;
    for (Suggestion &s : suggestions)
        s.accepted = false;
    if (truth)
        r.editBefore = editScore(prediction, *truth, background);
    switch (rule) {
    case AcceptRule::None:
        break;
    case AcceptRule::EditSafe: {
        if (!truth)
            break; // an audit rule: without ground truth nothing is accepted
        const FrameLabels all = applySuggestions(prediction, suggestions, false);
        if (editScore(all, *truth, background) >= *r.editBefore)
            for (Suggestion &s : suggestions)
                s.accepted = s.suggested >= 0;
        break;
    }
    case AcceptRule::SetSafe: {
        if (!sets)
            break;
        FrameLabels current = prediction;
        for (Suggestion &s : suggestions) {
            if (s.suggested < 0 || s.suggested == s.segment.label || s.suggested >= sets->rows)
                continue;
            int inSet = 0;
            for (int t = s.segment.start; t < s.segment.end && t < sets->cols; ++t)
                inSet += sets->at(s.suggested, t) != 0;
            if (2 * inSet <= s.segment.length())
                continue;
            FrameLabels trial = current;
            for (int t = s.segment.start; t < s.segment.end; ++t)
                trial[std::size_t(t)] = s.suggested;
            if (segmentsFromLabels(trial).size() > segmentsFromLabels(current).size())
                continue;
            s.accepted = true;
            current = std::move(trial);
        }
        break;
    }
    }
    r.corrected = applySuggestions(prediction, suggestions, true);
    if (truth)
        r.editAfter = editScore(r.corrected, *truth, background);
    return r;
}

} // namespace xtas
