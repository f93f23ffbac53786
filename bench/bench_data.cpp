// Data-layer benchmarks: .npy reading (mapped and converted), label parsing, segment building,
// and the full synthetic dataset without videos. Run: build/release/bench/bench_data
#include "data/labelfile.h"
#include "data/npy.h"
#include "data/segments.h"
#include "synth/synthesizer.h"

#include <QTemporaryDir>

#include <benchmark/benchmark.h>

using namespace xtas;

namespace {

QString featureFile(QTemporaryDir &dir, int frames)
{
    FloatMatrix m(192, frames);
    float *d = m.mutableData();
    for (qint64 i = 0; i < qint64(192) * frames; ++i)
        d[i] = float(i % 977) * 0.01f;
    const QString path = dir.filePath(QStringLiteral("f%1.npy").arg(frames));
    (void)writeNpy(path, m);
    return path;
}

void BM_NpyReadMapped(benchmark::State &state)
{
    QTemporaryDir dir;
    const QString path = featureFile(dir, int(state.range(0)));
    for (auto _ : state) {
        auto m = readNpyMatrix(path);
        benchmark::DoNotOptimize(m->data()[m->cols() - 1]);
    }
    state.SetBytesProcessed(state.iterations() * 192 * state.range(0) * 4);
}
BENCHMARK(BM_NpyReadMapped)->Arg(100000);

void BM_NpyReadCopied(benchmark::State &state)
{
    QTemporaryDir dir;
    const QString path = featureFile(dir, int(state.range(0)));
    NpyReadOptions noMap;
    noMap.mapThresholdBytes = std::numeric_limits<std::int64_t>::max();
    for (auto _ : state) {
        auto m = readNpyMatrix(path, noMap);
        benchmark::DoNotOptimize(m->data()[m->cols() - 1]);
    }
    state.SetBytesProcessed(state.iterations() * 192 * state.range(0) * 4);
}
BENCHMARK(BM_NpyReadCopied)->Arg(100000);

void BM_ParseLabels(benchmark::State &state)
{
    const Vocabulary v = Vocabulary::toyCarAssembly();
    FrameLabels labels(std::size_t(state.range(0)));
    for (std::size_t t = 0; t < labels.size(); ++t)
        labels[t] = int((t / 60) % 22);
    const QByteArray text = *labelFileText(labels, v);
    for (auto _ : state)
        benchmark::DoNotOptimize(parseLabelText(text, v).labels.size());
    state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_ParseLabels)->Arg(580000);

void BM_SegmentsFromLabels(benchmark::State &state)
{
    FrameLabels labels(std::size_t(state.range(0)));
    for (std::size_t t = 0; t < labels.size(); ++t)
        labels[t] = int((t / 60) % 22);
    for (auto _ : state)
        benchmark::DoNotOptimize(segmentsFromLabels(labels).size());
    state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_SegmentsFromLabels)->Arg(580000);

// The whole paper-shaped synthetic dataset (141 streams) without videos, on all cores.
void BM_SynthFullNoVideo(benchmark::State &state)
{
    SynthConfig config;
    config.videos = false;
    for (auto _ : state) {
        QTemporaryDir dir;
        auto ds = Synthesizer(config).run(dir.filePath(QStringLiteral("ds")));
        if (!ds)
            state.SkipWithError(qPrintable(ds.error()));
    }
}
BENCHMARK(BM_SynthFullNoVideo)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

} // namespace

BENCHMARK_MAIN();
