// The synthetic scene renderer's cost per frame (Google Benchmark), per view and domain, at the
// generator's 320x240 on a whole generated assembly (the labels of the synthetic task grammar).
// Run: build/release/bench/bench_scene
#include "common/random.h"
#include "synth/scenerenderer.h"
#include "synth/synthconfig.h"
#include "synth/taskgrammar.h"

#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

using namespace xtas;

namespace {

void BM_RenderFrame(benchmark::State &state)
{
    const Vocabulary vocabulary = Vocabulary::toyCarAssembly();
    Rng rng(7);
    const FrameLabels labels = TaskGrammar(vocabulary, SynthConfig()).sample(rng, 1.0).labels;
    SceneSpec spec;
    spec.domain = state.range(0) == 2 ? SceneDomain::Hand : SceneDomain::Robot;
    spec.view = state.range(0) == 0 ? SceneView::Left : state.range(0) == 1 ? SceneView::Right : SceneView::Single;
    spec.seed = 7;
    const SceneRenderer renderer(vocabulary, labels, spec);
    cv::Mat frame;
    int t = 0;
    for (auto _ : state) {
        renderer.render(t, frame);
        benchmark::DoNotOptimize(frame.data);
        t = (t + 1) % renderer.frameCount();
    }
    state.SetItemsProcessed(state.iterations());
    state.SetLabel(state.range(0) == 0 ? "robot left" : state.range(0) == 1 ? "robot right" : "hand");
}
BENCHMARK(BM_RenderFrame)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
