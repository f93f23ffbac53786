#include "ml/gemmconv.h"

#include <atomic>

namespace xtas::ml {

namespace {
std::atomic<bool> g_reference{false};

// The frame offset tap k reads, relative to the output frame.
std::int64_t tapOffset(int k, int dilation, bool causal)
{
    return std::int64_t(k - (causal ? 2 : 1)) * dilation;
}

// The output frames [first, last) for which tap k's input frame t + offset lies inside [0, T).
struct TapRange {
    std::int64_t first, last, offset;
    bool empty() const { return last <= first; }
};
TapRange tapRange(int k, int dilation, bool causal, std::int64_t T)
{
    const std::int64_t off = tapOffset(k, dilation, causal);
    return {std::max<std::int64_t>(0, -off), std::min<std::int64_t>(T, T - off), off};
}

// Every row o of the contiguous (O, T) block at `out` set to bias[o]: the bias broadcast that
// torch's copy_ from an expanded view writes, as plain stores instead of a strided iterator.
void fillRows(float *out, const torch::Tensor &bias, std::int64_t O, std::int64_t T)
{
    TORCH_CHECK(bias.dim() == 1 && bias.size(0) == O && bias.device().is_cpu() && bias.scalar_type() == torch::kFloat,
                "convolution: a float32 CPU bias of ", O, " values expected, got ", bias.sizes(), " ", bias.options());
    const torch::Tensor b = bias.contiguous();
    const float *v = b.data_ptr<float>();
    for (std::int64_t o = 0; o < b.numel(); ++o)
        std::fill_n(out + o * T, T, v[o]);
}

torch::Tensor referenceConv(const torch::Tensor &x, const torch::Tensor &weight, const torch::Tensor &bias, int dilation, bool causal)
{
    namespace F = torch::nn::functional;
    if (!causal)
        return F::conv1d(x, weight, F::Conv1dFuncOptions().bias(bias).padding(dilation).dilation(dilation));
    return F::conv1d(F::pad(x, F::PadFuncOptions({2 * dilation, 0})), weight, F::Conv1dFuncOptions().bias(bias).dilation(dilation));
}

class ShiftedGemmConv : public torch::autograd::Function<ShiftedGemmConv> {
public:
    static torch::Tensor forward(torch::autograd::AutogradContext *ctx, const torch::Tensor &x, const torch::Tensor &weight,
                                 const torch::Tensor &bias, int64_t dilation, bool causal)
    {
        const torch::Tensor xc = x.contiguous();
        const std::int64_t B = xc.size(0), T = xc.size(2), O = weight.size(0);
        const torch::Tensor taps = weight.permute({2, 0, 1}).contiguous(); // (3, O, C): one GEMM-ready matrix per tap
        // A fresh buffer, never a view of the bias: at B = T = 1 expand().contiguous() would
        // return the bias itself and the taps would add into the parameter.
        torch::Tensor out = torch::empty({B, O, T}, xc.options());
        for (std::int64_t b = 0; b < B; ++b)
            fillRows(out.data_ptr<float>() + b * O * T, bias, O, T);
        for (std::int64_t b = 0; b < B; ++b) {
            const torch::Tensor xb = xc[b];
            torch::Tensor ob = out[b];
            for (int k = 0; k < 3; ++k) {
                const TapRange r = tapRange(k, int(dilation), causal, T);
                if (!r.empty())
                    ob.slice(1, r.first, r.last).addmm_(taps[k], xb.slice(1, r.first + r.offset, r.last + r.offset));
            }
        }
        ctx->save_for_backward({xc, taps});
        ctx->saved_data["dilation"] = dilation;
        ctx->saved_data["causal"] = causal;
        return out;
    }

