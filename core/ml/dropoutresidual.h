#pragma once
// The end of every MS-TCN layer in training, x + dropout(f), as one pass over the activations.
// With torch's masks it draws from torch's default CPU generator exactly what torch::dropout's
// bernoulli_ would, in the same order, so the masks, the outputs and the generator's state
// afterwards are the same bits; it only skips the per-element dispatch of torch's serial kernel,
// which costs several times the Mersenne Twister itself. With the fast masks it uses fastDropout's
// draws (torchutil.h). Either way the backward pass keeps the mask as bytes (or the 16-bit draws)
// instead of a float tensor. Internal to core/ml: includes torch.

#include <torch/torch.h>

namespace xtas::ml {

// x + dropout(f, p) in training for x and f of one shape, differentiable in both: the same bits as
// x + torch::dropout(f, p, true) (fastMasks false) or x + fastDropout(f, p) (true), which it
// computes instead for tensors that are not float32 on the CPU and for p outside (0, 1). Its
// backward pass is not itself differentiable (no double backward; training never needs one).
torch::Tensor residualDropout(const torch::Tensor &x, const torch::Tensor &f, double p, bool fastMasks);

// Whether torch's masks take the fused pass in this build (LibTorch without MKL, as Debian's);
// otherwise they take the composition.
bool replaysTorchMasks();

// The composition above for every input instead: the reference path, for tests and bench_engine.
void setReferenceDropout(bool on);

} // namespace xtas::ml
