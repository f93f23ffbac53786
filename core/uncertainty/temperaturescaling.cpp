#include "uncertainty/temperaturescaling.h"

#include <algorithm>
#include <cmath>

namespace xtas {

long long LabelledLogits::frames() const
{
    long long n = 0;
    for (std::size_t v = 0; v < logits.size(); ++v) {
        const int C = logits[v].rows();
        for (int y : labels[v])
            n += y >= 0 && y < C;
    }
    return n;
}

FloatMatrix softmaxColumns(const FloatMatrix &logits, double temperature)
{
    const int C = logits.rows(), T = logits.cols();
    FloatMatrix p(C, T);
    float *out = p.mutableData();
    std::vector<double> column(static_cast<std::size_t>(C));
    for (int t = 0; t < T; ++t) {
        double m = -INFINITY;
        for (int c = 0; c < C; ++c) {
            column[std::size_t(c)] = double(logits.at(c, t)) / temperature;
            m = std::max(m, column[std::size_t(c)]);
        }
        double sum = 0;
        for (double &v : column) {
            v = std::exp(v - m);
            sum += v;
        }
        for (int c = 0; c < C; ++c)
            out[std::int64_t(c) * T + t] = float(column[std::size_t(c)] / sum);
    }
    return p;
}

std::vector<float> frameConfidence(const FloatMatrix &probs)
{
    std::vector<float> out(static_cast<std::size_t>(probs.cols()), 0.0f);
    for (int c = 0; c < probs.rows(); ++c) {
        const float *row = probs.row(c);
        for (int t = 0; t < probs.cols(); ++t)
            out[std::size_t(t)] = std::max(out[std::size_t(t)], row[t]);
    }
    return out;
}

namespace {

// Calls f(logProbability of the label, confidence, correct) for every labelled frame.
template <typename F>
void forEachFrame(const LabelledLogits &data, double temperature, F &&f)
{
    for (std::size_t v = 0; v < data.logits.size(); ++v) {
        const FloatMatrix &z = data.logits[v];
        const int C = z.rows();
        for (int t = 0; t < z.cols() && t < int(data.labels[v].size()); ++t) {
            const int y = data.labels[v][std::size_t(t)];
            if (y < 0 || y >= C)
                continue;
            double m = -INFINITY;
            int argmax = 0;
            for (int c = 0; c < C; ++c) {
                const double s = double(z.at(c, t)) / temperature;
                if (s > m) {
                    m = s;
                    argmax = c;
                }
            }
            double sum = 0;
            for (int c = 0; c < C; ++c)
                sum += std::exp(double(z.at(c, t)) / temperature - m);
            const double logSum = m + std::log(sum);
            f(double(z.at(y, t)) / temperature - logSum, std::exp(m - logSum), argmax == y);
        }
    }
}

} // namespace

double meanNll(const LabelledLogits &data, double temperature)
{
    double total = 0;
    long long n = 0;
    forEachFrame(data, temperature, [&](double logp, double, bool) {
        total -= logp;
        ++n;
    });
    return n > 0 ? total / double(n) : 0.0;
}

double expectedCalibrationError(const LabelledLogits &data, double temperature, int bins)
{
    std::vector<double> confidence(std::size_t(bins), 0.0), correct(std::size_t(bins), 0.0), count(std::size_t(bins), 0.0);
    long long n = 0;
    forEachFrame(data, temperature, [&](double, double conf, bool ok) {
        // Bins (i/B, (i+1)/B], as the usual ECE implementations; confidence 0 cannot occur.
        const int b = std::clamp(int(std::ceil(conf * bins)) - 1, 0, bins - 1);
        confidence[std::size_t(b)] += conf;
        correct[std::size_t(b)] += ok ? 1.0 : 0.0;
        count[std::size_t(b)] += 1;
        ++n;
    });
    double ece = 0;
    for (int b = 0; b < bins; ++b)
        if (count[std::size_t(b)] > 0)
            ece += std::abs(correct[std::size_t(b)] - confidence[std::size_t(b)]) / double(n);
    return ece;
}

TemperatureFit fitTemperature(const LabelledLogits &data)
{
    TemperatureFit fit;
    fit.frames = data.frames();
    const auto nll = [&](double logT) { return meanNll(data, std::exp(logT)); };
    // Coarse grid, then golden section inside the best grid cell's neighbours.
    const double lo = -4.0, hi = 4.0;
    const int grid = 32;
    int best = 0;
    double bestValue = INFINITY;
    for (int i = 0; i <= grid; ++i) {
        const double v = nll(lo + (hi - lo) * i / grid);
        if (v < bestValue) {
            bestValue = v;
            best = i;
        }
    }
    double a = lo + (hi - lo) * std::max(0, best - 1) / grid;
    double b = lo + (hi - lo) * std::min(grid, best + 1) / grid;
    const double g = (std::sqrt(5.0) - 1.0) / 2.0;
    double x1 = b - g * (b - a), x2 = a + g * (b - a);
    double f1 = nll(x1), f2 = nll(x2);
    for (int it = 0; it < 60 && b - a > 1e-7; ++it) {
        if (f1 < f2) {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - g * (b - a);
            f1 = nll(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + g * (b - a);
            f2 = nll(x2);
        }
    }
    fit.temperature = std::exp((a + b) / 2.0);
    fit.nllBefore = meanNll(data, 1.0);
    fit.nllAfter = meanNll(data, fit.temperature);
    fit.eceBefore = expectedCalibrationError(data, 1.0);
    fit.eceAfter = expectedCalibrationError(data, fit.temperature);
    return fit;
}

} // namespace xtas
