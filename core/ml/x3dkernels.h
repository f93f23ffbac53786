#pragma once
// AVX-512 kernels for the X3D backbone exported with the frames in the batch (tools/framesinbatch.py),
// called by the TorchScript ops of ml/x3dops.cpp on a CPU that has AVX-512F; elsewhere those ops
// compute the same from torch's own operations. Plain C++ without torch headers, so that this one
// file is compiled for AVX-512 (as ml/torchmasks.h's copy is) and so that tests can check it
// against direct loops.
//
// Layout: frames channels-last, x[f][h][w][c], the f = clip * frames + t of (B*T, C, H, W).

#include <cstdint>

namespace xtas::ml::x3dkernels {

// A depthwise kt x kh x kw convolution over each clip's frames (with, optionally, the ReLU before
// it and the Swish after it: each pass over memory saved is worth more than the arithmetic):
// temporal stride 1 and zero padding kt / 2 (kt odd) at the clip's ends, spatial stride and zero
// padding as given, dilation 1.
struct DepthwiseShape {
    std::int64_t frames = 0;  // T, frames per clip (the total frame count is a multiple of it)
    std::int64_t height = 0, width = 0, channels = 0;
    std::int64_t kt = 0, kh = 0, kw = 0;
    std::int64_t strideH = 1, strideW = 1, padH = 0, padW = 0;
    bool reluInput = false; // convolve max(x, 0): the ReLU before X3D's depthwise convolution
    bool silu = false;      // write silu(y) = y * sigmoid(y): the Swish after it, where no SE sits between
    std::int64_t outHeight() const { return (height + 2 * padH - kh) / strideH + 1; }
    std::int64_t outWidth() const { return (width + 2 * padW - kw) / strideW + 1; }
};

// Whether this build has the AVX-512 copy and the CPU runs it. The functions below may only be
// called when it is true (in a build without them they abort).
bool hasAvx512();

// Output rows [begin, end) of out[f][ho][wo][c] = bias[c] + the sum over the taps of
// x * taps[dt][dh][dw][c] (taps in that order: kt x kh x kw x C; a NaN or infinity in x reaches
// every output it touches, through the ReLU too), the rows counted clip by clip, then ho, then t:
// row = (clip * outHeight + ho) * frames + t. In that order the frames' input rows one output row
// needs stay in the second-level cache while every frame of the clip reads them. Each output is
// summed by one call in a fixed order, so splitting the rows across threads does not change a
// bit. Where sums is not null, sums[f * outHeight + ho][c] = the sum over wo of out[f][ho][wo][c]
// before any Swish (what squeeze-excitation averages, without reading out again).
void depthwiseRowsAvx512(const DepthwiseShape &s, const float *x, const float *taps, const float *bias, float *out, float *sums,
                         std::int64_t begin, std::int64_t end);

// Squeeze-excitation's product and the Swish after it: out[p][c] = silu(x[p][c] * scale[c]) over
// `pixels` channels-last pixels (out may be x).
void scaleSiluAvx512(const float *x, const float *scale, std::int64_t pixels, std::int64_t channels, float *out);

} // namespace xtas::ml::x3dkernels
