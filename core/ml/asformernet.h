#pragma once
// ASFormer (Yi et al., BMVC 2021) as released in ChinaYi/ASFormer model.py, for Table 1's
// baselines (docs/method.md, Baselines). Internal to core/ml: includes torch.
//
// An encoder of L attention modules over the frame features, then decoders of L modules over the
// previous stage's softmax that take their attention values from the previous stage's features.
// Module i: f = (x + dropout(conv1x1(alpha * att(norm(relu(conv3_d(x)))) + relu(conv3_d(x))))) * mask
// with d = 2^i, att a sliding-window attention over blocks of d frames, alpha 1 in the encoder and
// exp(-3 s) in decoder s. Two things go beyond the release (which trains one video at a time) so a
// zero-padded batch gives the outputs of its videos one by one: the instance norm takes its
// statistics over the valid frames, and every projection is multiplied by the frame mask; with no
// padding both are the release's computation.

#include "ml/modelconfig.h"

#include <torch/torch.h>

#include <vector>

namespace xtas::ml {

// The release's sliding-window attention: queries in blocks of `block` frames, each block
// attending to itself and block/2 frames on either side.
class WindowAttentionImpl : public torch::nn::Module {
public:
    WindowAttentionImpl(int maps, int block);
    // Queries and keys from x (B, F, T), values from `values` (the same x in the encoder).
    torch::Tensor forward(const torch::Tensor &x, const torch::Tensor &values, const torch::Tensor &mask);

private:
    torch::nn::Conv1d m_query{nullptr}, m_key{nullptr}, m_value{nullptr}, m_out{nullptr};
    int m_block;
    torch::Tensor m_window; // (1, block, window): the release's window mask
};
TORCH_MODULE(WindowAttention);

class AttentionModuleImpl : public torch::nn::Module {
public:
    AttentionModuleImpl(int maps, int dilation, double alpha, double dropout);
    // `encoderFeatures`: the previous stage's features (decoders) or undefined (encoder).
    torch::Tensor forward(const torch::Tensor &x, const torch::Tensor &encoderFeatures, const torch::Tensor &mask);

private:
    torch::nn::Conv1d m_feedForward{nullptr}, m_pointwise{nullptr};
    WindowAttention m_attention{nullptr};
    torch::nn::Dropout m_dropout{nullptr};
    double m_alpha;
};
TORCH_MODULE(AttentionModule);

// The encoder (inputs: features) or a decoder (inputs: the previous stage's probabilities).
class AttentionStageImpl : public torch::nn::Module {
public:
    AttentionStageImpl(int inputs, int maps, int classes, int layers, double alpha, double dropout);
    // Returns the logits and the features after the last module.
    std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor &x, const torch::Tensor &encoderFeatures,
                                                    const torch::Tensor &mask);

private:
    torch::nn::Conv1d m_in{nullptr}, m_out{nullptr};
    std::vector<AttentionModule> m_layers;
};
TORCH_MODULE(AttentionStage);

class AsformerNetImpl : public torch::nn::Module {
public:
    explicit AsformerNetImpl(const ModelConfig &config);
    std::vector<torch::Tensor> forward(const torch::Tensor &features, const torch::Tensor &mask);

private:
    double m_channelMasking;
    AttentionStage m_encoder{nullptr};
    std::vector<AttentionStage> m_decoders;
};
TORCH_MODULE(AsformerNet);

// Instance norm over the frames where mask is 1 (no affine parameters, eps 1e-5, biased
// variance); 0 on the other frames.
torch::Tensor maskedInstanceNorm(const torch::Tensor &x, const torch::Tensor &mask);

} // namespace xtas::ml
