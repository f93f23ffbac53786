#pragma once
// Where torch computes (plain API; torch stays in device.cpp): "cpu" or "cuda", one setting per
// process like the thread count (setTorchThreads), chosen by `--device` of train, predict, extract
// and the experiments. Models and input tensors move to it inside core/ml; every result is copied
// back to the CPU before it leaves core/ml, so nothing outside knows. Debian's LibTorch has no
// CUDA: there "cuda" is refused with how to build against a CUDA LibTorch (docs/cluster.md).

#include "common/expected.h"

#include <QString>

namespace xtas {

// True when the LibTorch in use was built with CUDA and sees a GPU.
bool cudaAvailable();
// "cuda" when cudaAvailable(), else "cpu".
QString defaultComputeDevice();
// "cpu" or "cuda"; anything else, or "cuda" without CUDA, is an error saying why.
Expected<void> setComputeDevice(const QString &name);
// The current device's name ("cpu" until setComputeDevice is called).
QString computeDevice();

} // namespace xtas
