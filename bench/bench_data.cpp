// Data-layer benchmarks: .npy reading (mapped and converted), label parsing, segment building,
// and the full synthetic dataset without videos. Run: build/release/bench/bench_data
#include "data/labelfile.h"
#include "eval/folderscoring.h"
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

// `xtas score` at 50Salads scale: 50 videos, ~580k frames, 19 classes, predictions with
// over-segmentation noise; reading the files included.
void BM_ScoreFolders50Salads(benchmark::State &state)
{
    QTemporaryDir dir;
    QStringList names;
    for (int c = 0; c < 19; ++c)
        names.append(QStringLiteral("action_%1").arg(c));
    const Vocabulary v(names);
    (void)v.writeMapping(dir.filePath(QStringLiteral("mapping.txt")));
    std::uint32_t rng = 7;
    for (int video = 0; video < 50; ++video) {
        FrameLabels gt, pred;
        while (gt.size() < 11600) {
            rng = rng * 1664525u + 1013904223u;
            gt.insert(gt.end(), 300 + (rng >> 22), int((rng >> 8) % 19));
        }
        gt.resize(11600);
        pred = gt;
        for (std::size_t t = 0; t + 40 < pred.size(); t += 997)
            std::fill(pred.begin() + std::ptrdiff_t(t), pred.begin() + std::ptrdiff_t(t + 40), int(t % 19));
        (void)writeLabelFile(dir.filePath(QStringLiteral("groundTruth/v%1.txt").arg(video)), gt, v);
        (void)writeResultsFile(dir.filePath(QStringLiteral("pred/v%1").arg(video)), pred, v);
    }
    FolderScoringOptions o;
    o.groundTruthDir = dir.filePath(QStringLiteral("groundTruth"));
    o.predictionDir = dir.filePath(QStringLiteral("pred"));
    for (auto _ : state) {
        auto r = scoreFolders(o);
        if (!r)
            state.SkipWithError(qPrintable(r.error()));
        benchmark::DoNotOptimize(r->total.edit);
    }
    state.SetItemsProcessed(state.iterations() * 50 * 11600);
}
BENCHMARK(BM_ScoreFolders50Salads)->Unit(benchmark::kMillisecond);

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
