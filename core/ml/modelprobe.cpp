#include "ml/dropoutresidual.h"
#include "ml/gemmconv.h"
#include "ml/segmentationloss.h"
#include "ml/segmentationnet.h"
#include "ml/torchutil.h"

#include "ml/modelprobe.h"

#include <QFile>

#include <chrono>

namespace xtas::probe {

qint64 instantiatedParameters(const ModelConfig &config)
{
    ml::SegmentationNet net(config);
    return ml::trainableParameters(*net);
}

std::vector<std::pair<int, int>> stageShapes(const ModelConfig &config, int frames)
{
    torch::InferenceMode guard;
    ml::SegmentationNet net(config);
    net->eval();
    std::vector<std::pair<int, int>> out;
    for (const torch::Tensor &t : net->forward(torch::randn({1, config.featureDim, frames}), torch::ones({1, 1, frames})))
        out.emplace_back(int(t.size(1)), int(t.size(2)));
    return out;
}

std::vector<FloatMatrix> lastStageLogits(const ModelConfig &config, std::uint64_t seed, const std::vector<FloatMatrix> &features,
                                         bool batched)
{
    torch::InferenceMode guard;
    torch::manual_seed(seed);
    ml::SegmentationNet net(config);
    net->eval();
    std::vector<FloatMatrix> out;
    if (!batched) {
        for (const FloatMatrix &f : features)
            out.push_back(ml::toMatrix(net->forward(ml::toTensor(f), torch::ones({1, 1, f.cols()})).back()));
        return out;
    }
    std::int64_t T = 0;
    for (const FloatMatrix &f : features)
        T = std::max<std::int64_t>(T, f.cols());
    const std::int64_t B = std::int64_t(features.size());
    torch::Tensor x = torch::zeros({B, config.featureDim, T});
    torch::Tensor mask = torch::zeros({B, 1, T});
    for (std::int64_t b = 0; b < B; ++b) {
        const std::int64_t t = features[std::size_t(b)].cols();
        x[b].slice(1, 0, t).copy_(ml::toTensor(features[std::size_t(b)]).squeeze(0));
        mask[b].slice(1, 0, t).fill_(1.0f);
    }
    const torch::Tensor last = net->forward(x, mask).back();
    for (std::int64_t b = 0; b < B; ++b)
        out.push_back(ml::toMatrix(last[b].slice(1, 0, features[std::size_t(b)].cols())));
    return out;
}

double loss(const std::vector<std::vector<FloatMatrix>> &videoStageLogits, const std::vector<FrameLabels> &targets,
            const std::vector<float> &classWeights, const TrainRecipe &recipe)
{
    torch::NoGradGuard guard;
    const std::int64_t B = std::int64_t(videoStageLogits.size());
    const std::size_t stages = videoStageLogits.front().size();
    const std::int64_t C = videoStageLogits.front().front().rows();
    std::int64_t T = 0;
    for (const FrameLabels &y : targets)
        T = std::max<std::int64_t>(T, std::int64_t(y.size()));
    std::vector<torch::Tensor> logits(stages);
    for (std::size_t s = 0; s < stages; ++s)
        logits[s] = torch::zeros({B, C, T});
    torch::Tensor y = torch::full({B, T}, -100, torch::kLong);
    torch::Tensor mask = torch::zeros({B, 1, T});
    for (std::int64_t b = 0; b < B; ++b) {
        const std::int64_t t = std::int64_t(targets[std::size_t(b)].size());
        for (std::size_t s = 0; s < stages; ++s)
            logits[s][b].slice(1, 0, t).copy_(ml::toTensor(videoStageLogits[std::size_t(b)][s]).squeeze(0));
        std::vector<std::int64_t> y64(targets[std::size_t(b)].begin(), targets[std::size_t(b)].end());
        y[b].slice(0, 0, t).copy_(torch::tensor(y64, torch::kLong));
        mask[b].slice(1, 0, t).fill_(1.0f);
    }
    const ml::LossOptions options{recipe.labelSmoothing, recipe.smoothingWeight, recipe.tau};
    return ml::segmentationLoss(logits, y, mask, torch::tensor(classWeights), options).item<double>();
}

bool saveWeightsAs(const ModelConfig &config, const QString &dtype, const QString &path)
{
    ml::SegmentationNet net(config);
    net->to(dtype == QLatin1String("float16") ? torch::kHalf : torch::kDouble);
    return ml::saveModule(*net, path).ok();
}

bool saveReferenceCase(const ModelConfig &config, std::uint64_t seed, const FloatMatrix &features, const QString &path)
{
    torch::InferenceMode guard;
    torch::manual_seed(seed);
    ml::SegmentationNet net(config);
    net->eval();
    c10::Dict<std::string, torch::Tensor> out;
    for (const auto &p : net->named_parameters())
        out.insert(p.key(), p.value().detach().clone());
    const torch::Tensor x = ml::toTensor(features);
    out.insert("input", x.clone());
    const auto stages = net->forward(x, torch::ones({1, 1, features.cols()}));
    for (std::size_t s = 0; s < stages.size(); ++s)
        out.insert("stage" + std::to_string(s), stages[s].clone());
    const std::vector<char> bytes = torch::pickle_save(c10::IValue(out));
    QFile f(path);
    return f.open(QIODevice::WriteOnly) && f.write(bytes.data(), qint64(bytes.size())) == qint64(bytes.size());
}

std::vector<float> trainingDropout(const QString &masks, double p, int values, std::uint64_t seed)
{
    torch::manual_seed(seed);
    const torch::Tensor x = torch::ones({1, 1, values});
    const torch::Tensor y = masks == QLatin1String("fast") ? ml::fastDropout(x, p) : torch::dropout(x, p, true);
    const torch::Tensor flat = y.contiguous().view({-1});
    return std::vector<float>(flat.data_ptr<float>(), flat.data_ptr<float>() + flat.numel());
}

namespace {
double relativeDifference(const torch::Tensor &a, const torch::Tensor &reference)
{
    return (a - reference).abs().max().item<double>() / std::max(1e-12, reference.abs().max().item<double>());
}
} // namespace

bool replaysTorchMasks()
{
    return ml::replaysTorchMasks();
}

DropoutResidualCheck fusedDropoutResidualAgainstComposition(const QString &masks, double p, int batch, int channels, int frames,
                                                           bool transposed, std::uint64_t seed)
{
    torch::manual_seed(seed);
    const auto draw = [&] { return transposed ? torch::randn({batch, frames, channels}).transpose(1, 2) : torch::randn({batch, channels, frames}); };
    const torch::Tensor x0 = draw(), f0 = draw();
    const torch::Tensor direction = torch::randn({batch, channels, frames});
    const bool fast = masks == QLatin1String("fast");
    struct Pass {
        torch::Tensor out, gx, gf, next;
        std::string node;
    };
    const auto run = [&](bool reference) {
        const torch::Tensor x = x0.detach().requires_grad_(true); // both keep their strides
        const torch::Tensor f = f0.detach().requires_grad_(true);
        torch::manual_seed(seed + 1);
        (void)torch::rand({333}); // 333 single words: the engine mid-way through its state
        ml::setReferenceDropout(reference);
        const torch::Tensor out = ml::residualDropout(x, f, p, fast);
        ml::setReferenceDropout(false);
        const torch::Tensor next = torch::randint(std::numeric_limits<std::int64_t>::max(), {4}, torch::kInt64);
        (out * direction).sum().backward();
        return Pass{out.detach(), x.grad(), f.grad(), next, out.grad_fn() ? out.grad_fn()->name() : std::string()};
    };
    const Pass fused = run(false), reference = run(true);
    DropoutResidualCheck c;
    c.fusedRan = fused.node.find("ResidualDropout") != std::string::npos;
    c.referenceRan = reference.node.find("ResidualDropout") == std::string::npos && !reference.node.empty();
    c.sameOutput = torch::equal(fused.out, reference.out);
    c.sameInputGradient = torch::equal(fused.gx, reference.gx);
    c.sameBranchGradient = torch::equal(fused.gf, reference.gf);
    c.sameNextDraw = torch::equal(fused.next, reference.next);
    c.droppedFraction = fused.gf.eq(0).to(torch::kDouble).mean().item<double>();
    return c;
}

RecurrenceCheck fusedRecurrenceAgainstTorch(const ModelConfig &config, std::uint64_t seed, int batch, int frames)
{
    torch::manual_seed(seed);
    ml::BilstmNet net(config);
    const torch::Tensor x = torch::randn({batch, config.featureDim, frames});
    const torch::Tensor mask = torch::ones({batch, 1, frames});
    const torch::Tensor weights = torch::randn({batch, config.classes, frames});
    struct Pass {
        torch::Tensor logits, inputGradient;
        bool fused = false;
        std::vector<torch::Tensor> parameterGradients;
    };
    // A training pass; the same seed before each, so that dropout draws the same masks where
    // both paths apply it to the same tensors in the same order.
    const auto pass = [&](bool fused, bool inputGradient) {
        net->train();
        net->setFusedRecurrence(fused);
        net->zero_grad(/*set_to_none=*/true); // a frozen weight's grad stays undefined
        torch::manual_seed(seed + 1);
        const torch::Tensor input = x.clone().requires_grad_(inputGradient);
        Pass p;
        p.logits = net->forward(input, mask).back();
        p.fused = net->lastForwardWasFused();
        (p.logits * weights).sum().backward();
        p.logits = p.logits.detach();
        if (inputGradient)
            p.inputGradient = input.grad().clone();
        for (const torch::Tensor &w : net->parameters())
            p.parameterGradients.push_back(w.grad().defined() ? w.grad().clone() : torch::Tensor());
        return p;
    };
    const auto evaluation = [&](bool fused) {
        torch::InferenceMode guard;
        net->eval();
        net->setFusedRecurrence(fused);
        return net->forward(x, mask).back().clone();
    };
    const Pass fused = pass(true, true);
    const Pass noInputGradient = pass(true, false);
    const Pass reference = pass(false, true);
    // A frozen recurrent weight (fine-tuning with layers kept fixed) gets no gradient, the others theirs.
    torch::Tensor frozen = net->named_parameters()["lstm.weight_hh_l0"];
    frozen.requires_grad_(false);
    const Pass withFrozen = pass(true, true);
    frozen.requires_grad_(true);
    const torch::Tensor fusedEval = evaluation(true), referenceEval = evaluation(false);

    RecurrenceCheck r;
    r.fusedRan = fused.fused && noInputGradient.fused;
    r.referenceRan = !reference.fused;
    r.logits = relativeDifference(fused.logits, reference.logits);
    r.inputGradient = relativeDifference(fused.inputGradient, reference.inputGradient);
    r.inferenceLogits = relativeDifference(fusedEval, referenceEval);
    r.inputGradientIrrelevant = noInputGradient.logits.equal(fused.logits);
    r.frozenWeightRespected = withFrozen.logits.equal(fused.logits);
    const std::vector<torch::Tensor> parameters = net->parameters();
    for (std::size_t i = 0; i < fused.parameterGradients.size(); ++i) {
        r.parameterGradient = std::max(r.parameterGradient, relativeDifference(fused.parameterGradients[i], reference.parameterGradients[i]));
        r.inputGradientIrrelevant = r.inputGradientIrrelevant && noInputGradient.parameterGradients[i].equal(fused.parameterGradients[i]);
        const bool isFrozen = parameters[i].is_same(frozen);
        r.frozenWeightRespected = r.frozenWeightRespected && (isFrozen ? !withFrozen.parameterGradients[i].defined()
                                                                       : withFrozen.parameterGradients[i].equal(fused.parameterGradients[i]));
    }
    return r;
}

double bilstmStepSeconds(const ModelConfig &config, int frames, bool fused, int repeats)
{
    torch::manual_seed(1);
    ml::BilstmNet net(config);
    net->train();
    net->setFusedRecurrence(fused);
    const torch::Tensor x = torch::randn({1, config.featureDim, frames});
    const torch::Tensor mask = torch::ones({1, 1, frames});
    double best = 1e30;
    for (int r = 0; r < repeats; ++r) {
        net->zero_grad();
        const auto start = std::chrono::steady_clock::now();
        net->forward(x, mask).back().sum().backward();
        best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    return best;
}

ConvolutionCheck dilatedConvolutionAgainstTorch(int batch, int channels, int outputs, int frames, int dilation, bool causal,
                                                std::uint64_t seed)
{
    torch::manual_seed(seed);
    const torch::Tensor x0 = torch::randn({batch, channels, frames});
    const torch::Tensor w0 = torch::randn({outputs, channels, 3}) * 0.2;
    const torch::Tensor b0 = torch::randn({outputs});
    const torch::Tensor direction = torch::randn({batch, outputs, frames});
    struct Pass {
        torch::Tensor out, gx, gw, gb;
        bool biasUnchanged = false;
    };
    const auto pass = [&](bool reference, bool weightGradient, bool inputGradient) {
        ml::setReferenceConvolutions(reference);
        const torch::Tensor x = x0.clone().requires_grad_(inputGradient), w = w0.clone().requires_grad_(weightGradient),
                            b = b0.clone().requires_grad_(true);
        Pass p;
        p.out = ml::dilatedConv1d(x, w, b, dilation, causal);
        (p.out * direction).sum().backward();
        p.out = p.out.detach();
        p.gx = x.grad();
        p.gw = w.grad();
        p.gb = b.grad();
        p.biasUnchanged = b.detach().equal(b0);
        return p;
    };
    const bool wasReference = ml::referenceConvolutions();
    const Pass gemm = pass(false, true, true), frozen = pass(false, false, true), first = pass(false, true, false),
               reference = pass(true, true, true);
    ml::setReferenceConvolutions(wasReference);
    ConvolutionCheck c;
    c.output = relativeDifference(gemm.out, reference.out);
    c.inputGradient = relativeDifference(gemm.gx, reference.gx);
    c.weightGradient = relativeDifference(gemm.gw, reference.gw);
    c.biasGradient = relativeDifference(gemm.gb, reference.gb);
    c.partialGradientsAgree = frozen.gx.equal(gemm.gx) && frozen.gb.equal(gemm.gb) && first.gw.equal(gemm.gw)
                              && first.gb.equal(gemm.gb) && frozen.out.equal(gemm.out) && first.out.equal(gemm.out);
    c.biasUnchanged = gemm.biasUnchanged && frozen.biasUnchanged && first.biasUnchanged;
    return c;
}

bool pointwiseConvolutionEqualsAddmm(int channels, int outputs, int frames, bool transposed, std::uint64_t seed)
{
    torch::manual_seed(seed);
    const torch::Tensor x0 = transposed ? torch::randn({1, frames, channels}).transpose(1, 2) : torch::randn({1, channels, frames});
    const torch::Tensor w0 = torch::randn({outputs, channels, 1}) * 0.2, b0 = torch::randn({outputs});
    const torch::Tensor direction = torch::randn({1, outputs, frames});
    const auto pass = [&](bool composition, bool weightGradient, bool inputGradient) {
        // Views of leaves with the input's own strides, so both paths see the same layout.
        const torch::Tensor x = x0.detach().requires_grad_(inputGradient), w = w0.clone().requires_grad_(weightGradient),
                            b = b0.clone().requires_grad_(true);
        const torch::Tensor out = composition ? torch::addmm(b.unsqueeze(1), w.squeeze(2), x[0]).unsqueeze(0) : ml::pointwiseConv1d(x, w, b);
        (out * direction).sum().backward();
        return std::vector<torch::Tensor>{out.detach(), inputGradient ? x.grad() : torch::Tensor(), weightGradient ? w.grad() : torch::Tensor(), b.grad()};
    };
    const auto same = [](const std::vector<torch::Tensor> &a, const std::vector<torch::Tensor> &b) {
        for (std::size_t i = 0; i < a.size(); ++i)
            if (a[i].defined() != b[i].defined() || (a[i].defined() && (a[i].sizes() != b[i].sizes() || !a[i].equal(b[i]))))
                return false;
        return true;
    };
    const bool wasReference = ml::referenceConvolutions();
    ml::setReferenceConvolutions(false);
    bool ok = true;
    for (const auto &[weight, input] : {std::pair{true, true}, std::pair{false, true}, std::pair{true, false}})
        ok = ok && same(pass(false, weight, input), pass(true, weight, input));
    ml::setReferenceConvolutions(wasReference);
    return ok;
}

TrainingStepCheck trainingStepAgainstReferenceConvolution(const ModelConfig &config, std::uint64_t seed, int frames, bool padded)
{
    ModelConfig c = config;
    c.dropout = 0;
    torch::manual_seed(seed);
    ml::SegmentationNet net(c);
    net->train();
    const int batch = padded ? 2 : 1;
    torch::Tensor mask = torch::ones({batch, 1, frames});
    if (padded)
        mask[1].slice(1, frames - frames / 3).zero_();
    const torch::Tensor x = torch::randn({batch, c.featureDim, frames}) * mask;
    torch::Tensor direction;
    {
        torch::NoGradGuard noGrad;
        direction = torch::randn({std::int64_t(net->forward(x, mask).size()), batch, c.classes, frames});
    }
    const auto step = [&](bool reference, std::vector<torch::Tensor> &gradients) {
        ml::setReferenceConvolutions(reference);
        net->zero_grad();
        torch::Tensor loss = torch::zeros({});
        const std::vector<torch::Tensor> stages = net->forward(x, mask);
        for (std::size_t s = 0; s < stages.size(); ++s)
            loss = loss + (stages[s] * direction[std::int64_t(s)]).sum();
        loss.backward();
        for (const torch::Tensor &p : net->parameters())
            gradients.push_back(p.grad().clone());
        return loss.item<double>();
    };
    const bool wasReference = ml::referenceConvolutions();
    std::vector<torch::Tensor> gemmGradients, referenceGradients;
    const double gemmLoss = step(false, gemmGradients), referenceLoss = step(true, referenceGradients);
    ml::setReferenceConvolutions(wasReference);
    TrainingStepCheck r;
    r.loss = std::abs(gemmLoss - referenceLoss) / std::max(1e-12, std::abs(referenceLoss));
    for (std::size_t i = 0; i < gemmGradients.size(); ++i)
        r.parameterGradient = std::max(r.parameterGradient, relativeDifference(gemmGradients[i], referenceGradients[i]));
    return r;
}

void setReferenceConvolutions(bool on)
{
    ml::setReferenceConvolutions(on);
}

void setReferenceDropout(bool on)
{
    ml::setReferenceDropout(on);
}

} // namespace xtas::probe