    static torch::autograd::variable_list backward(torch::autograd::AutogradContext *ctx, torch::autograd::variable_list grads)
    {
        TORCH_CHECK(!torch::GradMode::is_enabled(), "dilated convolution: no double backward (create_graph)");
        const torch::autograd::variable_list saved = ctx->get_saved_variables();
        const torch::Tensor &x = saved[0], &taps = saved[1];
        const int dilation = int(ctx->saved_data["dilation"].toInt());
        const bool causal = ctx->saved_data["causal"].toBool();
        const torch::Tensor g = grads[0].contiguous();
        const std::int64_t B = x.size(0), T = x.size(2);
        const bool wantX = ctx->needs_input_grad(0), wantW = ctx->needs_input_grad(1), wantB = ctx->needs_input_grad(2);
        // The tap at offset 0 reaches every frame: its products initialise the gradients (no
        // zero-fill pass over the input's gradient), the other taps add into them.
        const int centre = causal ? 2 : 1;
        torch::Tensor gradX = wantX ? torch::empty_like(x) : torch::Tensor();
        torch::Tensor gradTaps = wantW ? torch::empty_like(taps) : torch::Tensor();
        for (std::int64_t b = 0; b < B; ++b) {
            const torch::Tensor xb = x[b], gb = g[b];
            if (wantW && b == 0) {
                torch::Tensor gc = gradTaps[centre];
                torch::mm_out(gc, gb, xb.t());
            } else if (wantW) {
                gradTaps[centre].addmm_(gb, xb.t());
            }
            if (wantX) {
                torch::Tensor gxb = gradX[b];
                torch::mm_out(gxb, taps[centre].t(), gb);
            }
            for (int k = 0; k < 3; ++k) {
                const TapRange r = tapRange(k, dilation, causal, T);
                if (k == centre)
                    continue;
                if (wantW && b == 0)
                    gradTaps[k].zero_();
                if (r.empty())
                    continue;
                const torch::Tensor gOut = gb.slice(1, r.first, r.last);
                if (wantW)
                    gradTaps[k].addmm_(gOut, xb.slice(1, r.first + r.offset, r.last + r.offset).t());
                if (wantX)
                    gradX[b].slice(1, r.first + r.offset, r.last + r.offset).addmm_(taps[k].t(), gOut);
            }
        }
        return {gradX, wantW ? gradTaps.permute({1, 2, 0}).contiguous() : torch::Tensor(), wantB ? g.sum(std::vector<std::int64_t>{0, 2}) : torch::Tensor(),
                torch::Tensor(), torch::Tensor()};
    }
};
// bias + W x at batch 1: torch::addmm(bias.unsqueeze(1), W, x)'s arithmetic
// and its autograd formulas (AddmmBackward0 and the broadcast's sum), the same calls on the same
// strides, so the same bits; only the bias broadcast and its bookkeeping are cheaper.
class PointwiseGemm : public torch::autograd::Function<PointwiseGemm> {
public:
    static torch::Tensor forward(torch::autograd::AutogradContext *ctx, const torch::Tensor &x, const torch::Tensor &weight,
                                 const torch::Tensor &bias)
    {
        // x (1, C, T), weight (O, C, 1) and the output (1, O, T) are passed whole, so that no view
        // of the output reaches autograd: an in-place ReLU on it needs no CopySlices.
        const torch::Tensor x2 = x.squeeze(0), w2 = weight.squeeze(2);
        const std::int64_t O = w2.size(0), T = x2.size(1);
        torch::Tensor out = torch::empty({1, O, T}, x.options());
        fillRows(out.data_ptr<float>(), bias, O, T);
        out[0].addmm_(w2, x2); // what addmm does after copying its broadcast input into the result
        ctx->save_for_backward({x2, w2});
        return out;
    }

    static torch::autograd::variable_list backward(torch::autograd::AutogradContext *ctx, torch::autograd::variable_list grads)
    {
        TORCH_CHECK(!torch::GradMode::is_enabled(), "pointwise convolution: no double backward (create_graph)");
        const torch::autograd::variable_list saved = ctx->get_saved_variables();
        const torch::Tensor &x = saved[0], &w = saved[1], g = grads[0].squeeze(0);
        torch::Tensor gx, gw, gb;
        // torch's mm_mat2_backward and mm_mat1_backward, with their column-major special cases.
        if (ctx->needs_input_grad(0))
            gx = ((x.stride(0) == 1 && x.stride(1) == x.size(0)) ? g.t().mm(w).t() : w.t().mm(g)).unsqueeze(0);
        if (ctx->needs_input_grad(1))
            gw = ((w.stride(0) == 1 && w.stride(1) == w.size(0)) ? x.mm(g.t()).t() : g.mm(x.t())).unsqueeze(2);
        // at::sum_to onto the (O, 1) broadcast input: no reduction when T is already 1.
        if (ctx->needs_input_grad(2))
            gb = g.size(1) == 1 ? g.reshape({g.size(0)}) : g.sum(std::vector<std::int64_t>{1});
        return {gx, gw, gb};
    }
};
} // namespace

torch::Tensor pointwiseConv1d(const torch::Tensor &x, const torch::Tensor &weight, const torch::Tensor &bias)
{
    TORCH_CHECK(x.dim() == 3 && weight.dim() == 3 && weight.size(2) == 1 && x.size(1) == weight.size(1),
                "pointwise convolution: input (B, C, T) and weight (O, C, 1) expected");
    if (g_reference.load(std::memory_order_relaxed) || x.size(0) != 1 || !x.device().is_cpu())
        return torch::nn::functional::conv1d(x, weight, torch::nn::functional::Conv1dFuncOptions().bias(bias));
    if (x.scalar_type() != torch::kFloat || weight.scalar_type() != torch::kFloat || bias.scalar_type() != torch::kFloat)
        return torch::addmm(bias.unsqueeze(1), weight.squeeze(2), x.squeeze(0)).unsqueeze(0);
    return PointwiseGemm::apply(x, weight, bias);
}

torch::Tensor dilatedConv1d(const torch::Tensor &x, const torch::Tensor &weight, const torch::Tensor &bias, int dilation, bool causal)
{
    TORCH_CHECK(x.dim() == 3 && weight.dim() == 3 && weight.size(2) == 3 && x.size(1) == weight.size(1),
                "dilated convolution: input (B, C, T) and weight (O, C, 3) expected");
    const bool gemm = !g_reference.load(std::memory_order_relaxed) && x.device().is_cpu() && x.scalar_type() == torch::kFloat
                      && weight.scalar_type() == torch::kFloat && bias.scalar_type() == torch::kFloat && x.size(0) > 0
                      && x.size(2) > 0;
    if (!gemm)
        return referenceConv(x, weight, bias, dilation, causal);
    return ShiftedGemmConv::apply(x, weight, bias, int64_t(dilation), causal);
}

void setReferenceConvolutions(bool on)
{
    g_reference.store(on, std::memory_order_relaxed);
}

bool referenceConvolutions()
{
    return g_reference.load(std::memory_order_relaxed);
}

} // namespace xtas::ml
