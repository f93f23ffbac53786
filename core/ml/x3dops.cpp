#include "ml/x3dops.h"

#include "ml/x3dkernels.h"

#include <QString>

#include <torch/library.h>
#include <ATen/ATen.h>
#include <ATen/Parallel.h>
#include <ATen/CPUGeneratorImpl.h>
#include <ATen/core/dispatch/Dispatcher.h>

#include <cmath>
#include <vector>

namespace xtas::ml {

namespace {

// The convolution's shape from its arguments, each checked (the message names the op).
x3dkernels::DepthwiseShape depthwiseShape(const char *op, const at::Tensor &x, const at::Tensor &taps, const at::Tensor &bias,
                                          std::int64_t frames, c10::IntArrayRef stride, c10::IntArrayRef padding)
{
    TORCH_CHECK(x.dim() == 4 && x.scalar_type() == at::kFloat, op, ": expected float32 frames (B*T, C, H, W), got ", x.sizes(), " ",
                x.scalar_type());
    const std::int64_t C = x.size(1);
    TORCH_CHECK(taps.dim() == 5 && taps.size(1) == C && taps.size(2) == 1 && taps.size(0) % 2 == 1 && taps.scalar_type() == at::kFloat,
                op, ": expected float32 taps (kt odd, ", C, ", 1, kh, kw), got ", taps.sizes());
    TORCH_CHECK(taps.size(3) >= 1 && taps.size(4) >= 1, op, ": expected a kernel of at least 1x1, got ", taps.sizes());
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

// The squeeze-excitation weights checked: w1 (R, C), b1 (R), w2 (C, R), b2 (C).
void checkExcitation(const at::Tensor &w1, const at::Tensor &b1, const at::Tensor &w2, const at::Tensor &b2, std::int64_t C)
{
    TORCH_CHECK(w1.dim() == 2 && w1.size(1) == C && w2.dim() == 2 && w2.size(0) == C && w2.size(1) == w1.size(0) && b1.dim() == 1
                    && b1.size(0) == w1.size(0) && b2.dim() == 1 && b2.size(0) == C,
                "xtas::depthwise3d_excite_silu: expected weights (R, ", C, ") and (", C, ", R) with biases (R) and (", C, "), got ",
                w1.sizes(), ", ", b1.sizes(), ", ", w2.sizes(), " and ", b2.sizes());
}

// The per-clip excitation scale from the clips' means (N / frames, C).
at::Tensor excitation(const at::Tensor &mean, const at::Tensor &w1, const at::Tensor &b1, const at::Tensor &w2, const at::Tensor &b2)
{
    return at::sigmoid(at::linear(at::relu(at::linear(mean, w1, b1)), w2, b2));
}

// --- From torch's own operations: any device, and CPUs without AVX-512 (where oneDNN's 2-D
// depthwise convolution beats plain loops). One depthwise conv2d per temporal tap, the outer taps
// added into the frames they reach, as tools/x3d_ops.py's reference.

at::Tensor depthwiseComposite(const x3dkernels::DepthwiseShape &s, const at::Tensor &x, const at::Tensor &taps, const at::Tensor &bias)
{
    const std::int64_t C = s.channels, T = s.frames, pad = s.kt / 2;
    const at::Tensor in = (s.reluInput ? at::relu(x) : x).contiguous(at::MemoryFormat::ChannelsLast);
    const std::vector<std::int64_t> stride{s.strideH, s.strideW}, padding{s.padH, s.padW}, dilation{1, 1};
    at::Tensor out = at::conv2d(in, taps[pad], bias, stride, padding, dilation, C).contiguous(at::MemoryFormat::ChannelsLast);
    const std::int64_t h = in.size(2), w = in.size(3), ho = out.size(2), wo = out.size(3);
    const at::Tensor clips = in.permute({0, 2, 3, 1}).reshape({-1, T, h, w, C});
    at::Tensor into = out.permute({0, 2, 3, 1}).view({-1, T, ho, wo, C}); // a view: the taps add into out
    for (std::int64_t k = 0; k < s.kt; ++k) {
        const std::int64_t d = k - pad; // output frame t reads input frame t + d
        if (d == 0 || std::abs(d) >= T)
            continue;
        const std::int64_t lo = std::max<std::int64_t>(0, -d), hi = std::min(T, T - d);
        const at::Tensor src = clips.slice(1, lo + d, hi + d).reshape({-1, h, w, C}).permute({0, 3, 1, 2});
        const at::Tensor y = at::conv2d(src, taps[k], {}, stride, padding, dilation, C);
        into.slice(1, lo, hi).add_(y.permute({0, 2, 3, 1}).reshape({-1, hi - lo, ho, wo, C}));
    }
    return s.silu ? at::silu(out) : out;
}

at::Tensor exciteComposite(const x3dkernels::DepthwiseShape &s, const at::Tensor &x, const at::Tensor &taps, const at::Tensor &bias,
                           const at::Tensor &w1, const at::Tensor &b1, const at::Tensor &w2, const at::Tensor &b2)
{
    const at::Tensor y = depthwiseComposite(s, x, taps, bias);
    const std::int64_t C = s.channels, ho = y.size(2), wo = y.size(3);
    const at::Tensor clips = y.permute({0, 2, 3, 1}).reshape({-1, s.frames * ho * wo, C});
    const at::Tensor z = (clips * excitation(clips.mean(1), w1, b1, w2, b2).unsqueeze(1)).view({-1, ho, wo, C}).permute({0, 3, 1, 2});
    return at::silu(z).contiguous(at::MemoryFormat::ChannelsLast);
}

// --- xtas's kernels (ml/x3dkernels.h), on torch's threads.

// The convolution into a new channels-last tensor; with the row sums (N * outHeight, C) into
// *sums when it is not null.
at::Tensor depthwiseKernel(const x3dkernels::DepthwiseShape &s, const at::Tensor &x, const at::Tensor &taps, const at::Tensor &bias,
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
        x3dkernels::depthwiseRowsAvx512(s, xp, wp, bp, op, sp, begin, end);
    });
    return out;
}

// xtas's kernels read the tensors' memory directly: all three on the CPU (anything else goes to
// torch's operations, which raise their own error for a mix of devices).
bool useKernels(const at::Tensor &x, const at::Tensor &taps, const at::Tensor &bias)
{
    return x.device().is_cpu() && taps.device().is_cpu() && bias.device().is_cpu() && x3dkernels::hasAvx512();
}

// xtas::depthwise3d: a depthwise kt x kh x kw convolution of each clip, over channels-last frames
// (B*T, C, H, W) with T = frames; taps (kt, C, 1, kh, kw), bias (C). Temporal stride 1 and zero
// padding kt / 2 at each clip's ends (the network's own padding there), spatial stride and padding
// as given; of relu(x) when relu_input, written as silu(y) when silu. With xtas's kernel one pass
// over memory instead of kt depthwise conv2d calls, kt - 1 additions, a ReLU and a Swish (README,
// Benchmarks).
at::Tensor depthwise3d(const at::Tensor &x, const at::Tensor &taps, const at::Tensor &bias, std::int64_t frames,
                       c10::IntArrayRef stride, c10::IntArrayRef padding, bool reluInput, bool silu)
{
    x3dkernels::DepthwiseShape s = depthwiseShape("xtas::depthwise3d", x, taps, bias, frames, stride, padding);
    s.reluInput = reluInput;
    s.silu = silu;
    return useKernels(x, taps, bias) ? depthwiseKernel(s, x, taps, bias, nullptr) : depthwiseComposite(s, x, taps, bias);
}

// xtas::depthwise3d_excite_silu: the same convolution (y), then squeeze-excitation and Swish:
// silu(y * sigmoid(w2 relu(w1 m + b1) + b2)), m the clip's mean of y over (T, H, W). xtas's kernel
// sums the rows as it writes them, so y is read once more, not three times.
at::Tensor depthwise3dExciteSilu(const at::Tensor &x, const at::Tensor &taps, const at::Tensor &bias, std::int64_t frames,
                                 c10::IntArrayRef stride, c10::IntArrayRef padding, bool reluInput, const at::Tensor &w1,
                                 const at::Tensor &b1, const at::Tensor &w2, const at::Tensor &b2)
{
    x3dkernels::DepthwiseShape s = depthwiseShape("xtas::depthwise3d_excite_silu", x, taps, bias, frames, stride, padding);
    s.reluInput = reluInput;
    checkExcitation(w1, b1, w2, b2, s.channels);
    if (!useKernels(x, taps, bias))
        return exciteComposite(s, x, taps, bias, w1, b1, w2, b2);
    at::Tensor sums;
    at::Tensor y = depthwiseKernel(s, x, taps, bias, &sums);
    const std::int64_t N = x.size(0), C = s.channels, Ho = s.outHeight(), pixels = Ho * s.outWidth();
    // Each clip's row sums added in double and rounded to float: the order of the additions cannot show.
    const at::Tensor mean = (sums.to(at::kDouble).view({N / frames, frames * Ho, C}).sum(1) / double(frames * pixels)).to(at::kFloat);
    const at::Tensor scale = excitation(mean, w1, b1, w2, b2).contiguous();
    const float *cp = scale.data_ptr<float>();
    float *yp = y.data_ptr<float>();
    at::parallel_for(0, N, 1, [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t f = begin; f < end; ++f)
            x3dkernels::scaleSiluAvx512(yp + f * pixels * C, cp + f / frames * C, pixels, C, yp + f * pixels * C);
    });
    return y;
}

} // namespace

