#pragma once
// One bidirectional LSTM layer over whole, unpadded sequences, with each direction's recurrence
// in one C++ loop and a hand-written backward through time. It computes what torch::nn::LSTM
// computes (gate order i, f, g, o; zero initial state; both biases; float32) but without the
// dozen autograd operations per frame and direction that leave torch's CPU LSTM waiting on
// dispatch at batch 1 (docs/method.md, Baselines). The two directions run in parallel when
// torch has more than one thread. Internal to core/ml: includes torch.

#include <torch/torch.h>

namespace xtas::ml {

// One direction's parameters as torch::nn::LSTM names them (weight_ih_l<k>[_reverse], ...):
// wIh (4H, D), wHh (4H, H), bIh and bHh (4H).
struct LstmDirectionWeights {
    torch::Tensor wIh, wHh, bIh, bHh;
};

// x (B, T, D) float32 on the CPU, every sequence T frames long. Returns (B, T, 2H): the forward
// direction's hidden states, then the reverse direction's, as a bidirectional torch LSTM layer
// with batch_first. Differentiable in x and in every weight.
torch::Tensor fusedBidirectionalLstmLayer(const torch::Tensor &x, const LstmDirectionWeights &forward,
                                          const LstmDirectionWeights &reverse);

} // namespace xtas::ml
