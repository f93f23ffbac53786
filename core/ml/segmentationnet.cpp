#include "ml/segmentationnet.h"
#include "ml/dropoutresidual.h"
#include "ml/gemmconv.h"
#include "ml/torchutil.h"

namespace xtas::ml {

namespace {
// An undefined mask means "no padding": multiplying by a mask of ones would cost a pass over
// every layer's activations forward and another backward, for the same result.
torch::Tensor masked(const torch::Tensor &x, const torch::Tensor &mask)
{
    return mask.defined() ? x * mask : x;
}

torch::nn::Conv1d conv(int in, int out, int kernel, int dilation = 1)
{
    return torch::nn::Conv1d(torch::nn::Conv1dOptions(in, out, kernel).dilation(dilation).padding(dilation * (kernel / 2)));
}
} // namespace

DilatedConvImpl::DilatedConvImpl(int in, int out, int dilation, bool causal) : m_dilation(dilation), m_causal(causal)
{
    // The Conv1d is registered under the name the weights had before causal nets existed, by
    // forwarding its parameters: bundles stay loadable either way.
    auto options = torch::nn::Conv1dOptions(in, out, 3).dilation(dilation).padding(causal ? 0 : dilation);
    m_conv = torch::nn::Conv1d(options);
    register_parameter("weight", m_conv->weight);
    register_parameter("bias", m_conv->bias);
}

torch::Tensor DilatedConvImpl::forward(const torch::Tensor &x)
{
    return dilatedConv1d(x, m_conv->weight, m_conv->bias, m_dilation, m_causal);
}

DualDilatedLayerImpl::DualDilatedLayerImpl(int maps, int layer, int layers, double dropout, bool causal, bool fastMasks)
    : m_fastMasks(fastMasks)
{
    m_down = register_module("conv_dilated_1", DilatedConv(maps, maps, 1 << (layers - 1 - layer), causal));
    m_up = register_module("conv_dilated_2", DilatedConv(maps, maps, 1 << layer, causal));
    m_fusion = register_module("conv_fusion", conv(2 * maps, maps, 1));
    m_dropout = register_module("dropout", torch::nn::Dropout(dropout));
}

torch::Tensor DualDilatedLayerImpl::forward(const torch::Tensor &x, const torch::Tensor &mask)
{
    // In place: the convolutions' outputs are fresh tensors that nothing saved (the same bits and
    // gradient as torch::relu, without a new buffer per layer; off the float32 path the output
    // may be a view, which autograd handles with a copy).
    torch::Tensor f = pointwiseConv1d(torch::cat({m_down(x), m_up(x)}, 1), m_fusion->weight, m_fusion->bias);
    torch::relu_(f);
    return masked(is_training() ? residualDropout(x, f, m_dropout->options.p(), m_fastMasks) : x + f, mask);
}

DilatedResidualLayerImpl::DilatedResidualLayerImpl(int maps, int dilation, double dropout, bool causal, bool fastMasks)
    : m_fastMasks(fastMasks)
{
    m_dilated = register_module("conv_dilated", DilatedConv(maps, maps, dilation, causal));
    m_pointwise = register_module("conv_1x1", conv(maps, maps, 1));
    m_dropout = register_module("dropout", torch::nn::Dropout(dropout));
}

torch::Tensor DilatedResidualLayerImpl::forward(const torch::Tensor &x, const torch::Tensor &mask)
{
    torch::Tensor h = m_dilated(x);
    const torch::Tensor f = pointwiseConv1d(torch::relu_(h), m_pointwise->weight, m_pointwise->bias);
    return masked(is_training() ? residualDropout(x, f, m_dropout->options.p(), m_fastMasks) : x + f, mask);
}

StageImpl::StageImpl(int inputs, int maps, int classes, int layers, double dropout, bool dualDilated, bool causal, bool fastMasks)
{
    m_in = register_module("conv_in", conv(inputs, maps, 1));
    for (int i = 0; i < layers; ++i) {
        if (dualDilated)
            m_dual.push_back(register_module("layer" + std::to_string(i), DualDilatedLayer(maps, i, layers, dropout, causal, fastMasks)));
        else
            m_residual.push_back(register_module("layer" + std::to_string(i), DilatedResidualLayer(maps, 1 << i, dropout, causal, fastMasks)));
    }
    m_out = register_module("conv_out", conv(maps, classes, 1));
}

torch::Tensor StageImpl::forward(const torch::Tensor &x, const torch::Tensor &mask)
{
    torch::Tensor f = masked(pointwiseConv1d(x, m_in->weight, m_in->bias), mask);
    for (auto &layer : m_dual)
        f = layer(f, mask);
    for (auto &layer : m_residual)
        f = layer(f, mask);
    return masked(pointwiseConv1d(f, m_out->weight, m_out->bias), mask);
}

SegmentationNetImpl::SegmentationNetImpl(const ModelConfig &config) : m_config(config)
{
    if (config.arch == QLatin1String("asformer")) {
        m_asformer = register_module("asformer", AsformerNet(config));
        return;
    }
    if (config.arch == QLatin1String("bilstm")) {
        m_bilstm = register_module("bilstm", BilstmNet(config));
        return;
    }
    const bool plusPlus = config.arch == QLatin1String("mstcnpp");
    const bool fastMasks = config.dropoutMasks == QLatin1String("fast");
    m_stages.push_back(register_module("stage0", Stage(config.featureDim, config.featureMaps, config.classes,
                                                       config.layersPG, config.dropout, plusPlus, config.causal, fastMasks)));
    for (int s = 1; s < config.stages; ++s)
        m_stages.push_back(register_module("stage" + std::to_string(s),
                                           Stage(config.classes, config.featureMaps, config.classes, config.layersR,
                                                 config.dropout, false, config.causal, fastMasks)));
}

std::vector<torch::Tensor> SegmentationNetImpl::forward(const torch::Tensor &features, const torch::Tensor &mask)
{
    if (m_asformer)
        return m_asformer(features, mask);
    if (m_bilstm)
        return m_bilstm(features, mask);
    const torch::Tensor padding = (mask != 1).any().item<bool>() ? mask : torch::Tensor();
    std::vector<torch::Tensor> outputs;
    outputs.push_back(m_stages.front()(masked(features, padding), padding));
    for (std::size_t s = 1; s < m_stages.size(); ++s)
        outputs.push_back(m_stages[s](masked(torch::softmax(outputs.back(), 1), padding), padding));
    return outputs;
}

std::int64_t trainableParameters(const torch::nn::Module &module)
{
    std::int64_t n = 0;
    for (const auto &p : module.parameters())
        if (p.requires_grad())
            n += p.numel();
    return n;
}

} // namespace xtas::ml
