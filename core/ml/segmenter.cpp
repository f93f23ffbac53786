#include "ml/segmentationnet.h"
#include "ml/torchutil.h"

#include "ml/segmenter.h"

namespace xtas {

struct Segmenter::Impl {
    ModelBundle bundle;
    ml::SegmentationNet net{nullptr};
};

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
    if (auto ok = ml::loadWeights(*s.m_impl->net, bundle->modelPath()); !ok)
        return Error{ok.error()};
    s.m_impl->net->eval();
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
    torch::InferenceMode guard;
    const torch::Tensor x = ml::toTensor(features);
    const torch::Tensor mask = torch::ones({1, 1, x.size(2)});
    return ml::toMatrix(m_impl->net->forward(x, mask).back());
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
