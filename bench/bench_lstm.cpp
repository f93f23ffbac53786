// The BiLSTM baseline's fused recurrence (core/ml/fusedlstm.h) against torch's LSTM, side by side
// in one run on the same weights and threads: seconds of one training step (forward and backward)
// on one video, at the size Table 1 trains (2 layers x 256 per direction, 192 -> 22) and with
// the frames of an average training video of the default synthetic dataset (about 1600).
// Run: build/release/bench/bench_lstm [THREADS] [FRAMES] [REPEATS]
#include "benchutil.h"
#include "ml/modelconfig.h"
#include "ml/modelprobe.h"
#include "ml/trainer.h"

#include <QCoreApplication>
#include <QStringList>

#include <cstdio>

using namespace xtas;

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    const QStringList args = app.arguments();
    const int threads = setTorchThreads(args.value(1).toInt());
    const int frames = args.size() > 2 ? args[2].toInt() : 1600;
    const int repeats = args.size() > 3 ? args[3].toInt() : 5;
    const ModelConfig config = ModelConfig::defaults(QStringLiteral("bilstm"));
    std::printf("%s, %d thread(s); BiLSTM %d x %d per direction, %d -> %d; one video of %d frames, best of %d\n",
                qPrintable(bench::cpuModel()), threads, config.layersPG, config.featureMaps, config.featureDim, config.classes,
                frames, repeats);
    const double fused = probe::bilstmStepSeconds(config, frames, true, repeats);
    const double torch = probe::bilstmStepSeconds(config, frames, false, repeats);
    std::printf("training step (forward + backward): fused %.3f s, torch LSTM %.3f s: %.2fx\n", fused, torch, torch / fused);
    std::printf("frames per second: fused %.0f, torch LSTM %.0f\n", frames / fused, frames / torch);
    return 0;
}
