// ml/x3dkernels.h's kernels: this file alone is compiled with -mavx512f (core/CMakeLists.txt),
// and x3dkernels.cpp calls it only on a CPU that has them. Everything here has internal linkage
// except the entry points, so no AVX-512 copy of an inline function can serve the baseline.
#include "ml/x3dkernels.h"

#include <immintrin.h>

// GCC 12 reports the _mm512_undefined_ps() inside its own max/min/roundscale/scalef intrinsics as
// "may be used uninitialized" once they are inlined (a known false positive of its headers).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

namespace xtas::ml::x3dkernels {

namespace {

constexpr std::int64_t smaller(std::int64_t a, std::int64_t b) { return a < b ? a : b; }
constexpr std::int64_t larger(std::int64_t a, std::int64_t b) { return a > b ? a : b; }

// What one output row needs: its frame, the clip frames and kernel rows its taps reach.
struct Row {
    std::int64_t f, dtLo, dtHi, h0, iLo, iHi;
};

// e^x, Cephes' expf: x = n ln2 + r, |r| <= ln2 / 2, e^r by its polynomial, times 2^n. x is clamped
// to [-88.38, 100]: e^x is then at least float's smallest normal number, and +inf (as expf gives)
// for x above 88.72.
inline __m512 exp16(__m512 x)
{
    x = _mm512_min_ps(_mm512_max_ps(x, _mm512_set1_ps(-88.3762626647949f)), _mm512_set1_ps(100.0f));
    const __m512 n = _mm512_roundscale_ps(_mm512_mul_ps(x, _mm512_set1_ps(1.44269504088896341f)), _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    __m512 r = _mm512_fnmadd_ps(n, _mm512_set1_ps(0.693359375f), x);
    r = _mm512_fnmadd_ps(n, _mm512_set1_ps(-2.12194440e-4f), r);
    __m512 p = _mm512_set1_ps(1.9875691500e-4f);
    p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.3981999507e-3f));
    p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(8.3334519073e-3f));
    p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(4.1665795894e-2f));
    p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.6666665459e-1f));
    p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(5.0000001201e-1f));
    p = _mm512_fmadd_ps(p, _mm512_mul_ps(r, r), _mm512_add_ps(r, _mm512_set1_ps(1.0f)));
    return _mm512_scalef_ps(p, n);
}

// y * sigmoid(y) = y / (1 + e^-y), the reciprocal from its 14-bit estimate and one Newton step (a
// division costs as much as the rest together). Below y = -87.3 the reciprocal is no longer a
// normal float and the result loses precision, down to -0 (the true value is under 1e-36 in
// size); -inf gives NaN and NaN stays NaN, as y / (1 + e^-y) does in float
// (tests/test_x3dkernels.cpp).
inline __m512 silu16(__m512 y)
{
    const __m512 d = _mm512_add_ps(_mm512_set1_ps(1.0f), exp16(_mm512_sub_ps(_mm512_setzero_ps(), y)));
    __m512 r = _mm512_rcp14_ps(d);
    r = _mm512_mul_ps(r, _mm512_fnmadd_ps(d, r, _mm512_set1_ps(2.0f)));
    // d = +inf: the Newton step is 0 * NaN there; 1 / inf is 0.
    r = _mm512_mask_blend_ps(_mm512_cmp_ps_mask(d, _mm512_set1_ps(__builtin_huge_valf()), _CMP_EQ_OQ), r, _mm512_setzero_ps());
    return _mm512_mul_ps(y, r);
}

// An input vector as the convolution sees it: after the ReLU before it, where there is one.
template <bool Relu>
inline __m512 input16(__mmask16 mask, const float *p)
{
    const __m512 v = _mm512_maskz_loadu_ps(mask, p);
    return Relu ? _mm512_max_ps(_mm512_setzero_ps(), v) : v; // max returns its second operand for a NaN: NaN stays
}

// A tile: kPixels outputs of one row x kBlocks blocks of 16 channels, 8 accumulators in registers
// (independent FMA chains, enough to hide the latency). Each tap then reads kPixels runs of 32
// contiguous channels, where one block per pass over the row reads a fraction of every pixel's
// cache lines (measured 2x slower). The general path: borders, other kernels and strides.
constexpr int kPixels = 4, kBlocks = 2, kGroup = 16 * kBlocks;

// acc[p][q] = block q's bias, for the P outputs of a tile.
template <int P>
__attribute__((always_inline)) inline void startTile(__m512 (&acc)[P][kBlocks], const float *bias, const __mmask16 *masks)
{
#pragma GCC unroll 2
    for (int q = 0; q < kBlocks; ++q) {
        const __m512 b = _mm512_maskz_loadu_ps(masks[q], bias + 16 * q);
#pragma GCC unroll 8
        for (int p = 0; p < P; ++p)
            acc[p][q] = b;
    }
}

