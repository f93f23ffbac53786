#pragma once
// Small torch helpers shared by the core/ml sources (internal: includes torch): tensors from
// FloatMatrix, atomic saving, and loading weights with errors that name the file.

#include "common/expected.h"
#include "data/npy.h"

#include <torch/torch.h>

#include <QString>

#include <functional>

namespace xtas::ml {

// The compute device (ml/device.h: setComputeDevice); CPU unless --device cuda chose CUDA.
torch::Device device();

// Keeps memory freed by torch in the process (glibc's heap) instead of handing it back to the
// kernel, for the rest of the process. glibc unmaps freed blocks above its mmap threshold and
// trims the heap's top, so every new activation of a training step or of an X3D batch would be
// page-faulted in again: measured here, that made X3D batch 4 take 4-5x longer and an MS-TCN++
// epoch about 1.5x longer (README, Benchmarks). The peak stays allocated until exit: the right
// trade for a training or extraction process.
void keepFreedMemory();

// (1, D, T) float tensor copy of a (D, T) matrix, on the CPU.
torch::Tensor toTensor(const FloatMatrix &m);
// A (C, T) matrix copy of a (C, T) or (1, C, T) tensor on any device (copied to the CPU).
FloatMatrix toMatrix(const torch::Tensor &t);

// Dropout in training with masks from 16-bit uniform draws (four per 64-bit random number, the
// keep threshold rounded to 1/65536): the same distribution as torch::dropout up to that rounding,
// several times cheaper on CPU, where torch's bernoulli_ draws one 32-bit number per element.
torch::Tensor fastDropout(const torch::Tensor &x, double p);

// fastDropout's draws for n elements: u (n int16, uniform, the uint16 draws shifted by -32768)
// and the threshold: element i is kept iff u[i] < keepBelow.
struct FastDropoutDraws {
    torch::Tensor u;
    int keepBelow = 0;
};
FastDropoutDraws fastDropoutDraws(std::int64_t n, double p, const torch::Device &device);

// Writes a module's (or an optimizer's) state atomically (never a torn file) and returns the
// SHA-256 (hex) of what was written, for model.json to record.
Expected<QString> saveModule(const torch::nn::Module &module, const QString &path);
Expected<QString> saveOptimizer(const torch::optim::Optimizer &optimizer, const QString &path);

// Loads what save*() wrote. A non-empty `sha256` must match the file (a damaged file, or one
// written by another epoch than model.json describes, is refused); the weights must have the
// module's shapes and be float32.
Expected<void> loadWeights(torch::nn::Module &module, const QString &path, const QString &sha256 = QString());
Expected<void> loadOptimizer(torch::optim::Optimizer &optimizer, const QString &path, const QString &sha256 = QString());

} // namespace xtas::ml
