#include "ml/bilstmnet.h"

namespace xtas::ml {

BilstmNetImpl::BilstmNetImpl(const ModelConfig &config)
{
    auto options = torch::nn::LSTMOptions(config.featureDim, config.featureMaps).num_layers(config.layersPG).bidirectional(true).batch_first(true);
    if (config.layersPG > 1) // torch warns about dropout after a single (last) layer
        options.dropout(config.dropout);
    m_lstm = register_module("lstm", torch::nn::LSTM(options));
    m_dropout = register_module("dropout", torch::nn::Dropout(config.dropout));
    m_classifier = register_module("classifier", torch::nn::Linear(2 * config.featureMaps, config.classes));
}

std::vector<torch::Tensor> BilstmNetImpl::forward(const torch::Tensor &features, const torch::Tensor &mask)
{
    namespace rnn = torch::nn::utils::rnn;
    const std::int64_t T = features.size(2);
    const torch::Tensor x = (features * mask).transpose(1, 2); // (B, T, D)
    const torch::Tensor lengths = mask.sum({1, 2}).to(torch::kCPU, torch::kLong);
    torch::Tensor out;
    if (lengths.eq(T).all().item<bool>()) {
        out = std::get<0>(m_lstm->forward(x));
    } else {
        const rnn::PackedSequence packed = rnn::pack_padded_sequence(x, lengths, /*batch_first=*/true, /*enforce_sorted=*/false);
        out = std::get<0>(rnn::pad_packed_sequence(std::get<0>(m_lstm->forward_with_packed_input(packed)), true, 0.0, T));
    }
    const torch::Tensor logits = m_classifier(m_dropout(out)).transpose(1, 2); // (B, C, T)
    return {logits * mask};
}

} // namespace xtas::ml