// The first n of a tile's P outputs stored at o (one output every C floats), through the Swish
// where s.silu, and added into rowSum (before the Swish) where it is not null.
template <int P>
__attribute__((always_inline)) inline void storeTile(const __m512 (&acc)[P][kBlocks], const DepthwiseShape &s, const __mmask16 *masks,
                                                     float *o, __m512 *rowSum, std::int64_t n)
{
#pragma GCC unroll 8
    for (int p = 0; p < P; ++p)
        if (p < n)
#pragma GCC unroll 2
            for (int q = 0; q < kBlocks; ++q) {
                _mm512_mask_storeu_ps(o + p * s.channels + 16 * q, masks[q], s.silu ? silu16(acc[p][q]) : acc[p][q]);
                if (rowSum)
                    rowSum[q] = _mm512_add_ps(rowSum[q], acc[p][q]);
            }
}

// Outputs wo0 .. wo0 + n - 1 (n <= kPixels) of one row, for the channels c0 .. c0 + kGroup - 1
// (masks[q]: which of block q's exist). Unchecked: n == kPixels and every tap lies inside the
// frame horizontally. The taps are summed in the order dt, i, j, as run() sums them.
template <bool Checked, bool Relu>
inline void tile(const DepthwiseShape &s, const Row &r, const float *x, const float *taps, const float *bias, const __mmask16 *masks,
                 float *o, __m512 *rowSum, std::int64_t wo0, std::int64_t n, std::int64_t c0)
{
    // Local copies: the compiler would otherwise reload them from `s` for every tap.
    const std::int64_t C = s.channels, W = s.width, H = s.height, kh = s.kh, kw = s.kw, pt = s.kt / 2, sw = s.strideW;
    const std::int64_t w0 = wo0 * sw - s.padW;
    __m512 acc[kPixels][kBlocks];
    startTile(acc, bias + c0, masks);
    for (std::int64_t dt = r.dtLo; dt <= r.dtHi; ++dt)
        for (std::int64_t i = r.iLo; i < r.iHi; ++i) {
            const float *xr = x + ((r.f + dt) * H + r.h0 + i) * W * C + c0;
            const float *tr = taps + ((dt + pt) * kh + i) * kw * C + c0;
            for (std::int64_t j = 0; j < kw; ++j) {
                __m512 w[kBlocks];
#pragma GCC unroll 2
                for (int q = 0; q < kBlocks; ++q)
                    w[q] = _mm512_maskz_loadu_ps(masks[q], tr + j * C + 16 * q);
#pragma GCC unroll 4
                for (int p = 0; p < kPixels; ++p) {
                    const std::int64_t wi = w0 + j + p * sw;
                    if (Checked && (p >= n || wi < 0 || wi >= W))
                        continue;
                    const float *xp = xr + wi * C;
#pragma GCC unroll 2
                    for (int q = 0; q < kBlocks; ++q)
                        acc[p][q] = _mm512_fmadd_ps(input16<Relu>(masks[q], xp + 16 * q), w[q], acc[p][q]);
                }
            }
        }
    storeTile(acc, s, masks, o + wo0 * C + c0, rowSum, Checked ? n : kPixels);
}

// The interior fast path for X3D's kernels (kw = 3, horizontal stride 1 or 2): 8 outputs of one
// row x 2 blocks of 16 channels, 16 accumulators, and each input pixel loaded once per kernel row
// and multiplied into every output it reaches (up to 3 of the 8), where tile() loads it once per
// output: for stride 1, 26 loads per 48 multiply-adds instead of 10 per 8.
constexpr int kRun = 8; // and kBlocks blocks of channels, as tile()

template <int S, bool Relu>
inline void run(const DepthwiseShape &s, const Row &r, const float *x, const float *taps, const float *bias, const __mmask16 *masks,
                float *o, __m512 *rowSum, std::int64_t wo0, std::int64_t c0)
{
    constexpr int K = 3, Span = (kRun - 1) * S + K; // input pixels the 8 outputs read in one kernel row
    const std::int64_t C = s.channels, W = s.width, H = s.height, kh = s.kh, pt = s.kt / 2;
    __m512 acc[kRun][kBlocks];
    startTile(acc, bias + c0, masks);
    for (std::int64_t dt = r.dtLo; dt <= r.dtHi; ++dt)
        for (std::int64_t i = r.iLo; i < r.iHi; ++i) {
            const float *xr = x + ((r.f + dt) * H + r.h0 + i) * W * C + (wo0 * S - s.padW) * C + c0;
            const float *tr = taps + ((dt + pt) * kh + i) * K * C + c0;
            __m512 w[K][kBlocks];
#pragma GCC unroll 3
            for (int j = 0; j < K; ++j)
#pragma GCC unroll 2
                for (int q = 0; q < kBlocks; ++q)
                    w[j][q] = _mm512_maskz_loadu_ps(masks[q], tr + j * C + 16 * q);
#pragma GCC unroll 32
            for (int k = 0; k < Span; ++k)
#pragma GCC unroll 2
                for (int q = 0; q < kBlocks; ++q) {
                    const __m512 v = input16<Relu>(masks[q], xr + k * C + 16 * q);
#pragma GCC unroll 8
                    for (int u = 0; u < kRun; ++u) {
                        const int j = k - u * S; // the tap through which input k reaches output u
                        if (j >= 0 && j < K)
                            acc[u][q] = _mm512_fmadd_ps(v, w[j][q], acc[u][q]);
                    }
                }
        }
    storeTile(acc, s, masks, o + wo0 * C + c0, rowSum, kRun);
}

