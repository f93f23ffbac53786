#include "ml/asformernet.h"

#include <cmath>

namespace xtas::ml {

namespace F = torch::nn::functional;

namespace {
torch::nn::Conv1d pointwise(int in, int out) { return torch::nn::Conv1d(torch::nn::Conv1dOptions(in, out, 1)); }
} // namespace

torch::Tensor maskedInstanceNorm(const torch::Tensor &x, const torch::Tensor &mask)
{
    const torch::Tensor frames = mask.sum(2, true).clamp_min(1.0);
    const torch::Tensor mean = (x * mask).sum(2, true) / frames;
    const torch::Tensor centred = (x - mean) * mask;
    const torch::Tensor variance = (centred * centred).sum(2, true) / frames;
    return centred / torch::sqrt(variance + 1e-5);
}

WindowAttentionImpl::WindowAttentionImpl(int maps, int block) : m_block(block)
{
    // r1 = r2 = 2: queries, keys and values in maps / 2 channels.
    m_query = register_module("query", pointwise(maps, maps / 2));
    m_key = register_module("key", pointwise(maps, maps / 2));
    m_value = register_module("value", pointwise(maps, maps / 2));
    m_out = register_module("conv_out", pointwise(maps / 2, maps));
    // The release's window mask, built by the same loop: it sets the columns i .. i + block - 1
    // of every row, so each query of a block sees the same 2 x block - 1 keys (the last column of
    // the window stays masked when block > 1). Kept as released; not a parameter or buffer, so
    // bundles hold only weights.
    const int half = block / 2;
    m_window = torch::zeros({1, block, block + 2 * half});
    for (int i = 0; i < block; ++i)
        m_window.slice(2, i, i + block).fill_(1.0f);
}

torch::Tensor WindowAttentionImpl::forward(const torch::Tensor &x, const torch::Tensor &values, const torch::Tensor &mask)
{
    const std::int64_t B = x.size(0), T = x.size(2), block = m_block, half = block / 2, window = block + 2 * half;
    const std::int64_t blocks = (T + block - 1) / block, pad = blocks * block - T;
    const torch::Tensor q = m_query(x);
    // Keys and values are 0 past a video's end, as the release's zero padding makes them.
    const torch::Tensor k = m_key(x) * mask;
    const torch::Tensor v = m_value(values) * mask;
    const std::int64_t c = q.size(1);

    // Queries in blocks: (B x blocks, c, block).
    const torch::Tensor qb = F::pad(q, F::PadFuncOptions({0, pad})).reshape({B, c, blocks, block}).permute({0, 2, 1, 3}).reshape({B * blocks, c, block});
    // Keys, values and the frame mask in windows of block + 2 x half starting every block frames.
    const auto windows = [&](const torch::Tensor &t) {
        return F::pad(t, F::PadFuncOptions({half, pad + half})).unfold(2, window, block).permute({0, 2, 1, 3}).reshape({B * blocks, t.size(1), window});
    };
    const torch::Tensor kw = windows(k), vw = windows(v);
    const torch::Tensor finalMask = m_window.to(x.device(), x.scalar_type()) * windows(mask); // (B x blocks, block, window)

    torch::Tensor attention = torch::bmm(qb.transpose(1, 2), kw) / std::sqrt(double(c));
    attention = torch::softmax(attention + torch::log(finalMask + 1e-6), -1) * finalMask;
    const torch::Tensor out = m_out(torch::relu(torch::bmm(vw, attention.transpose(1, 2)))); // (B x blocks, maps, block)
    const std::int64_t maps = out.size(1);
    return out.reshape({B, blocks, maps, block}).permute({0, 2, 1, 3}).reshape({B, maps, blocks * block}).slice(2, 0, T) * mask;
}

AttentionModuleImpl::AttentionModuleImpl(int maps, int dilation, double alpha, double dropout) : m_alpha(alpha)
{
    m_feedForward = register_module("feed_forward", torch::nn::Conv1d(torch::nn::Conv1dOptions(maps, maps, 3).dilation(dilation).padding(dilation)));
    m_attention = register_module("attention", WindowAttention(maps, dilation));
    m_pointwise = register_module("conv_1x1", pointwise(maps, maps));
    m_dropout = register_module("dropout", torch::nn::Dropout(dropout));
}

torch::Tensor AttentionModuleImpl::forward(const torch::Tensor &x, const torch::Tensor &encoderFeatures, const torch::Tensor &mask)
{
    torch::Tensor out = torch::relu(m_feedForward(x));
    const torch::Tensor normed = maskedInstanceNorm(out, mask);
    out = m_alpha * m_attention(normed, encoderFeatures.defined() ? encoderFeatures : normed, mask) + out;
    out = m_dropout(m_pointwise(out));
    return (x + out) * mask;
}

AttentionStageImpl::AttentionStageImpl(int inputs, int maps, int classes, int layers, double alpha, double dropout)
{
    m_in = register_module("conv_in", pointwise(inputs, maps));
    for (int i = 0; i < layers; ++i)
        m_layers.push_back(register_module("layer" + std::to_string(i), AttentionModule(maps, 1 << i, alpha, dropout)));
    m_out = register_module("conv_out", pointwise(maps, classes));
}

std::pair<torch::Tensor, torch::Tensor> AttentionStageImpl::forward(const torch::Tensor &x, const torch::Tensor &encoderFeatures,
                                                                    const torch::Tensor &mask)
{
    torch::Tensor f = m_in(x) * mask;
    for (auto &layer : m_layers)
        f = layer(f, encoderFeatures, mask);
    return {m_out(f) * mask, f};
}

AsformerNetImpl::AsformerNetImpl(const ModelConfig &config) : m_channelMasking(config.channelMasking)
{
    m_encoder = register_module("encoder", AttentionStage(config.featureDim, config.featureMaps, config.classes, config.layersPG, 1.0, config.dropout));
    for (int s = 0; s + 1 < config.stages; ++s)
        m_decoders.push_back(register_module("decoder" + std::to_string(s),
                                             AttentionStage(config.classes, config.featureMaps, config.classes, config.layersR,
                                                            std::exp(-3.0 * s), config.dropout)));
}

std::vector<torch::Tensor> AsformerNetImpl::forward(const torch::Tensor &features, const torch::Tensor &mask)
{
    torch::Tensor x = features * mask;
    // Channel masking: Dropout2d over (B, D, 1, T) drops whole feature channels of a video.
    if (is_training() && m_channelMasking > 0)
        x = F::dropout2d(x.unsqueeze(2), F::Dropout2dFuncOptions().p(m_channelMasking).training(true)).squeeze(2);
    auto [logits, f] = m_encoder(x, torch::Tensor(), mask);
    std::vector<torch::Tensor> outputs{logits};
    for (auto &decoder : m_decoders) {
        std::tie(logits, f) = decoder(torch::softmax(logits, 1) * mask, f * mask, mask);
        outputs.push_back(logits);
    }
    return outputs;
}

} // namespace xtas::ml
