#pragma once
// Rng: a small deterministic generator (xoshiro256**) with its own uniform, normal and gamma
// samplers, so generated data is identical across compilers and standard libraries (the
// distributions of <random> are implementation-defined).

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace xtas {

// SplitMix64 step: also used to derive independent seeds from (seed, index) pairs.
inline std::uint64_t splitMix64(std::uint64_t &state)
{
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

inline std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t index)
{
    std::uint64_t s = seed ^ (index * 0xD1B54A32D192ED03ull);
    splitMix64(s);
    return splitMix64(s);
}

class Rng {
public:
    explicit Rng(std::uint64_t seed)
    {
        for (auto &w : m_s)
            w = splitMix64(seed);
    }

    std::uint64_t next()
    {
        const std::uint64_t result = rotl(m_s[1] * 5, 7) * 9;
        const std::uint64_t t = m_s[1] << 17;
        m_s[2] ^= m_s[0];
        m_s[3] ^= m_s[1];
        m_s[1] ^= m_s[2];
        m_s[0] ^= m_s[3];
        m_s[2] ^= t;
        m_s[3] = rotl(m_s[3], 45);
        return result;
    }

    // [0, 1)
    double uniform() { return double(next() >> 11) * 0x1.0p-53; }
    double uniform(double a, double b) { return a + (b - a) * uniform(); }
    // 0 .. n-1
    int below(int n) { return n <= 1 ? 0 : int(uniform() * n); }
    bool chance(double p) { return uniform() < p; }

    double normal()
    {
        if (m_hasSpare) {
            m_hasSpare = false;
            return m_spare;
        }
        double u, v, s;
        do {
            u = uniform(-1.0, 1.0);
            v = uniform(-1.0, 1.0);
            s = u * u + v * v;
        } while (s >= 1.0 || s == 0.0);
        const double f = std::sqrt(-2.0 * std::log(s) / s);
        m_spare = v * f;
        m_hasSpare = true;
        return u * f;
    }

    // Gamma(shape, scale) for shape >= 1 (Marsaglia-Tsang).
    double gamma(double shape, double scale)
    {
        const double d = shape - 1.0 / 3.0;
        const double c = 1.0 / std::sqrt(9.0 * d);
        for (;;) {
            double x, v;
            do {
                x = normal();
                v = 1.0 + c * x;
            } while (v <= 0.0);
            v = v * v * v;
            const double u = uniform();
            if (u < 1.0 - 0.0331 * x * x * x * x || std::log(u) < 0.5 * x * x + d * (1.0 - v + std::log(v)))
                return d * v * scale;
        }
    }

private:
    static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
    std::uint64_t m_s[4];
    double m_spare = 0.0;
    bool m_hasSpare = false;
};

// 0 .. n-1 in a random order (Fisher-Yates).
inline std::vector<int> shuffledIndices(int n, Rng &rng)
{
    std::vector<int> order;
    order.reserve(std::size_t(n > 0 ? n : 0));
    for (int i = 0; i < n; ++i)
        order.push_back(i);
    for (int i = n - 1; i > 0; --i)
        std::swap(order[std::size_t(i)], order[std::size_t(rng.below(i + 1))]);
    return order;
}

} // namespace xtas
