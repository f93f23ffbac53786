#pragma once
// SegmentationNet: MS-TCN++, MS-TCN and the single-stage TCN as one torch module
// (docs/method.md, Segmentation model), or one of the baselines ASFormer and BiLSTM behind the same
// interface (their weights under "asformer." and "bilstm."). Internal to core/ml: includes torch. Every layer output is multiplied by the frame
// mask, so a zero-padded batch gives the same outputs as each sequence alone.
// Inputs: features (B, D, T), mask (B, 1, T) of 0/1; output: the logits (B, C, T) of every stage.
// The stages and layers take an undefined mask for a batch without padding (all ones).
// A causal net pads its dilated convolutions with 2 x dilation zeros on the left and none on the
// right, so frame t sees frames t - 2d, t - d and t only.

#include "ml/asformernet.h"
#include "ml/bilstmnet.h"
#include "ml/modelconfig.h"

#include <torch/torch.h>

#include <vector>

namespace xtas::ml {

// A kernel-3 dilated convolution, centred (padding d on both sides) or causal (2d on the left).
class DilatedConvImpl : public torch::nn::Module {
public:
    DilatedConvImpl(int in, int out, int dilation, bool causal);
    torch::Tensor forward(const torch::Tensor &x);

private:
    torch::nn::Conv1d m_conv{nullptr};
    int m_dilation;
    bool m_causal;
};
TORCH_MODULE(DilatedConv);

// f = (f + dropout(relu(conv1x1(cat(conv3(f, 2^(L-1-i)), conv3(f, 2^i)))))) * mask
class DualDilatedLayerImpl : public torch::nn::Module {
public:
    DualDilatedLayerImpl(int maps, int layer, int layers, double dropout, bool causal, bool fastMasks = false);
    torch::Tensor forward(const torch::Tensor &x, const torch::Tensor &mask);

private:
    DilatedConv m_down{nullptr}, m_up{nullptr};
    torch::nn::Conv1d m_fusion{nullptr};
    torch::nn::Dropout m_dropout{nullptr};
    bool m_fastMasks = false; // ModelConfig::dropoutMasks == "fast"
};
TORCH_MODULE(DualDilatedLayer);

// f = (f + dropout(conv1x1(relu(conv3(f, dilation))))) * mask
class DilatedResidualLayerImpl : public torch::nn::Module {
public:
    DilatedResidualLayerImpl(int maps, int dilation, double dropout, bool causal, bool fastMasks = false);
    torch::Tensor forward(const torch::Tensor &x, const torch::Tensor &mask);

private:
    DilatedConv m_dilated{nullptr};
    torch::nn::Conv1d m_pointwise{nullptr};
    torch::nn::Dropout m_dropout{nullptr};
    bool m_fastMasks = false;
};
TORCH_MODULE(DilatedResidualLayer);

// One stage: conv1x1 in, layers, conv1x1 out. `dualDilated` selects the MS-TCN++ PG layers.
class StageImpl : public torch::nn::Module {
public:
    StageImpl(int inputs, int maps, int classes, int layers, double dropout, bool dualDilated, bool causal, bool fastMasks = false);
    torch::Tensor forward(const torch::Tensor &x, const torch::Tensor &mask);

private:
    torch::nn::Conv1d m_in{nullptr}, m_out{nullptr};
    std::vector<DualDilatedLayer> m_dual;
    std::vector<DilatedResidualLayer> m_residual;
};
TORCH_MODULE(Stage);

class SegmentationNetImpl : public torch::nn::Module {
public:
    explicit SegmentationNetImpl(const ModelConfig &config);
    std::vector<torch::Tensor> forward(const torch::Tensor &features, const torch::Tensor &mask);
    const ModelConfig &config() const { return m_config; }

private:
    ModelConfig m_config;
    std::vector<Stage> m_stages;
    AsformerNet m_asformer{nullptr};
    BilstmNet m_bilstm{nullptr};
};
TORCH_MODULE(SegmentationNet);

// Trainable parameters of a module.
std::int64_t trainableParameters(const torch::nn::Module &module);

} // namespace xtas::ml
