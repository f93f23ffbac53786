#include "ml/segmentationnet.h"
#include "ml/torchutil.h"

#include "ml/segmenter.h"

namespace xtas {

struct Segmenter::Impl {
    ModelBundle bundle;
    ml::SegmentationNet net{nullptr};
    std::shared_ptr<const StreamingWeights> streaming; // causal models only
};

namespace {

// A Conv1d weight (out, in, k) and bias as the streaming engine stores them ([k][in][out]).
StreamingConv streamingConv(const torch::Tensor &weight, const torch::Tensor &bias, int dilation)
{
    StreamingConv c;
    c.out = int(weight.size(0));
    c.in = int(weight.size(1));
    c.kernel = int(weight.size(2));
    c.dilation = dilation;
    const torch::Tensor w = weight.detach().to(torch::kCPU).to(torch::kFloat32).permute({2, 1, 0}).contiguous();
    c.weight.assign(w.data_ptr<float>(), w.data_ptr<float>() + w.numel());
    const torch::Tensor b = bias.detach().to(torch::kCPU).to(torch::kFloat32).contiguous();
    c.bias.assign(b.data_ptr<float>(), b.data_ptr<float>() + b.numel());
    return c;
}

Expected<std::shared_ptr<const StreamingWeights>> streamingWeights(const ml::SegmentationNetImpl &net, const ModelBundle &bundle)
{
    const auto params = net.named_parameters();
    const auto conv = [&](const std::string &prefix, int dilation) -> std::optional<StreamingConv> {
        const torch::Tensor *w = params.find(prefix + ".weight");
        const torch::Tensor *b = params.find(prefix + ".bias");
        if (!w || !b)
            return std::nullopt;
        return streamingConv(*w, *b, dilation);
    };
    const ModelConfig &c = bundle.config;
    auto weights = std::make_shared<StreamingWeights>();
    weights->featureDim = c.featureDim;
    weights->classes = c.classes;
    const bool plusPlus = c.arch == QLatin1String("mstcnpp");
    for (int s = 0; s < c.stages; ++s) {
        const std::string stage = "stage" + std::to_string(s);
        const int layers = s == 0 ? c.layersPG : c.layersR;
        StreamingStage st;
        auto in = conv(stage + ".conv_in", 1), out = conv(stage + ".conv_out", 1);
        if (!in || !out)
            return makeError(QStringLiteral("%1: %2 has no conv_in/conv_out").arg(bundle.modelPath(), QString::fromStdString(stage)));
        st.in = *in;
        st.out = *out;
        for (int i = 0; i < layers; ++i) {
            const std::string layer = stage + ".layer" + std::to_string(i);
            StreamingLayer l;
            l.dual = plusPlus && s == 0;
            std::optional<StreamingConv> a, b, p;
            if (l.dual) {
                a = conv(layer + ".conv_dilated_1", 1 << (layers - 1 - i));
                b = conv(layer + ".conv_dilated_2", 1 << i);
                p = conv(layer + ".conv_fusion", 1);
            } else {
                a = conv(layer + ".conv_dilated", 1 << i);
                b = StreamingConv{};
                p = conv(layer + ".conv_1x1", 1);
            }
            if (!a || !b || !p)
                return makeError(QStringLiteral("%1: %2 is not a layer of a %3 model").arg(bundle.modelPath(), QString::fromStdString(layer), c.arch));
            l.dilatedA = *a;
            l.dilatedB = *b;
            l.pointwise = *p;
            st.layers.push_back(std::move(l));
        }
        weights->stages.push_back(std::move(st));
    }
    return std::shared_ptr<const StreamingWeights>(std::move(weights));
}

} // namespace

Segmenter::Segmenter() : m_impl(std::make_unique<Impl>()) {}
Segmenter::~Segmenter() = default;
Segmenter::Segmenter(Segmenter &&) noexcept = default;
Segmenter &Segmenter::operator=(Segmenter &&) noexcept = default;

Expected<Segmenter> Segmenter::load(const QString &bundleFolder)
{
    auto bundle = ModelBundle::read(bundleFolder);
    if (!bundle)
        return Error{bundle.error()};
    Segmenter s;
    s.m_impl->bundle = *bundle;
    s.m_impl->net = ml::SegmentationNet(bundle->config);
    if (auto ok = ml::loadWeights(*s.m_impl->net, bundle->modelPath(), bundle->sha256(QStringLiteral("model.pt"))); !ok)
        return Error{ok.error()};
    s.m_impl->net->to(ml::device());
    s.m_impl->net->eval();
    if (bundle->config.causal) {
        auto weights = streamingWeights(*s.m_impl->net, *bundle);
        if (!weights)
            return Error{weights.error()};
        s.m_impl->streaming = *weights;
    }
    return s;
}

const ModelBundle &Segmenter::bundle() const { return m_impl->bundle; }

Expected<FloatMatrix> Segmenter::logits(const FloatMatrix &features, const QString &name) const
{
    const ModelConfig &c = m_impl->bundle.config;
    if (features.rows() != c.featureDim)
        return makeError(QStringLiteral("%1: feature dimension %2, but the model %3 expects %4")
                             .arg(name.isEmpty() ? QStringLiteral("features") : name)
                             .arg(features.rows()).arg(m_impl->bundle.folder).arg(c.featureDim));
    if (features.cols() == 0)
        return makeError(QStringLiteral("%1: no frames").arg(name));
    if (m_impl->streaming) {
        StreamingSegmenter engine(m_impl->streaming);
        const int D = features.rows(), T = features.cols(), C = c.classes;
        FloatMatrix out(C, T);
        float *o = out.mutableData();
        std::vector<float> column(std::size_t(D), 0.0f);
        for (int t = 0; t < T; ++t) {
            for (int d = 0; d < D; ++d)
                column[std::size_t(d)] = features.at(d, t);
            const std::vector<float> &logits = engine.push(column.data());
            for (int k = 0; k < C; ++k)
                o[std::int64_t(k) * T + t] = logits[std::size_t(k)];
        }
        return out;
    }
    torch::InferenceMode guard;
    const torch::Tensor x = ml::toTensor(features).to(ml::device());
    const torch::Tensor mask = torch::ones({1, 1, x.size(2)}, x.options());
    return ml::toMatrix(m_impl->net->forward(x, mask).back());
}

Expected<std::vector<FloatMatrix>> Segmenter::batchLogits(const std::vector<FloatMatrix> &features) const
{
    const ModelConfig &c = m_impl->bundle.config;
    std::int64_t T = 0;
    for (std::size_t i = 0; i < features.size(); ++i) {
        if (features[i].rows() != c.featureDim || features[i].cols() == 0)
            return makeError(QStringLiteral("sequence %1: (%2, %3) features, but the model %4 expects %5 rows and at least one frame")
                                 .arg(i).arg(features[i].rows()).arg(features[i].cols()).arg(m_impl->bundle.folder).arg(c.featureDim));
        T = std::max<std::int64_t>(T, features[i].cols());
    }
    if (features.empty())
        return std::vector<FloatMatrix>{};
    torch::InferenceMode guard;
    const std::int64_t B = std::int64_t(features.size());
    torch::Tensor x = torch::zeros({B, c.featureDim, T});
    torch::Tensor mask = torch::zeros({B, 1, T});
    for (std::int64_t b = 0; b < B; ++b) {
        const std::int64_t t = features[std::size_t(b)].cols();
        x[b].slice(1, 0, t).copy_(ml::toTensor(features[std::size_t(b)]).squeeze(0));
        mask[b].slice(1, 0, t).fill_(1.0f);
    }
    const torch::Tensor logits = m_impl->net->forward(x.to(ml::device()), mask.to(ml::device())).back();
    std::vector<FloatMatrix> out;
    for (std::int64_t b = 0; b < B; ++b)
        out.push_back(ml::toMatrix(logits[b].slice(1, 0, features[std::size_t(b)].cols())));
    return out;
}

bool Segmenter::isCausal() const { return bool(m_impl->streaming); }

Expected<StreamingSegmenter> Segmenter::streaming() const
{
    if (!m_impl->streaming)
        return makeError(QStringLiteral("%1: the model is not causal (its output at a frame uses later frames); "
                                        "train one with `xtas train --causal` for online use")
                             .arg(m_impl->bundle.folder));
    return StreamingSegmenter(m_impl->streaming);
}

QString Segmenter::vocabularyMismatch(const QStringList &datasetClasses) const
{
    const QStringList &model = m_impl->bundle.vocabulary;
    if (model == datasetClasses)
        return QString();
    for (int i = 0; i < std::min(model.size(), datasetClasses.size()); ++i)
        if (model[i] != datasetClasses[i])
            return QStringLiteral("%1: class %2 is \"%3\" in the model but \"%4\" in the dataset's mapping")
                .arg(m_impl->bundle.jsonPath()).arg(i).arg(model[i], datasetClasses[i]);
    return QStringLiteral("%1: the model has %2 classes, the dataset %3")
        .arg(m_impl->bundle.jsonPath()).arg(model.size()).arg(datasetClasses.size());
}

FrameLabels Segmenter::argmax(const FloatMatrix &logits)
{
    FrameLabels out(std::size_t(logits.cols()), 0);
    for (int t = 0; t < logits.cols(); ++t) {
        float best = logits.at(0, t);
        for (int c = 1; c < logits.rows(); ++c)
            if (logits.at(c, t) > best) {
                best = logits.at(c, t);
                out[std::size_t(t)] = c;
            }
    }
    return out;
}

} // namespace xtas
