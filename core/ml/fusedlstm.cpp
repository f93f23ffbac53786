#include "ml/fusedlstm.h"

#include <Eigen/Core>

#include <vector>

namespace xtas::ml {

namespace {

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMap = Eigen::Map<RowMatrix>;
using ConstRowMap = Eigen::Map<const RowMatrix>;
using ArrayMap = Eigen::Map<Eigen::ArrayXf>;
using ConstArrayMap = Eigen::Map<const Eigen::ArrayXf>;

// One direction's buffers, time-major so that a step's rows of the whole batch are contiguous.
struct Direction {
    bool reverse = false;
    torch::Tensor wIh, wHh;  // contiguous copies (or the parameters themselves)
    torch::Tensor gates;     // (T, B, 4H): input projections, then the activated gates i, f, g, o
    torch::Tensor cells;     // (T, B, H)
    torch::Tensor tanhCells; // (T, B, H)
    torch::Tensor hidden;    // (T, B, H)
};

Direction project(const torch::Tensor &xTimeMajor, const LstmDirectionWeights &w, bool reverse, std::int64_t T, std::int64_t B)
{
    Direction d;
    d.reverse = reverse;
    d.wIh = w.wIh.contiguous();
    d.wHh = w.wHh.contiguous();
    const std::int64_t H = d.wHh.size(1);
    // The input half of every gate for all frames at once: one large matrix product.
    d.gates = torch::addmm(w.bIh + w.bHh, xTimeMajor, d.wIh.t()).view({T, B, 4 * H}).contiguous();
    d.cells = torch::empty({T, B, H});
    d.tanhCells = torch::empty({T, B, H});
    d.hidden = torch::empty({T, B, H});
    return d;
}

// The recurrence: gates += h_prev W_hh^T, activations, c = f c_prev + i g, h = o tanh(c).
void recur(Direction &d)
{
    const std::int64_t T = d.gates.size(0), B = d.gates.size(1), H = d.wHh.size(1);
    const ConstRowMap w(d.wHh.data_ptr<float>(), 4 * H, H);
    const std::vector<float> zero(std::size_t(B * H), 0.0f);
    const float *hPrev = zero.data();
    const float *cPrev = zero.data();
    float *gates = d.gates.data_ptr<float>();
    float *cells = d.cells.data_ptr<float>();
    float *tanhCells = d.tanhCells.data_ptr<float>();
    float *hidden = d.hidden.data_ptr<float>();
    for (std::int64_t s = 0; s < T; ++s) {
        const std::int64_t t = d.reverse ? T - 1 - s : s;
        float *g = gates + t * B * 4 * H;
        RowMap(g, B, 4 * H).noalias() += ConstRowMap(hPrev, B, H) * w.transpose();
        float *c = cells + t * B * H;
        float *tc = tanhCells + t * B * H;
        float *h = hidden + t * B * H;
        for (std::int64_t b = 0; b < B; ++b) {
            float *gb = g + b * 4 * H;
            ArrayMap(gb, 2 * H) = ArrayMap(gb, 2 * H).logistic(); // i, f
            ArrayMap(gb + 2 * H, H) = ArrayMap(gb + 2 * H, H).tanh();
            ArrayMap(gb + 3 * H, H) = ArrayMap(gb + 3 * H, H).logistic();
            ArrayMap cb(c + b * H, H);
            cb = ArrayMap(gb + H, H) * ConstArrayMap(cPrev + b * H, H) + ArrayMap(gb, H) * ArrayMap(gb + 2 * H, H);
            ArrayMap(tc + b * H, H) = cb.tanh();
            ArrayMap(h + b * H, H) = ArrayMap(gb + 3 * H, H) * ArrayMap(tc + b * H, H);
        }
        hPrev = h;
        cPrev = c;
    }
}

// Backward through time: from the gradient of every hidden state (T, B, H) to the gradient of
// every gate's pre-activation (T, B, 4H), in the reverse of the order the recurrence ran.
torch::Tensor recurBackward(const Direction &d, const torch::Tensor &gradHidden)
{
    const std::int64_t T = d.gates.size(0), B = d.gates.size(1), H = d.wHh.size(1);
    const ConstRowMap w(d.wHh.data_ptr<float>(), 4 * H, H);
    torch::Tensor gradGates = torch::empty({T, B, 4 * H});
    const float *gates = d.gates.data_ptr<float>();
    const float *cells = d.cells.data_ptr<float>();
    const float *tanhCells = d.tanhCells.data_ptr<float>();
    const float *dHidden = gradHidden.data_ptr<float>();
    float *dGates = gradGates.data_ptr<float>();
    std::vector<float> dhNext(std::size_t(B * H), 0.0f), dcNext(std::size_t(B * H), 0.0f);
    for (std::int64_t s = T - 1; s >= 0; --s) {
        const std::int64_t t = d.reverse ? T - 1 - s : s;
        const float *cPrev = s > 0 ? cells + (d.reverse ? t + 1 : t - 1) * B * H : nullptr;
        float *dg = dGates + t * B * 4 * H;
        for (std::int64_t b = 0; b < B; ++b) {
            const float *gb = gates + (t * B + b) * 4 * H;
            const float *tcb = tanhCells + (t * B + b) * H;
            const float *dhb = dHidden + (t * B + b) * H;
            float *dgb = dg + b * 4 * H;
            float *dhn = dhNext.data() + b * H;
            float *dcn = dcNext.data() + b * H;
            for (std::int64_t j = 0; j < H; ++j) {
                const float i = gb[j], f = gb[H + j], g = gb[2 * H + j], o = gb[3 * H + j], tc = tcb[j];
                const float dh = dhb[j] + dhn[j];
                const float dc = dh * o * (1.0f - tc * tc) + dcn[j];
                const float cp = cPrev ? cPrev[b * H + j] : 0.0f;
                dgb[j] = dc * g * i * (1.0f - i);
                dgb[H + j] = dc * cp * f * (1.0f - f);
                dgb[2 * H + j] = dc * i * (1.0f - g * g);
                dgb[3 * H + j] = dh * tc * o * (1.0f - o);
                dcn[j] = dc * f;
            }
        }
        RowMap(dhNext.data(), B, H).noalias() = ConstRowMap(dg, B, 4 * H) * w;
    }
    return gradGates;
}

// Runs f(direction) for both directions, on two threads when torch has them.
template<typename F>
void bothDirections(F &&f)
{
    at::parallel_for(0, 2, 1, [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t k = begin; k < end; ++k)
            f(int(k));
    });
}

class FusedBiLstm : public torch::autograd::Function<FusedBiLstm> {
public:
    static torch::Tensor forward(torch::autograd::AutogradContext *ctx, const torch::Tensor &x, const torch::Tensor &wIhF,
                                 const torch::Tensor &wHhF, const torch::Tensor &bIhF, const torch::Tensor &bHhF,
                                 const torch::Tensor &wIhR, const torch::Tensor &wHhR, const torch::Tensor &bIhR,
                                 const torch::Tensor &bHhR)
    {
        const std::int64_t B = x.size(0), T = x.size(1), D = x.size(2);
        const torch::Tensor xTimeMajor = x.transpose(0, 1).reshape({T * B, D});
        Direction dirs[2] = {project(xTimeMajor, {wIhF, wHhF, bIhF, bHhF}, false, T, B),
                             project(xTimeMajor, {wIhR, wHhR, bIhR, bHhR}, true, T, B)};
        bothDirections([&](int k) { recur(dirs[k]); });
        ctx->saved_data["x"] = xTimeMajor.contiguous(); // made inside forward: no autograd history
        for (int k = 0; k < 2; ++k) {
            const std::string p = k == 0 ? "f_" : "r_";
            ctx->saved_data[p + "wIh"] = dirs[k].wIh;
            ctx->saved_data[p + "wHh"] = dirs[k].wHh;
            ctx->saved_data[p + "gates"] = dirs[k].gates;
            ctx->saved_data[p + "cells"] = dirs[k].cells;
            ctx->saved_data[p + "tanhCells"] = dirs[k].tanhCells;
            ctx->saved_data[p + "hidden"] = dirs[k].hidden;
        }
        ctx->saved_data["B"] = B;
        return torch::cat({dirs[0].hidden, dirs[1].hidden}, 2).transpose(0, 1).contiguous();
    }