void registerX3dOps() {} // referencing it keeps this file's registration in the program

Expected<double> x3dOpDifference(const X3dOpCase &c, unsigned seed)
{
    try {
        at::Generator gen = at::detail::createCPUGenerator(seed);
        const std::int64_t C = c.channels, R = std::max(1, c.channels / 4);
        const auto options = at::TensorOptions().dtype(at::kFloat);
        const at::Tensor x = at::randn({std::int64_t(c.clips) * c.frames, C, c.height, c.width}, gen, options).contiguous(at::MemoryFormat::ChannelsLast);
        const at::Tensor taps = at::randn({3, C, 1, 3, 3}, gen, options) * 0.3;
        const at::Tensor bias = at::randn({c.biasSize < 0 ? C : std::int64_t(c.biasSize)}, gen, options);
        const at::Tensor w1 = at::randn({R, C}, gen, options) * 0.3, b1 = at::randn({R}, gen, options);
        const at::Tensor w2 = at::randn({C, R}, gen, options) * 0.3, b2 = at::randn({C}, gen, options);
        const std::vector<std::int64_t> stride{c.stride, c.stride}, padding{1, 1};
        // The op first: a wrong argument is refused in its words.
        const at::Tensor got =
            c.excite ? c10::Dispatcher::singleton()
                           .findSchemaOrThrow("xtas::depthwise3d_excite_silu", "")
                           .typed<at::Tensor(const at::Tensor &, const at::Tensor &, const at::Tensor &, std::int64_t, c10::IntArrayRef,
                                             c10::IntArrayRef, bool, const at::Tensor &, const at::Tensor &, const at::Tensor &,
                                             const at::Tensor &)>()
                           .call(x, taps, bias, c.frames, stride, padding, c.reluInput, w1, b1, w2, b2)
                     : c10::Dispatcher::singleton()
                           .findSchemaOrThrow("xtas::depthwise3d", "")
                           .typed<at::Tensor(const at::Tensor &, const at::Tensor &, const at::Tensor &, std::int64_t, c10::IntArrayRef,
                                             c10::IntArrayRef, bool, bool)>()
                           .call(x, taps, bias, c.frames, stride, padding, c.reluInput, c.silu);
        x3dkernels::DepthwiseShape s = depthwiseShape("probe", x, taps, bias, c.frames, stride, padding);
        s.reluInput = c.reluInput;
        s.silu = c.silu && !c.excite; // the excitation's Swish is its own
        const at::Tensor want = c.excite ? exciteComposite(s, x, taps, bias, w1, b1, w2, b2) : depthwiseComposite(s, x, taps, bias);
        if (!got.sizes().equals(want.sizes()) || !got.is_contiguous(at::MemoryFormat::ChannelsLast))
            return makeError(QStringLiteral("the op returned a tensor of another shape or layout"));
        return ((got - want).abs().max() / want.abs().max()).item<double>();
    } catch (const std::exception &e) {
        return makeError(QString::fromUtf8(e.what()).section(QLatin1Char('\n'), 0, 0));
    }
}

} // namespace xtas::ml

TORCH_LIBRARY(xtas, m)
{
    // The schemas tools/x3d_ops.py defines for Python: the two must match.
    m.def("depthwise3d(Tensor x, Tensor taps, Tensor bias, int frames, int[2] stride, int[2] padding, bool relu_input, bool silu) -> Tensor");
    m.def("depthwise3d_excite_silu(Tensor x, Tensor taps, Tensor bias, int frames, int[2] stride, int[2] padding, bool relu_input, "
          "Tensor w1, Tensor b1, Tensor w2, Tensor b2) -> Tensor");
}

// Composite: the functions choose xtas's kernels (a CPU tensor, a CPU with AVX-512) or torch's own
// operations (any other device and CPU), so a frames export runs wherever torch does.
TORCH_LIBRARY_IMPL(xtas, CompositeExplicitAutograd, m)
{
    m.impl("depthwise3d", &xtas::ml::depthwise3d);
    m.impl("depthwise3d_excite_silu", &xtas::ml::depthwise3dExciteSilu);
}
