#pragma once
// Aggregation over seeds as the paper's tables report it: mean and sample standard deviation
// (n - 1; 0 for a single seed).

#include <cmath>
#include <vector>

namespace xtas {

struct MeanStd {
    double mean = 0;
    double std = 0;
};

inline MeanStd meanStd(const std::vector<double> &values)
{
    MeanStd out;
    if (values.empty())
        return out;
    for (double v : values)
        out.mean += v;
    out.mean /= double(values.size());
    if (values.size() > 1) {
        double ss = 0;
        for (double v : values)
            ss += (v - out.mean) * (v - out.mean);
        out.std = std::sqrt(ss / double(values.size() - 1));
    }
    return out;
}

} // namespace xtas
