#pragma once
// Plain-C++ helpers around TorchScript for tests and benchmarks that must not include torch:
// stand-in backbones written as TorchScript source (torch::jit::Module::define) and saved like an
// export would be, and the machine's dense matmul throughput as a reference for the cost of X3D-M.

#include "common/expected.h"

#include <QString>

namespace xtas::probe {

// Compiles `source` (TorchScript methods, at least `def forward(self, x)`) into a module and saves
// it to `path` (written to a temporary file and renamed). Errors carry torch's message.
Expected<void> saveScriptModule(const QString &path, const QString &source);

// GFLOP/s (2 n^3 per product) of a float32 n x n matmul, the best of `repeats` timed runs, with
// the current torch thread count.
double matmulGflops(int n, int repeats);

} // namespace xtas::probe
