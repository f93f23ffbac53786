// Timeline paint time on a long stream: 100k frames, thousands of ground-truth segments, two
// prediction tracks with many more (a noisy model), a confidence curve, a set-size strip and
// flags; fully zoomed out (every segment is sub-pixel), at a working zoom and zoomed in.
// Run: QT_QPA_PLATFORM=offscreen build/release/bench/bench_timeline
#include "annotation/annotationeditor.h"
#include "common/random.h"
#include "timelinewidget.h"

#include <QApplication>
#include <QImage>
#include <QPainter>

#include <benchmark/benchmark.h>

using namespace xtas;

namespace {

constexpr int kFrames = 100000;

FrameLabels randomLabels(Rng &rng, int meanLength)
{
    FrameLabels labels(kFrames);
    int t = 0;
    while (t < kFrames) {
        const int label = rng.below(22);
        const int length = 1 + rng.below(2 * meanLength);
        for (int i = 0; i < length && t < kFrames; ++i)
            labels[std::size_t(t++)] = label;
    }
    return labels;
}

struct Fixture {
    Vocabulary vocabulary = Vocabulary::toyCarAssembly();
    std::unique_ptr<AnnotationEditor> editor;
    std::unique_ptr<TimelineWidget> timeline;
    int gtSegments = 0, predSegments = 0;

    Fixture()
    {
        Rng rng(1);
        const FrameLabels gt = randomLabels(rng, 40); // ~2500 segments
        editor = std::make_unique<AnnotationEditor>(
            vocabulary, AnnotationDocument::fromLabels(QStringLiteral("long"), gt, Provenance::Import, QString(), QDateTime()), QString());
        gtSegments = int(editor->document().segments.size());
        timeline = std::make_unique<TimelineWidget>();
        timeline->resize(1600, 260);
        timeline->setVocabulary(vocabulary);
        timeline->setLength(kFrames);
        timeline->setGroundTruth(editor->model(), 0, QStringLiteral("Ground truth"));
        std::vector<TimelineTrack> tracks;
        for (int view = 0; view < 2; ++view) {
            TimelineTrack t;
            t.name = QStringLiteral("Prediction");
            t.offset = view * 3;
            t.segments = segmentsFromLabels(randomLabels(rng, 8)); // over-segmented: ~12k segments
            predSegments += int(t.segments.size());
            tracks.push_back(std::move(t));
        }
        TimelineTrack conf;
        conf.name = QStringLiteral("Confidence");
        conf.kind = TimelineTrack::Kind::Curve;
        TimelineTrack sets;
        sets.name = QStringLiteral("Set size");
        sets.kind = TimelineTrack::Kind::Heat;
        sets.maxValue = 6;
        for (int t = 0; t < kFrames; ++t) {
            conf.values.push_back(float(rng.uniform()));
            sets.values.push_back(float(1 + rng.below(6)));
        }
        TimelineTrack flags;
        flags.name = QStringLiteral("Flagged");
        flags.kind = TimelineTrack::Kind::Spans;
        for (int s = 0; s < 2000; ++s)
            flags.segments.push_back({s * 50, s * 50 + 20, kUnlabelled});
        tracks.push_back(std::move(conf));
        tracks.push_back(std::move(sets));
        tracks.push_back(std::move(flags));
        timeline->setTracks(std::move(tracks));
        timeline->resize(1600, timeline->sizeHint().height());
    }
};

Fixture &fixture()
{
    static Fixture f;
    return f;
}

void paintAt(benchmark::State &state, double framesPerPixel)
{
    Fixture &f = fixture();
    f.timeline->fitAll();
    if (framesPerPixel > 0)
        f.timeline->zoomBy(framesPerPixel / f.timeline->framesPerPixel(), kFrames / 2.0);
    QImage image(f.timeline->size(), QImage::Format_ARGB32_Premultiplied);
    for (auto _ : state) {
        f.timeline->render(&image);
        benchmark::DoNotOptimize(image.bits());
    }
    state.counters["frames_per_px"] = f.timeline->framesPerPixel();
    state.counters["gt_segments"] = f.gtSegments;
    state.counters["pred_segments"] = f.predSegments;
    state.SetLabel(QStringLiteral("%1x%2 px").arg(f.timeline->width()).arg(f.timeline->height()).toStdString());
}

void BM_TimelinePaintAll(benchmark::State &state) { paintAt(state, 0); }
void BM_TimelinePaintWorkingZoom(benchmark::State &state) { paintAt(state, 4.0); }
void BM_TimelinePaintZoomedIn(benchmark::State &state) { paintAt(state, 0.1); }

// Editing in the middle of the long track: one relabel plus its undo, with the model update
// (common prefix/suffix kept) and a repaint.
void BM_TimelineEditAndRepaint(benchmark::State &state)
{
    Fixture &f = fixture();
    f.timeline->fitAll();
    QImage image(f.timeline->size(), QImage::Format_ARGB32_Premultiplied);
    const int row = f.gtSegments / 2;
    for (auto _ : state) {
        (void)f.editor->relabel(row, (f.editor->document().segments[std::size_t(row)].label + 1) % 22);
        f.timeline->render(&image);
        f.editor->undoStack()->undo();
    }
}

} // namespace

BENCHMARK(BM_TimelinePaintAll)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TimelinePaintWorkingZoom)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TimelinePaintZoomedIn)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TimelineEditAndRepaint)->Unit(benchmark::kMillisecond);

int main(int argc, char **argv)
{
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
