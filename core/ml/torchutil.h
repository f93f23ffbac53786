#pragma once
// Small torch helpers shared by the core/ml sources (internal: includes torch): tensors from
// FloatMatrix, atomic saving, and loading weights with errors that name the file.

#include "common/expected.h"
#include "data/npy.h"

#include <torch/torch.h>

#include <QString>

#include <functional>

namespace xtas::ml {

// (1, D, T) float tensor copy of a (D, T) matrix.
torch::Tensor toTensor(const FloatMatrix &m);
// A (C, T) matrix copy of a (C, T) or (1, C, T) tensor.
FloatMatrix toMatrix(const torch::Tensor &t);

// Writes a module's (or an optimizer's) state to a temporary file beside `path` and renames it
// into place, so an interrupted save never leaves a torn file.
Expected<void> saveModule(const torch::nn::Module &module, const QString &path);
Expected<void> saveOptimizer(const torch::optim::Optimizer &optimizer, const QString &path);

Expected<void> loadWeights(torch::nn::Module &module, const QString &path);
Expected<void> loadOptimizer(torch::optim::Optimizer &optimizer, const QString &path);

} // namespace xtas::ml
