#pragma once
// TrainingSet: the features and labels of the streams of one split, loaded and checked against
// each other and against the model (feature dimension, vocabulary), before any training starts.

#include "common/expected.h"
#include "data/dataset.h"

#include <QStringList>

#include <vector>

namespace xtas {

struct TrainingSet {
    QStringList names;
    std::vector<FloatMatrix> features; // (D, T) each
    std::vector<FrameLabels> labels;   // T each, every frame labelled
    int featureDim() const { return features.empty() ? 0 : features.front().rows(); }
    qint64 frames() const;
    bool empty() const { return names.isEmpty(); }
};

// Errors name the split or the file: an empty split, a stream without features or labels, a
// feature dimension other than `featureDim` (-1: any, but all equal), labels whose length
// differs from the features', unlabelled frames.
Expected<TrainingSet> loadTrainingSet(const Dataset &dataset, const QString &split, int featureDim = -1,
                                      bool requireLabels = true);

// Splits named by domain: ("robot", "train") -> "robot_train"; a name that already exists in
// the dataset is used as it is.
QString splitName(const Dataset &dataset, const QString &domain, const QString &split);

} // namespace xtas
