#pragma once
// Whole numbers stored as JSON numbers (doubles). Casting a double beyond the target's range is
// undefined behaviour (fuzz_model_json found 8.9e39 in a count), so counts are read through this.

#include <QJsonValue>

#include <cmath>

namespace xtas {

// True with `*out` set when `v` is a whole number in [0, 2^53]; false (and `*out` unchanged)
// for anything else: not a number, negative, fractional, too large.
inline bool jsonCount(const QJsonValue &v, qint64 *out)
{
    const double d = v.toDouble(-1);
    if (!(d >= 0 && d <= 9007199254740992.0) || d != std::floor(d))
        return false;
    *out = qint64(d);
    return true;
}

} // namespace xtas