    static torch::autograd::variable_list backward(torch::autograd::AutogradContext *ctx, torch::autograd::variable_list grads)
    {
        const torch::Tensor xTimeMajor = ctx->saved_data["x"].toTensor();
        const std::int64_t B = ctx->saved_data["B"].toInt();
        Direction dirs[2];
        for (int k = 0; k < 2; ++k) {
            const std::string p = k == 0 ? "f_" : "r_";
            dirs[k].reverse = k == 1;
            dirs[k].wIh = ctx->saved_data[p + "wIh"].toTensor();
            dirs[k].wHh = ctx->saved_data[p + "wHh"].toTensor();
            dirs[k].gates = ctx->saved_data[p + "gates"].toTensor();
            dirs[k].cells = ctx->saved_data[p + "cells"].toTensor();
            dirs[k].tanhCells = ctx->saved_data[p + "tanhCells"].toTensor();
            dirs[k].hidden = ctx->saved_data[p + "hidden"].toTensor();
        }
        const std::int64_t T = dirs[0].gates.size(0), H = dirs[0].wHh.size(1);
        const torch::Tensor gradOut = grads[0].transpose(0, 1); // (T, B, 2H)
        const torch::Tensor gradHidden[2] = {gradOut.slice(2, 0, H).contiguous(), gradOut.slice(2, H, 2 * H).contiguous()};
        torch::Tensor gradGates[2];
        bothDirections([&](int k) { gradGates[k] = recurBackward(dirs[k], gradHidden[k]); });

        torch::autograd::variable_list out(9);
        torch::Tensor gradX;
        for (int k = 0; k < 2; ++k) {
            const Direction &d = dirs[k];
            const torch::Tensor dG = gradGates[k].view({T * B, 4 * H});
            // The hidden state each step started from: zero at the direction's first frame.
            const torch::Tensor zero = torch::zeros({1, B, H});
            const torch::Tensor hPrev = d.reverse ? torch::cat({d.hidden.slice(0, 1, T), zero}) : torch::cat({zero, d.hidden.slice(0, 0, T - 1)});
            const torch::Tensor dBias = dG.sum(0);
            out[std::size_t(1 + 4 * k)] = dG.t().mm(xTimeMajor);
            out[std::size_t(2 + 4 * k)] = dG.t().mm(hPrev.reshape({T * B, H}));
            out[std::size_t(3 + 4 * k)] = dBias;
            out[std::size_t(4 + 4 * k)] = dBias.clone();
            if (ctx->needs_input_grad(0)) {
                const torch::Tensor g = dG.mm(d.wIh);
                gradX = gradX.defined() ? gradX + g : g;
            }
        }
        if (gradX.defined())
            out[0] = gradX.view({T, B, xTimeMajor.size(1)}).transpose(0, 1);
        return out;
    }
};

} // namespace

torch::Tensor fusedBidirectionalLstmLayer(const torch::Tensor &x, const LstmDirectionWeights &forward, const LstmDirectionWeights &reverse)
{
    TORCH_CHECK(x.dim() == 3 && x.size(1) > 0, "fused LSTM: input must be (B, T, D) with T > 0");
    TORCH_CHECK(x.device().is_cpu() && x.scalar_type() == torch::kFloat, "fused LSTM: input must be float32 on the CPU");
    return FusedBiLstm::apply(x, forward.wIh, forward.wHh, forward.bIh, forward.bHh, reverse.wIh, reverse.wHh, reverse.bIh, reverse.bHh);
}

} // namespace xtas::ml