template <bool Relu>
void rows(const DepthwiseShape &s, const float *x, const float *taps, const float *bias, float *out, float *sums, std::int64_t begin,
          std::int64_t end)
{
    const std::int64_t C = s.channels, Ho = s.outHeight(), Wo = s.outWidth(), pt = s.kt / 2;
    // Outputs [woLo, woHi) have all their taps inside the frame horizontally.
    const std::int64_t woLo = smaller(Wo, (s.padW + s.strideW - 1) / s.strideW);
    const std::int64_t woHi = larger(woLo, smaller(Wo, s.width - s.kw + s.padW < 0 ? 0 : (s.width - s.kw + s.padW) / s.strideW + 1));
    const bool fast = s.kw == 3 && (s.strideW == 1 || s.strideW == 2);
    for (std::int64_t row = begin; row < end; ++row) {
        Row r;
        const std::int64_t t = row % s.frames, ho = (row / s.frames) % Ho;
        r.f = row / (s.frames * Ho) * s.frames + t;
        r.dtLo = larger(-pt, -t);
        r.dtHi = smaller(pt, s.frames - 1 - t);
        r.h0 = ho * s.strideH - s.padH;
        r.iLo = larger(0, -r.h0);
        r.iHi = smaller(s.kh, s.height - r.h0);
        float *o = out + (r.f * Ho + ho) * Wo * C;
        for (std::int64_t c0 = 0; c0 < C; c0 += kGroup) {
            __mmask16 masks[kBlocks];
            for (int q = 0; q < kBlocks; ++q) {
                const std::int64_t live = C - c0 - 16 * q;
                masks[q] = live >= 16 ? __mmask16(0xFFFF) : live <= 0 ? __mmask16(0) : __mmask16((1u << live) - 1);
            }
            __m512 rowSum[kBlocks] = {_mm512_setzero_ps(), _mm512_setzero_ps()};
            __m512 *sum = sums ? rowSum : nullptr;
            std::int64_t wo = 0;
            while (wo < Wo) {
                if (fast && wo >= woLo && wo + kRun <= woHi) {
                    if (s.strideW == 1)
                        run<1, Relu>(s, r, x, taps, bias, masks, o, sum, wo, c0);
                    else
                        run<2, Relu>(s, r, x, taps, bias, masks, o, sum, wo, c0);
                    wo += kRun;
                    continue;
                }
                std::int64_t n = smaller(kPixels, Wo - wo);
                if (wo < woLo)
                    n = smaller(n, woLo - wo); // back on the fast path where the interior starts
                if (n == kPixels && wo >= woLo && wo + n <= woHi)
                    tile<false, Relu>(s, r, x, taps, bias, masks, o, sum, wo, n, c0);
                else
                    tile<true, Relu>(s, r, x, taps, bias, masks, o, sum, wo, n, c0);
                wo += n;
            }
            if (sums)
                for (int q = 0; q < kBlocks; ++q)
                    _mm512_mask_storeu_ps(sums + (r.f * Ho + ho) * C + c0 + 16 * q, masks[q], rowSum[q]);
        }
    }
}

} // namespace

void depthwiseRowsAvx512(const DepthwiseShape &s, const float *x, const float *taps, const float *bias, float *out, float *sums,
                         std::int64_t begin, std::int64_t end)
{
    if (s.reluInput)
        rows<true>(s, x, taps, bias, out, sums, begin, end);
    else
        rows<false>(s, x, taps, bias, out, sums, begin, end);
}

void scaleSiluAvx512(const float *x, const float *scale, std::int64_t pixels, std::int64_t channels, float *out)
{
    for (std::int64_t p = 0; p < pixels; ++p)
        for (std::int64_t c0 = 0; c0 < channels; c0 += 16) {
            const __mmask16 mask = channels - c0 >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << (channels - c0)) - 1);
            const __m512 v = _mm512_mul_ps(_mm512_maskz_loadu_ps(mask, x + p * channels + c0), _mm512_maskz_loadu_ps(mask, scale + c0));
            _mm512_mask_storeu_ps(out + p * channels + c0, mask, silu16(v));
        }
}

} // namespace xtas::ml::x3dkernels
