#include "ml/device.h"

#include "ml/torchutil.h"

namespace xtas {

namespace {
torch::Device g_device(torch::kCPU);
} // namespace

bool cudaAvailable() { return torch::cuda::is_available(); }

QString defaultComputeDevice() { return cudaAvailable() ? QStringLiteral("cuda") : QStringLiteral("cpu"); }

Expected<void> setComputeDevice(const QString &name)
{
    if (name == QLatin1String("cpu")) {
        g_device = torch::Device(torch::kCPU);
        return {};
    }
    if (name == QLatin1String("cuda")) {
        if (!cudaAvailable())
            return makeError(QStringLiteral("--device cuda: this xtas was built against a LibTorch without CUDA (torch::cuda::is_available() is "
                                            "false); build against a CUDA LibTorch: cmake -DCMAKE_PREFIX_PATH=/path/to/libtorch ... "
                                            "(docs/cluster.md), or use --device cpu"));
        g_device = torch::Device(torch::kCUDA);
        return {};
    }
    return makeError(QStringLiteral("--device: expected cpu or cuda, got \"%1\"").arg(name));
}

QString computeDevice() { return g_device.is_cuda() ? QStringLiteral("cuda") : QStringLiteral("cpu"); }

namespace ml {
torch::Device device() { return g_device; }
} // namespace ml

} // namespace xtas
