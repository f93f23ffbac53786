#include "ml/fusedlstm.h"

#include <Eigen/Core>

#include <algorithm>
#include <vector>

namespace xtas::ml {

namespace {

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMap = Eigen::Map<RowMatrix>;
using ConstRowMap = Eigen::Map<const RowMatrix>;
using ArrayMap = Eigen::Map<Eigen::ArrayXf>;
using ConstArrayMap = Eigen::Map<const Eigen::ArrayXf>;

// Frames whose input projections an inference pass computes at a time: enough for one large
// matrix product, few enough that a 100k-frame stream needs no (T, B, 4H) buffer.
constexpr std::int64_t kInferenceChunk = 1024;

// One step of one sequence: `gates` (4H) holds the input projection; it becomes the activated
// gates i, f, g, o, and c = f c_prev + i g, tc = tanh(c), h = o tc are written.
void activate(float *gates, const float *cPrev, float *c, float *tc, float *h, std::int64_t H)
{
    ArrayMap(gates, 2 * H) = ArrayMap(gates, 2 * H).logistic(); // i, f
    ArrayMap(gates + 2 * H, H) = ArrayMap(gates + 2 * H, H).tanh();
    ArrayMap(gates + 3 * H, H) = ArrayMap(gates + 3 * H, H).logistic();
    ArrayMap cell(c, H);
    cell = ArrayMap(gates + H, H) * ConstArrayMap(cPrev, H) + ArrayMap(gates, H) * ArrayMap(gates + 2 * H, H);
    ArrayMap(tc, H) = cell.tanh();
    ArrayMap(h, H) = ArrayMap(gates + 3 * H, H) * ArrayMap(tc, H);
}

// One direction of a training pass, time-major so that a step's rows of the whole batch are
// contiguous. Every buffer is allocated before the directions run in parallel: ATen operations
// must not run inside at::parallel_for.
struct Direction {
    bool reverse = false;
    torch::Tensor wIh, wHh;  // the parameters (contiguous)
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
    d.cells = torch::empty({T, B, H}, xTimeMajor.options());
    d.tanhCells = torch::empty({T, B, H}, xTimeMajor.options());
    d.hidden = torch::empty({T, B, H}, xTimeMajor.options());
    return d;
}

// The recurrence over the whole sequence: gates += h_prev W_hh^T, then activate().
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
        for (std::int64_t b = 0; b < B; ++b)
            activate(g + b * 4 * H, cPrev + b * H, c + b * H, tc + b * H, h + b * H, H);
        hPrev = h;
        cPrev = c;
    }
}

