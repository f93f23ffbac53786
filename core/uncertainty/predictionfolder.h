#pragma once
// Prediction folders (`<stream>.logits.npy`, float32 C x T, written by `xtas predict` or any other
// tool) paired with ground truth, so any model's logits can be calibrated and audited.

#include "common/expected.h"
#include "data/vocabulary.h"
#include "uncertainty/temperaturescaling.h"

#include <QStringList>

namespace xtas {

struct PredictionSet {
    QStringList streams;
    LabelledLogits data;
};

// Every <stream>.logits.npy in `predDir` with groundTruth `gtDir/<stream>.txt`. Errors name the
// file: a missing GT file, a class count other than the vocabulary's, a frame count that differs
// from the ground truth's, an empty folder.
Expected<PredictionSet> loadPredictionFolder(const QString &predDir, const QString &gtDir, const Vocabulary &vocabulary);

} // namespace xtas
