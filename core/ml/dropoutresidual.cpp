#include "ml/dropoutresidual.h"
#include "ml/torchmasks.h"
#include "ml/torchutil.h"

#include <ATen/CPUGeneratorImpl.h>
#include <ATen/Config.h>
#include <ATen/Parallel.h>

#include <algorithm>
#include <atomic>
#include <cmath>

namespace xtas::ml {

namespace {
std::atomic<bool> g_reference{false};

// Elements per task of at::parallel_for: a few pages of each operand.
constexpr std::int64_t kGrain = 1 << 15;

// torch::dropout on the CPU (LibTorch 1.13, without MKL): noise.bernoulli_(1 - p), a serial loop
// over the elements in order, each kept iff the low 53 bits of the generator's random64() (two
// engine draws, the first the high word) over 2^53 are below 1 - p; then noise.div_(1 - p) in float.
// Drawn here from a copy of the default generator's engine, which is handed back afterwards.
// test_ml::fusedDropoutResidualEqualsComposition checks the bits against torch::dropout itself.
torch::Tensor torchDropoutKeep(std::int64_t n, double p)
{
    torch::Tensor keep = torch::empty({n}, torch::kUInt8);
    static_assert(torchmasks::kStateWords == at::MERSENNE_STATE_N && torchmasks::kShift == at::MERSENNE_STATE_M
                      && torchmasks::kMatrixA == at::MATRIX_A && torchmasks::kUpperMask == at::UMASK && torchmasks::kLowerMask == at::LMASK,
                  "torchmasks.h mirrors at::mt19937");
    // An integer is below (1 - p) * 2^53 iff it is below the ceiling (exact in double).
    const auto below = std::uint64_t(std::ceil((1.0 - p) * double(std::uint64_t(1) << 53)));
    auto *generator = at::check_generator<at::CPUGeneratorImpl>(at::detail::getDefaultCPUGenerator());
    std::lock_guard<std::mutex> lock(generator->mutex_);
    at::mt19937 engine = generator->engine();
    at::mt19937_data_pod pod = engine.data();
    torchmasks::TwisterState state;
    std::copy(pod.state_.begin(), pod.state_.end(), state.words);
    state.left = pod.left_;
    state.next = pod.next_;
    torchmasks::keepBytes(state, below, keep.data_ptr<std::uint8_t>(), n);
    std::copy(state.words, state.words + torchmasks::kStateWords, pod.state_.begin());
    pod.left_ = state.left;
    pod.next_ = state.next;
    engine.set_data(pod);
    generator->set_engine(engine);
    return keep;
}

// out = a + b * (kept(i) ? scale : 0): dropout's mask value times f, then the add, in that order
// (the build does not contract it into an FMA: x86-64 baseline).
template <typename Kept>
void addMasked(const float *a, const float *b, Kept kept, float scale, float *out, std::int64_t n)
{
    at::parallel_for(0, n, kGrain, [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t i = begin; i < end; ++i) {
            const float m = kept(i) ? scale : 0.0f;
            out[i] = a[i] + b[i] * m;
        }
    });
}

// out = g * (kept(i) ? scale : 0): the multiply's backward pass with the same mask value.
template <typename Kept>
void scaleMasked(const float *g, Kept kept, float scale, float *out, std::int64_t n)
{
    at::parallel_for(0, n, kGrain, [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t i = begin; i < end; ++i)
            out[i] = g[i] * (kept(i) ? scale : 0.0f);
    });
}

// The saved mask: torch's as bytes (1 = kept), or the fast masks' 16-bit draws and threshold.
template <typename F>
void withMask(const torch::Tensor &mask, int keepBelow, F &&f)
{
    if (mask.scalar_type() == torch::kUInt8) {
        const std::uint8_t *k = mask.data_ptr<std::uint8_t>();
        f([k](std::int64_t i) { return k[i] != 0; });
    } else {
        const std::int16_t *u = mask.data_ptr<std::int16_t>();
        f([u, keepBelow](std::int64_t i) { return u[i] < keepBelow; });
    }
}

class ResidualDropout : public torch::autograd::Function<ResidualDropout> {
public:
    static torch::Tensor forward(torch::autograd::AutogradContext *ctx, const torch::Tensor &x, const torch::Tensor &f, double p, bool fastMasks)
    {
        const torch::Tensor xc = x.contiguous(), fc = f.contiguous();
        const std::int64_t n = fc.numel();
        torch::Tensor mask;
        int keepBelow = 0;
        float scale = 0;
        if (fastMasks) {
            const FastDropoutDraws draws = fastDropoutDraws(n, p, fc.device());
            mask = draws.u;
            keepBelow = draws.keepBelow;
            scale = float(1.0 / (1.0 - p)); // what mul_(1.0 / (1.0 - p)) makes of it in float
        } else {
            mask = torchDropoutKeep(n, p);
            scale = 1.0f / float(1.0 - p); // div_(1 - p) of a float 1
        }
        torch::Tensor out = torch::empty_like(fc);
        withMask(mask, keepBelow, [&](auto kept) { addMasked(xc.data_ptr<float>(), fc.data_ptr<float>(), kept, scale, out.data_ptr<float>(), n); });
        ctx->save_for_backward({mask});
        ctx->saved_data["keepBelow"] = std::int64_t(keepBelow);
        ctx->saved_data["scale"] = double(scale);
        return out;
    }

    static torch::autograd::variable_list backward(torch::autograd::AutogradContext *ctx, torch::autograd::variable_list grads)
    {
        const torch::Tensor mask = ctx->get_saved_variables()[0];
        const int keepBelow = int(ctx->saved_data["keepBelow"].toInt());
        const auto scale = float(ctx->saved_data["scale"].toDouble());
        const torch::Tensor g = grads[0].contiguous();
        torch::Tensor gf = torch::empty_like(g);
        withMask(mask, keepBelow, [&](auto kept) { scaleMasked(g.data_ptr<float>(), kept, scale, gf.data_ptr<float>(), g.numel()); });
        return {grads[0], gf, torch::Tensor(), torch::Tensor()};
    }
};
} // namespace

torch::Tensor residualDropout(const torch::Tensor &x, const torch::Tensor &f, double p, bool fastMasks)
{
    // Rates outside (0, 1) take the composition: torch's checks and torch's special cases (no
    // draws at p = 0 or 1) apply as they are.
    const bool fused = (fastMasks || replaysTorchMasks()) && p > 0 && p < 1 && f.numel() > 0 && !g_reference.load()
                       && x.device().is_cpu() && f.device().is_cpu() && x.scalar_type() == torch::kFloat
                       && f.scalar_type() == torch::kFloat && x.sizes() == f.sizes();
    if (!fused)
        return x + (fastMasks ? fastDropout(f, p) : torch::dropout(f, p, true));
    return ResidualDropout::apply(x, f, p, fastMasks);
}

// A LibTorch built with MKL draws bernoulli_ through MKL's generator instead, which this does not
// replay (Debian's is built without).
bool replaysTorchMasks() { return !AT_MKL_ENABLED(); }

void setReferenceDropout(bool on) { g_reference.store(on); }

} // namespace xtas::ml
