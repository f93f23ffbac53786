#pragma once
// Segmenter: a loaded model bundle that turns features into per-frame logits (plain API; torch
// stays in segmenter.cpp). Inference runs under torch::InferenceMode in the calling thread.

#include "common/expected.h"
#include "data/npy.h"
#include "data/segments.h"
#include "ml/modelbundle.h"

#include <memory>

namespace xtas {

class Segmenter {
public:
    ~Segmenter();
    Segmenter(Segmenter &&) noexcept;
    Segmenter &operator=(Segmenter &&) noexcept;

    // Errors name the file: missing or unreadable model.json, a corrupt model.pt, weights that
    // do not fit the architecture.
    static Expected<Segmenter> load(const QString &bundleFolder);

    const ModelBundle &bundle() const;
    // Last-stage logits (C, T) of features (D, T); errors when D is not the model's.
    Expected<FloatMatrix> logits(const FloatMatrix &features, const QString &name = QString()) const;
    // Empty when the dataset's vocabulary is the model's, else what differs (naming the bundle).
    QString vocabularyMismatch(const QStringList &datasetClasses) const;
    // Argmax of the last stage per frame.
    static FrameLabels argmax(const FloatMatrix &logits);

private:
    Segmenter();
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

} // namespace xtas
