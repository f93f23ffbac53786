#include "ml/segmentationloss.h"

namespace xtas::ml {

torch::Tensor segmentationLoss(const std::vector<torch::Tensor> &stages, const torch::Tensor &targets,
                               const torch::Tensor &mask, const torch::Tensor &classWeights, const LossOptions &options)
{
    namespace F = torch::nn::functional;
    const auto B = targets.size(0);
    const auto C = stages.front().size(1);
    const torch::Tensor valid = targets.ne(-100);                                   // (B, T)
    const torch::Tensor safeTargets = targets.clamp_min(0);
    // Weight of each valid frame's target class, the denominator of torch's weighted mean.
    const torch::Tensor frameWeight = classWeights.index_select(0, safeTargets.flatten()).view_as(targets.to(torch::kFloat)) *
                                      valid.to(torch::kFloat);
    const torch::Tensor weightPerVideo = frameWeight.sum(1);                      // (B)
    const torch::Tensor transitions = mask.slice(2, 1).squeeze(1).sum(1) * double(C); // (B)
    torch::Tensor total = torch::zeros({}, stages.front().options());
    for (const torch::Tensor &logits : stages) {
        // Cross-entropy per frame, (B, T); padded frames give 0.
        const torch::Tensor ce = F::cross_entropy(logits, targets,
                                                  F::CrossEntropyFuncOptions()
                                                      .weight(classWeights)
                                                      .ignore_index(-100)
                                                      .label_smoothing(options.labelSmoothing)
                                                      .reduction(torch::kNone));
        const torch::Tensor cePerVideo = ce.sum(1) / weightPerVideo.clamp_min(1e-12);
        // Truncated MSE between log-probabilities of frame t and (detached) frame t-1.
        const torch::Tensor logp = torch::log_softmax(logits, 1);
        const torch::Tensor diff = logp.slice(2, 1) - logp.detach().slice(2, 0, -1);
        const torch::Tensor tmse = torch::clamp(diff * diff, 0.0, options.tau * options.tau) * mask.slice(2, 1);
        const torch::Tensor smoothPerVideo = tmse.sum({1, 2}) / transitions.clamp_min(1.0);
        total = total + (cePerVideo + options.smoothingWeight * smoothPerVideo).sum() / double(B);
    }
    return total;
}

} // namespace xtas::ml
