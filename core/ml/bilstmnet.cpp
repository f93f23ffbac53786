#include "ml/bilstmnet.h"

#include "ml/fusedlstm.h"

#include <string>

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
    bool fused = false;
    if (lengths.eq(T).all().item<bool>()) {
        const torch::Tensor w = m_lstm->all_weights().front(); // a copy: all_weights() is a temporary
        fused = m_fused && T > 0 && x.device().is_cpu() && x.scalar_type() == torch::kFloat && w.device().is_cpu() &&
                w.scalar_type() == torch::kFloat;
        out = fused ? fusedLstm(x) : std::get<0>(m_lstm->forward(x));
    } else {
        const rnn::PackedSequence packed = rnn::pack_padded_sequence(x, lengths, /*batch_first=*/true, /*enforce_sorted=*/false);
        out = std::get<0>(rnn::pad_packed_sequence(std::get<0>(m_lstm->forward_with_packed_input(packed)), true, 0.0, T));
    }
    m_lastFused.store(fused, std::memory_order_relaxed);
    const torch::Tensor logits = m_classifier(m_dropout(out)).transpose(1, 2); // (B, C, T)
    return {logits * mask};
}

torch::Tensor BilstmNetImpl::fusedLstm(const torch::Tensor &x)
{
    const auto &options = m_lstm->options;
    const auto parameters = m_lstm->named_parameters(/*recurse=*/false);
    torch::Tensor out = x;
    for (std::int64_t l = 0; l < options.num_layers(); ++l) {
        const auto direction = [&](const std::string &suffix) {
            const std::string k = std::to_string(l) + suffix;
            return LstmDirectionWeights{parameters["weight_ih_l" + k], parameters["weight_hh_l" + k], parameters["bias_ih_l" + k],
                                        parameters["bias_hh_l" + k]};
        };
        out = fusedBidirectionalLstmLayer(out, direction(""), direction("_reverse"));
        // As torch's LSTM: dropout on every layer's output but the last, in training.
        if (l + 1 < options.num_layers() && options.dropout() > 0 && is_training())
            out = torch::dropout(out, options.dropout(), true);
    }
    return out;
}

} // namespace xtas::ml
