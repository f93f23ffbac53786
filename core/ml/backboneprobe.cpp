#include "ml/backboneprobe.h"

#include "common/atomicfile.h"

#include <torch/script.h>

#include <QElapsedTimer>

#include <cstdio>
#include <filesystem>

namespace xtas::probe {

Expected<void> saveScriptModule(const QString &path, const QString &source)
{
    if (auto ok = ensureParentDir(path); !ok)
        return ok;
    const std::string target = path.toStdString();
    const std::string partial = target + ".partial";
    try {
        torch::jit::Module module("StandInBackbone");
        module.define(source.toStdString());
        module.save(partial);
        std::filesystem::rename(partial, target);
    } catch (const std::exception &e) {
        std::remove(partial.c_str());
        return makeError(QStringLiteral("%1: cannot build or save the TorchScript module: %2")
                             .arg(path, QString::fromUtf8(e.what()).section(QLatin1Char('\n'), 0, 0)));
    }
    return {};
}

double matmulGflops(int n, int repeats)
{
    torch::InferenceMode guard;
    const torch::Tensor a = torch::rand({n, n}), b = torch::rand({n, n});
    torch::Tensor c = torch::mm(a, b); // warm-up
    double best = 1e30;
    for (int r = 0; r < std::max(1, repeats); ++r) {
        QElapsedTimer t;
        t.start();
        c = torch::mm(a, b);
        best = std::min(best, t.nsecsElapsed() * 1e-9);
    }
    return 2.0 * double(n) * double(n) * double(n) / best / 1e9;
}

} // namespace xtas::probe
