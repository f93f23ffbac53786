#include "ml/x3dops.h"

#include "ml/x3dkernels.h"

#include <torch/library.h>
#include <ATen/ATen.h>
#include <ATen/Parallel.h>

namespace xtas::ml {

namespace {

// The convolution's shape from its arguments, each checked (the message names the op).
x3dkernels::DepthwiseShape depthwiseShape(const char *op, const at::Tensor &x, const at::Tensor &taps, const at::Tensor &bias,
                                          std::int64_t frames, c10::IntArrayRef stride, c10::IntArrayRef padding)
{
    TORCH_CHECK(x.dim() == 4 && x.scalar_type() == at::kFloat && x.device().is_cpu(), op,
                ": expected float32 CPU frames (B*T, C, H, W), got ", x.sizes(), " ", x.scalar_type());
    const std::int64_t C = x.size(1);
    TORCH_CHECK(taps.dim() == 5 && taps.size(1) == C && taps.size(2) == 1 && taps.size(0) % 2 == 1 && taps.scalar_type() == at::kFloat,
                op, ": expected float32 taps (kt odd, ", C, ", 1, kh, kw), got ", taps.sizes());
    TORCH_CHECK(bias.dim() == 1 && bias.size(0) == C && bias.scalar_type() == at::kFloat, op, ": expected a float32 bias of ", C,
                ", got ", bias.sizes());
    TORCH_CHECK(frames >= 1 && x.size(0) % frames == 0, op, ": ", x.size(0), " frames are not clips of ", frames);
    TORCH_CHECK(stride.size() == 2 && padding.size() == 2 && stride[0] >= 1 && stride[1] >= 1 && padding[0] >= 0 && padding[1] >= 0, op,
                ": expected a positive stride and padding of two each, got ", stride, " and ", padding);
    x3dkernels::DepthwiseShape s;
    s.frames = frames;
    s.height = x.size(2);
    s.width = x.size(3);
    s.channels = C;
    s.kt = taps.size(0);
    s.kh = taps.size(3);
    s.kw = taps.size(4);
    s.strideH = stride[0];
    s.strideW = stride[1];
    s.padH = padding[0];
    s.padW = padding[1];
    TORCH_CHECK(s.height + 2 * s.padH >= s.kh && s.width + 2 * s.padW >= s.kw, op, ": a ", s.kh, "x", s.kw, " kernel does not fit frames of ",
                s.height, "x", s.width, " with padding ", padding);
    return s;
}

// The convolution into a new channels-last tensor, on torch's threads; with the row sums
// (N * outHeight, C) into *sums when it is not null.
at::Tensor convolve(const x3dkernels::DepthwiseShape &s, const at::Tensor &x, const at::Tensor &taps, const at::Tensor &bias,
                    at::Tensor *sums)
{
    const std::int64_t N = x.size(0), C = s.channels, Ho = s.outHeight(), Wo = s.outWidth();
    const at::Tensor in = x.contiguous(at::MemoryFormat::ChannelsLast);
    const at::Tensor w = taps.select(2, 0).permute({0, 2, 3, 1}).contiguous(); // (kt, kh, kw, C): a tap's channels side by side
    const at::Tensor b = bias.contiguous();
    at::Tensor out = at::empty({N, C, Ho, Wo}, x.options().memory_format(at::MemoryFormat::ChannelsLast));
    float *sp = nullptr;
    if (sums) {
        *sums = at::empty({N * Ho, C}, x.options().memory_format(at::MemoryFormat::Contiguous));
        sp = sums->data_ptr<float>();
    }
    const float *xp = in.data_ptr<float>(), *wp = w.data_ptr<float>(), *bp = b.data_ptr<float>();
    float *op = out.data_ptr<float>();
    // Rows of about 32k multiply-adds per task.
    const std::int64_t grain = std::max<std::int64_t>(1, 32768 / std::max<std::int64_t>(1, Wo * C * s.kt * s.kh * s.kw));
    at::parallel_for(0, N * Ho, grain, [&](std::int64_t begin, std::int64_t end) {
        x3dkernels::depthwiseRows(s, xp, wp, bp, op, sp, begin, end);
    });
    return out;
}

// xtas::depthwise3d: a depthwise kt x kh x kw convolution of each clip, over channels-last frames
// (B*T, C, H, W) with T = frames; taps (kt, C, 1, kh, kw), bias (C). Temporal stride 1 and zero
// padding kt / 2 at each clip's ends (the network's own padding there), spatial stride and padding
// as given; of relu(x) when relu_input, written as silu(y) when silu. One pass over memory instead
// of kt depthwise conv2d calls, kt - 1 additions, a ReLU and a Swish (README, Benchmarks).
at::Tensor depthwise3d(const at::Tensor &x, const at::Tensor &taps, const at::Tensor &bias, std::int64_t frames,
                       c10::IntArrayRef stride, c10::IntArrayRef padding, bool reluInput, bool silu)
{
    x3dkernels::DepthwiseShape s = depthwiseShape("xtas::depthwise3d", x, taps, bias, frames, stride, padding);
    s.reluInput = reluInput;
    s.silu = silu;
    return convolve(s, x, taps, bias, nullptr);
}

// xtas::depthwise3d_excite_silu: the same convolution (y), then squeeze-excitation and Swish:
// silu(y * sigmoid(w2 relu(w1 m + b1) + b2)), m the clip's mean of y over (T, H, W). The
// convolution sums its rows as it writes them, so y is read once more, not three times.
at::Tensor depthwise3dExciteSilu(const at::Tensor &x, const at::Tensor &taps, const at::Tensor &bias, std::int64_t frames,
                                 c10::IntArrayRef stride, c10::IntArrayRef padding, bool reluInput, const at::Tensor &w1,
                                 const at::Tensor &b1, const at::Tensor &w2, const at::Tensor &b2)
{
    x3dkernels::DepthwiseShape s = depthwiseShape("xtas::depthwise3d_excite_silu", x, taps, bias, frames, stride, padding);
    s.reluInput = reluInput;
    const std::int64_t C = s.channels;
    TORCH_CHECK(w1.dim() == 2 && w1.size(1) == C && w2.dim() == 2 && w2.size(0) == C && w2.size(1) == w1.size(0) && b1.numel() == w1.size(0)
                    && b2.numel() == C,
                "xtas::depthwise3d_excite_silu: expected weights (R, ", C, ") and (", C, ", R) with biases, got ", w1.sizes(), " and ",
                w2.sizes());
    at::Tensor sums;
    at::Tensor y = convolve(s, x, taps, bias, &sums);
    const std::int64_t N = x.size(0), Ho = s.outHeight(), pixels = Ho * s.outWidth();
    // Each clip's sum in double, so the order of its rows cannot matter.
    const at::Tensor mean = (sums.to(at::kDouble).view({N / frames, frames * Ho, C}).sum(1) / double(frames * pixels)).to(at::kFloat);
    const at::Tensor scale = at::sigmoid(at::linear(at::relu(at::linear(mean, w1, b1)), w2, b2)).contiguous();
    const float *cp = scale.data_ptr<float>();
    float *yp = y.data_ptr<float>();
    at::parallel_for(0, N, 1, [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t f = begin; f < end; ++f)
            x3dkernels::scaleSilu(yp + f * pixels * C, cp + f / frames * C, pixels, C, yp + f * pixels * C);
    });
    return y;
}

} // namespace

void registerX3dOps() {} // referencing it keeps this file's registration in the program

} // namespace xtas::ml

TORCH_LIBRARY(xtas, m)
{
    // The schemas tools/x3d_ops.py defines for Python: the two must match.
    m.def("depthwise3d(Tensor x, Tensor taps, Tensor bias, int frames, int[2] stride, int[2] padding, bool relu_input, bool silu) -> Tensor");
    m.def("depthwise3d_excite_silu(Tensor x, Tensor taps, Tensor bias, int frames, int[2] stride, int[2] padding, bool relu_input, "
          "Tensor w1, Tensor b1, Tensor w2, Tensor b2) -> Tensor");
}

TORCH_LIBRARY_IMPL(xtas, CPU, m)
{
    m.impl("depthwise3d", &xtas::ml::depthwise3d);
    m.impl("depthwise3d_excite_silu", &xtas::ml::depthwise3dExciteSilu);
}