// Backward through time: from the gradient of every hidden state (T, B, H) to the gradient of
// every gate's pre-activation (`gradGates`, T x B x 4H), in the reverse of the recurrence's order.
void recurBackward(const Direction &d, const torch::Tensor &gradHidden, torch::Tensor &gradGates)
{
    const std::int64_t T = d.gates.size(0), B = d.gates.size(1), H = d.wHh.size(1);
    const ConstRowMap w(d.wHh.data_ptr<float>(), 4 * H, H);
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
        // Saved variables, not saved_data: an input changed in place before backward is an
        // error, and everything is released once backward has run.
        ctx->save_for_backward({x, dirs[0].wIh, dirs[0].wHh, dirs[1].wIh, dirs[1].wHh, dirs[0].gates, dirs[0].cells,
                                dirs[0].tanhCells, dirs[0].hidden, dirs[1].gates, dirs[1].cells, dirs[1].tanhCells, dirs[1].hidden});
        // A fresh (B, T, 2H) tensor, never a view (at batch 1 the transpose alone would be one).
        return torch::cat({dirs[0].hidden, dirs[1].hidden}, 2).transpose(0, 1).clone(at::MemoryFormat::Contiguous);
    }

    static torch::autograd::variable_list backward(torch::autograd::AutogradContext *ctx, torch::autograd::variable_list grads)
    {
        TORCH_CHECK(!torch::GradMode::is_enabled(), "fused LSTM: no double backward (create_graph)");
        const torch::autograd::variable_list saved = ctx->get_saved_variables();
        const torch::Tensor &x = saved[0];
        const std::int64_t B = x.size(0), T = x.size(1), D = x.size(2);
        const torch::Tensor xTimeMajor = x.transpose(0, 1).reshape({T * B, D});
        Direction dirs[2];
        for (int k = 0; k < 2; ++k) {
            dirs[k].reverse = k == 1;
            dirs[k].wIh = saved[std::size_t(1 + 2 * k)];
            dirs[k].wHh = saved[std::size_t(2 + 2 * k)];
            dirs[k].gates = saved[std::size_t(5 + 4 * k)];
            dirs[k].cells = saved[std::size_t(6 + 4 * k)];
            dirs[k].tanhCells = saved[std::size_t(7 + 4 * k)];
            dirs[k].hidden = saved[std::size_t(8 + 4 * k)];
        }
        const std::int64_t H = dirs[0].wHh.size(1);
        const torch::Tensor gradOut = grads[0].transpose(0, 1); // (T, B, 2H)
        const torch::Tensor gradHidden[2] = {gradOut.slice(2, 0, H).contiguous(), gradOut.slice(2, H, 2 * H).contiguous()};
        torch::Tensor gradGates[2] = {torch::empty({T, B, 4 * H}, x.options()), torch::empty({T, B, 4 * H}, x.options())};
        bothDirections([&](int k) { recurBackward(dirs[k], gradHidden[k], gradGates[k]); });

        torch::autograd::variable_list out(9);
        torch::Tensor gradX;
        for (int k = 0; k < 2; ++k) {
            const Direction &d = dirs[k];
            const torch::Tensor dG = gradGates[k].view({T * B, 4 * H});
            // The hidden state each step started from: zero at the direction's first frame.
            const torch::Tensor zero = torch::zeros({1, B, H}, x.options());
            const torch::Tensor hPrev = d.reverse ? torch::cat({d.hidden.slice(0, 1, T), zero}) : torch::cat({zero, d.hidden.slice(0, 0, T - 1)});
            // Frozen weights (a layer kept fixed in fine-tuning) need no gradient.
            const std::size_t w = std::size_t(1 + 4 * k); // this direction's wIh, wHh, bIh, bHh
            if (ctx->needs_input_grad(w))
                out[w] = dG.t().mm(xTimeMajor);
            if (ctx->needs_input_grad(w + 1))
                out[w + 1] = dG.t().mm(hPrev.reshape({T * B, H}));
            if (ctx->needs_input_grad(w + 2) || ctx->needs_input_grad(w + 3)) {
                const torch::Tensor dBias = dG.sum(0);
                out[w + 2] = dBias;
                out[w + 3] = dBias.clone();
            }
            if (ctx->needs_input_grad(0)) {
                const torch::Tensor g = dG.mm(d.wIh);
                gradX = gradX.defined() ? gradX + g : g;
            }
        }
        if (gradX.defined())
            out[0] = gradX.view({T, B, D}).transpose(0, 1);
        return out;
    }
};

