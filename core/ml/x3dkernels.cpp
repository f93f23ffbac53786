#include "ml/x3dkernels.h"

#include <algorithm>
#include <cmath>

namespace xtas::ml::x3dkernels {

bool hasAvx512()
{
#if defined(XTAS_X3DKERNELS_AVX512)
    static const bool has = __builtin_cpu_supports("avx512f");
    return has;
#else
    return false;
#endif
}

#if !defined(XTAS_X3DKERNELS_AVX512)
void depthwiseRowsAvx512(const DepthwiseShape &s, const float *x, const float *taps, const float *bias, float *out, float *sums,
                         std::int64_t begin, std::int64_t end)
{
    depthwiseRowsPortable(s, x, taps, bias, out, sums, begin, end); // a build without the AVX-512 copy
}
void scaleSiluAvx512(const float *x, const float *scale, std::int64_t pixels, std::int64_t channels, float *out)
{
    scaleSiluPortable(x, scale, pixels, channels, out);
}
#endif

namespace {
float silu(float v) { return v / (1.0f + std::exp(-v)); }
} // namespace

void depthwiseRowsPortable(const DepthwiseShape &s, const float *x, const float *taps, const float *bias, float *out, float *sums,
                           std::int64_t begin, std::int64_t end)
{
    const std::int64_t C = s.channels, H = s.height, W = s.width, Ho = s.outHeight(), Wo = s.outWidth();
    const std::int64_t pt = s.kt / 2;
    for (std::int64_t row = begin; row < end; ++row) {
        const std::int64_t t = row % s.frames, ho = (row / s.frames) % Ho, f = row / (s.frames * Ho) * s.frames + t;
        float *o = out + (f * Ho + ho) * Wo * C;
        float *sum = sums ? sums + (f * Ho + ho) * C : nullptr;
        if (sum)
            std::fill(sum, sum + C, 0.0f);
        for (std::int64_t wo = 0; wo < Wo; ++wo) {
            float *acc = o + wo * C;
            std::copy(bias, bias + C, acc);
            for (std::int64_t dt = std::max(-pt, -t); dt <= std::min(pt, s.frames - 1 - t); ++dt)
                for (std::int64_t i = 0; i < s.kh; ++i) {
                    const std::int64_t h = ho * s.strideH - s.padH + i;
                    if (h < 0 || h >= H)
                        continue;
                    for (std::int64_t j = 0; j < s.kw; ++j) {
                        const std::int64_t w = wo * s.strideW - s.padW + j;
                        if (w < 0 || w >= W)
                            continue;
                        const float *xv = x + (((f + dt) * H + h) * W + w) * C;
                        const float *tv = taps + (((dt + pt) * s.kh + i) * s.kw + j) * C;
                        if (s.reluInput)
                            for (std::int64_t c = 0; c < C; ++c)
                                acc[c] += std::max(xv[c], 0.0f) * tv[c];
                        else
                            for (std::int64_t c = 0; c < C; ++c)
                                acc[c] += xv[c] * tv[c];
                    }
                }
            if (sum)
                for (std::int64_t c = 0; c < C; ++c)
                    sum[c] += acc[c];
            if (s.silu)
                for (std::int64_t c = 0; c < C; ++c)
                    acc[c] = silu(acc[c]);
        }
    }
}

void scaleSiluPortable(const float *x, const float *scale, std::int64_t pixels, std::int64_t channels, float *out)
{
    for (std::int64_t p = 0; p < pixels; ++p)
        for (std::int64_t c = 0; c < channels; ++c)
            out[p * channels + c] = silu(x[p * channels + c] * scale[c]);
}

void scaleSilu(const float *x, const float *scale, std::int64_t pixels, std::int64_t channels, float *out)
{
    if (hasAvx512())
        scaleSiluAvx512(x, scale, pixels, channels, out);
    else
        scaleSiluPortable(x, scale, pixels, channels, out);
}

void depthwiseRows(const DepthwiseShape &s, const float *x, const float *taps, const float *bias, float *out, float *sums,
                   std::int64_t begin, std::int64_t end)
{
    if (hasAvx512())
        depthwiseRowsAvx512(s, x, taps, bias, out, sums, begin, end);
    else
        depthwiseRowsPortable(s, x, taps, bias, out, sums, begin, end);
}

} // namespace xtas::ml::x3dkernels
