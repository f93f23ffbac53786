#include "ml/trainingset.h"

namespace xtas {

qint64 TrainingSet::frames() const
{
    qint64 n = 0;
    for (const FloatMatrix &f : features)
        n += f.cols();
    return n;
}

QString splitName(const Dataset &dataset, const QString &domain, const QString &split)
{
    if (dataset.splitNames().contains(split) || domain.isEmpty())
        return split;
    return domain + QLatin1Char('_') + split;
}

Expected<TrainingSet> loadTrainingSet(const Dataset &dataset, const QString &split, int featureDim, bool requireLabels)
{
    const std::vector<StreamRef> refs = dataset.streamsInSplit(split);
    if (refs.empty())
        return makeError(QStringLiteral("%1: the split \"%2\" has no streams (splits: %3)")
                             .arg(dataset.root, split, dataset.splitNames().join(QStringLiteral(", "))));
    TrainingSet set;
    for (const StreamRef &ref : refs) {
        const StreamInfo &s = dataset.stream(ref);
        auto features = dataset.loadFeatures(ref);
        if (!features)
            return Error{features.error()};
        const QString featurePath = dataset.absolutePath(s.features);
        const int expected = featureDim > 0 ? featureDim : set.featureDim();
        if (expected > 0 && features->rows() != expected)
            return makeError(QStringLiteral("%1: feature dimension %2, expected %3%4")
                                 .arg(featurePath).arg(features->rows()).arg(expected)
                                 .arg(featureDim > 0 ? QStringLiteral(" (the model's)") : QStringLiteral(" (as the other streams)")));
        FrameLabels labels;
        if (requireLabels || !s.labels.isEmpty()) {
            auto read = dataset.loadLabels(ref);
            if (!read)
                return Error{read.error()};
            labels = std::move(*read);
            const QString labelPath = dataset.absolutePath(s.labels);
            if (int(labels.size()) != features->cols())
                return makeError(QStringLiteral("%1: %2 labels, but %3 has %4 frames")
                                     .arg(labelPath).arg(labels.size()).arg(featurePath).arg(features->cols()));
        }
        set.names.append(s.name);
        set.features.push_back(std::move(*features));
        set.labels.push_back(std::move(labels));
    }
    return set;
}

} // namespace xtas