// Without gradients: no per-frame buffers. Each direction projects kInferenceChunk frames at a
// time (in its own order) and writes its hidden states straight into its half of the output.
torch::Tensor inferenceLayer(const torch::Tensor &x, const LstmDirectionWeights &forward, const LstmDirectionWeights &reverse)
{
    const std::int64_t B = x.size(0), T = x.size(1), H = forward.wHh.size(1);
    const LstmDirectionWeights *weights[2] = {&forward, &reverse};
    const torch::Tensor wHh[2] = {forward.wHh.contiguous(), reverse.wHh.contiguous()};
    const torch::Tensor bias[2] = {forward.bIh + forward.bHh, reverse.bIh + reverse.bHh};
    const std::int64_t chunks = (T + kInferenceChunk - 1) / kInferenceChunk;
    torch::Tensor out = torch::empty({B, T, 2 * H}, x.options());
    float *o = out.data_ptr<float>();
    // Per direction: its state (h, c) carried from chunk to chunk, and scratch for one step.
    std::vector<float> state[2][2];
    for (auto &s : state)
        for (auto &v : s)
            v.assign(std::size_t(B * H), 0.0f);
    std::vector<float> scratch[2];
    for (auto &s : scratch)
        s.assign(std::size_t(B * 3 * H), 0.0f); // c, tanh(c), h of the step
    for (std::int64_t n = 0; n < chunks; ++n) {
        // Chunk n of each direction in its own order: the reverse one starts at the end.
        torch::Tensor gates[2];
        std::int64_t first[2], frames[2];
        for (int k = 0; k < 2; ++k) {
            const std::int64_t a = k == 0 ? n * kInferenceChunk : std::max<std::int64_t>(0, T - (n + 1) * kInferenceChunk);
            const std::int64_t b = k == 0 ? std::min(T, (n + 1) * kInferenceChunk) : T - n * kInferenceChunk;
            first[k] = a;
            frames[k] = b - a;
            const torch::Tensor xs = x.slice(1, a, b).transpose(0, 1).reshape({frames[k] * B, x.size(2)});
            gates[k] = torch::addmm(bias[k], xs, weights[k]->wIh.t()).view({frames[k], B, 4 * H}).contiguous();
        }
        bothDirections([&](int k) {
            const ConstRowMap w(wHh[k].data_ptr<float>(), 4 * H, H);
            float *g = gates[k].data_ptr<float>();
            std::vector<float> &h = state[k][0], &c = state[k][1];
            float *cNew = scratch[k].data(), *tc = cNew + B * H, *hNew = tc + B * H;
            for (std::int64_t s = 0; s < frames[k]; ++s) {
                const std::int64_t local = k == 0 ? s : frames[k] - 1 - s;
                float *gt = g + local * B * 4 * H;
                RowMap(gt, B, 4 * H).noalias() += ConstRowMap(h.data(), B, H) * w.transpose();
                for (std::int64_t b = 0; b < B; ++b) {
                    activate(gt + b * 4 * H, c.data() + b * H, cNew + b * H, tc + b * H, hNew + b * H, H);
                    std::copy(hNew + b * H, hNew + (b + 1) * H, o + (b * T + first[k] + local) * 2 * H + k * H);
                }
                std::copy(cNew, cNew + B * H, c.begin());
                std::copy(hNew, hNew + B * H, h.begin());
            }
        });
    }
    return out;
}

bool anyRequiresGrad(const torch::Tensor &x, const LstmDirectionWeights &f, const LstmDirectionWeights &r)
{
    for (const torch::Tensor *t : {&x, &f.wIh, &f.wHh, &f.bIh, &f.bHh, &r.wIh, &r.wHh, &r.bIh, &r.bHh})
        if (t->requires_grad())
            return true;
    return false;
}

} // namespace

torch::Tensor fusedBidirectionalLstmLayer(const torch::Tensor &x, const LstmDirectionWeights &forward, const LstmDirectionWeights &reverse)
{
    TORCH_CHECK(x.dim() == 3 && x.size(1) > 0, "fused LSTM: input must be (B, T, D) with T > 0");
    for (const torch::Tensor *t : {&x, &forward.wIh, &forward.wHh, &reverse.wIh, &reverse.wHh})
        TORCH_CHECK(t->device().is_cpu() && t->scalar_type() == torch::kFloat, "fused LSTM: input and weights must be float32 on the CPU");
    if (!torch::GradMode::is_enabled() || !anyRequiresGrad(x, forward, reverse))
        return inferenceLayer(x.contiguous(), forward, reverse);
    return FusedBiLstm::apply(x, forward.wIh, forward.wHh, forward.bIh, forward.bHh, reverse.wIh, reverse.wHh, reverse.bIh, reverse.bHh);
}

} // namespace xtas::ml
