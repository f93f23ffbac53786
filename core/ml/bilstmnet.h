#pragma once
// The BiLSTM baseline of Table 1: a bidirectional LSTM over the frame features and a linear
// classifier per frame (docs/method.md, Baselines). Internal to core/ml: includes torch.
// Padded videos of a batch are packed, so each direction runs over a video's own frames and a
// padded batch gives the outputs of its videos one by one. Unpadded float32 input on the CPU (a
// training video at batch 1, a stream being predicted) goes through the fused recurrence of
// ml/fusedlstm.h instead of torch's LSTM: the same parameters and computation, several times
// faster, equal to torch's within float rounding (about 1e-7 relative), not bit for bit.

#include "ml/modelconfig.h"

#include <torch/torch.h>

#include <atomic>
#include <vector>

namespace xtas::ml {

class BilstmNetImpl : public torch::nn::Module {
public:
    explicit BilstmNetImpl(const ModelConfig &config);
    // features (B, D, T), mask (B, 1, T) of 0/1 with each video's frames first; one stage of
    // logits (B, C, T).
    std::vector<torch::Tensor> forward(const torch::Tensor &features, const torch::Tensor &mask);
    // Off: torch's LSTM everywhere (for the cross-check of the fused path and its benchmark).
    void setFusedRecurrence(bool on) { m_fused = on; }
    bool lastForwardWasFused() const { return m_lastFused.load(std::memory_order_relaxed); }

private:
    torch::Tensor fusedLstm(const torch::Tensor &x);

    bool m_fused = true;
    std::atomic<bool> m_lastFused{false}; // a test hook; forward may run on several threads
    torch::nn::LSTM m_lstm{nullptr};
    torch::nn::Dropout m_dropout{nullptr};
    torch::nn::Linear m_classifier{nullptr};
};
TORCH_MODULE(BilstmNet);

} // namespace xtas::ml
