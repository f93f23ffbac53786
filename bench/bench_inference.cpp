// Inference at the sizes a user meets (issue 18, goal 4), each case in its own process so its peak
// memory is its own:
//   stream    the model alone over one 100k-frame stream (Segmenter::logits), the bundled sample's
//             MS-TCN++ (2 stages x 10 layers x 64 maps) and the paper's (4 x 14 x 64);
//   overlay   what the workbench computes per stream on top (calibrated probabilities, conformal
//             sets, set sizes, flags: OverlayPredictor) for the same stream, bundled model;
//   workbench the workbench's own inference job (Model > Run Inference on Split) on a synthetic
//             dataset's robot_test split (16 streams), with the time the GUI thread's event loop
//             went without turning meanwhile.
// Run: build/release/bench/bench_inference [THREADS]   (QT_QPA_PLATFORM=offscreen for the last case)
#include "benchutil.h"
#include "common/random.h"
#include "data/dataset.h"
#include "data/labelfile.h"
#include "data/npy.h"
#include "jobs/job.h"
#include "mainwindow.h"
#include "ml/overlaypredictor.h"
#include "ml/segmenter.h"
#include "ml/trainer.h"
#include "synth/synthesizer.h"

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <QTimer>

#include <sys/resource.h>

#include <cstdio>

using namespace xtas;

namespace {

constexpr int kFrames = 100000;

double peakMiB()
{
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_maxrss / 1024.0; // kilobytes on Linux
}

FloatMatrix noise(int D, int T, std::uint64_t seed)
{
    Rng rng(seed);
    FloatMatrix m(D, T);
    float *d = m.mutableData();
    for (qint64 i = 0; i < qint64(D) * T; ++i)
        d[i] = float(rng.normal());
    return m;
}

QString sampleBundle() { return QStringLiteral(XTAS_SOURCE_DIR "/samples/toycar/models/toycar-small"); }

// A paper-size MS-TCN++ bundle (one short epoch: only its size matters here).
QString paperBundle(const QString &dir)
{
    TrainingSet set;
    set.names << QStringLiteral("v0");
    set.features.push_back(noise(192, 2000, 3));
    FrameLabels y(2000);
    for (int t = 0; t < 2000; ++t)
        y[std::size_t(t)] = (t / 90) % 22;
    set.labels.push_back(y);
    TrainOptions o;
    o.config = ModelConfig::defaults(QStringLiteral("mstcnpp"));
    o.config.featureDim = 192;
    o.recipe.epochs = 1;
    o.recipe.warmupEpochs = 0;
    o.outDir = dir;
    if (auto b = trainModel(set, nullptr, Vocabulary::toyCarAssembly(), o); !b) {
        std::fprintf(stderr, "%s\n", qPrintable(b.error()));
        return QString();
    }
    return dir;
}

// Best of three runs of `work`, in seconds.
double bestOf3(const std::function<void()> &work)
{
    double best = 1e30;
    for (int r = 0; r < 3; ++r) {
        QElapsedTimer t;
        t.start();
        work();
        best = std::min(best, t.nsecsElapsed() / 1e9);
    }
    return best;
}

int streamCase(const QString &which)
{
    QTemporaryDir dir;
    const QString bundle = which == QLatin1String("paper") ? paperBundle(dir.filePath(QStringLiteral("paper"))) : sampleBundle();
    auto model = Segmenter::load(bundle);
    if (!model) {
        std::fprintf(stderr, "%s\n", qPrintable(model.error()));
        return 1;
    }
    const FloatMatrix x = noise(192, kFrames, 7);
    const double before = peakMiB();
    const double s = bestOf3([&] { (void)model->logits(x); });
    std::printf("| model alone, %s (%s parameters) | %.2f s (%.0f frames/s) | %.0f MiB (%.0f MiB above the loaded model and input) |\n",
                which == QLatin1String("paper") ? "paper MS-TCN++ 4x14x64" : "bundled MS-TCN++ 2x10x64",
                qPrintable(QString::number(model->bundle().parameters)), s, kFrames / s, peakMiB(), peakMiB() - before);
    return 0;
}

int overlayCase()
{
    // A one-stream dataset in the MS-TCN layout with the sample's vocabulary.
    QTemporaryDir dir;
    const QDir d(dir.path());
    d.mkpath(QStringLiteral("features"));
    d.mkpath(QStringLiteral("groundTruth"));
    QFile::copy(QStringLiteral(XTAS_SOURCE_DIR "/samples/toycar/mapping.txt"), d.filePath(QStringLiteral("mapping.txt")));
    const Vocabulary vocab = Vocabulary::toyCarAssembly();
    FrameLabels labels(kFrames);
    for (int t = 0; t < kFrames; ++t)
        labels[std::size_t(t)] = (t / 45) % vocab.size();
    if (!writeNpy(d.filePath(QStringLiteral("features/long.npy")), noise(192, kFrames, 9)) ||
        !writeLabelFile(d.filePath(QStringLiteral("groundTruth/long.txt")), labels, vocab)) {
        std::fprintf(stderr, "cannot write the stream\n");
        return 1;
    }
    auto ds = Dataset::open(dir.path());
    auto predictor = ds ? OverlayPredictor::load(sampleBundle(), ds->vocabulary) : Expected<OverlayPredictor>(makeError(ds.error()));
    if (!predictor) {
        std::fprintf(stderr, "%s\n", qPrintable(predictor.error()));
        return 1;
    }
    const StreamRef ref = ds->find(QStringLiteral("long"));
    const double before = peakMiB();
    std::size_t flags = 0;
    const double s = bestOf3([&] {
        auto o = predictor->predict(*ds, ref);
        flags = o ? o->flags.size() : 0;
    });
    std::printf("| workbench overlay, bundled model (features read, probabilities, sets, %zu flags) | %.2f s (%.0f frames/s) | %.0f MiB (%.0f MiB above the loaded model) |\n",
                flags, s, kFrames / s, peakMiB(), peakMiB() - before);
    return 0;
}

int workbenchCase(int argc, char **argv)
{
    QApplication app(argc, argv);
    QTemporaryDir dir;
    SynthConfig config; // the default synthetic dataset, without videos
    config.videos = false;
    auto ds = Synthesizer(config).run(dir.filePath(QStringLiteral("synth")));
    if (!ds) {
        std::fprintf(stderr, "%s\n", qPrintable(ds.error()));
        return 1;
    }
    // The sample's bundle fits the synthetic vocabulary and feature size.
    QDir(dir.filePath(QStringLiteral("synth"))).mkpath(QStringLiteral("models"));
    const QString models = dir.filePath(QStringLiteral("synth/models/toycar-small"));
    QDir().mkpath(models);
    for (const QString &f : QDir(sampleBundle()).entryList(QDir::Files))
        QFile::copy(QDir(sampleBundle()).filePath(f), QDir(models).filePath(f));
    MainWindow window{QString()};
    window.setSessionRecorded(false); // nothing of this run stays in the user's settings or the dataset
    window.show();
    QString error;
    if (!window.openDataset(dir.filePath(QStringLiteral("synth")), &error, true)) {
        std::fprintf(stderr, "%s\n", qPrintable(error));
        return 1;
    }
    QStringList streams;
    qint64 frames = 0;
    for (const StreamRef r : window.dataset().streamsInSplit(QStringLiteral("robot_test"))) {
        streams << window.dataset().stream(r).name;
        frames += window.dataset().stream(r).frames;
    }
    const double before = peakMiB();
    QElapsedTimer total, since;
    qint64 longestGap = 0;
    int ticks = 0;
    QTimer tick;
    QObject::connect(&tick, &QTimer::timeout, [&] {
        longestGap = std::max(longestGap, since.restart());
        ++ticks;
    });
    total.start();
    since.start();
    tick.start(5);
    Job *job = window.runInference(streams);
    if (!job)
        return 1;
    while (!job->isFinished())
        QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
    const double s = total.nsecsElapsed() / 1e9;
    std::printf("| workbench, Run Inference on Split robot_test (%lld streams, %lld frames), bundled model | %.2f s (%.0f frames/s) | %.0f MiB (%.0f MiB above the open window) |\n",
                static_cast<long long>(streams.size()), static_cast<long long>(frames), s, frames / s, peakMiB(), peakMiB() - before);
    std::printf("GUI thread meanwhile: %d ticks of a 5 ms timer, longest gap %lld ms (job %s)\n", ticks, static_cast<long long>(longestGap),
                qPrintable(Job::stateName(job->state())));
    return job->state() == Job::State::Succeeded ? 0 : 1;
}

} // namespace

int main(int argc, char **argv)
{
    if (argc > 2) { // one case, in this process
        const QString which = QString::fromLatin1(argv[2]);
        setTorchThreads(QString::fromLatin1(argv[1]).toInt());
        if (which == QLatin1String("workbench"))
            return workbenchCase(argc, argv);
        QCoreApplication app(argc, argv);
        return which == QLatin1String("overlay") ? overlayCase() : streamCase(which);
    }
    QCoreApplication app(argc, argv);
    const int threads = argc > 1 ? std::max(1, QString::fromLatin1(argv[1]).toInt()) : 2;
    std::printf("machine: %s; %d torch threads (the workbench: its own default); a %d-frame stream, 192-d, 22 classes\n\n",
                qPrintable(bench::cpuModel()), threads, kFrames);
    std::printf("| case | time | peak resident memory |\n|---|---|---|\n");
    std::fflush(stdout);
    int failed = 0;
    for (const char *which : {"bundled", "paper", "overlay", "workbench"}) {
        QProcess p;
        p.setProcessChannelMode(QProcess::ForwardedChannels);
        p.start(QCoreApplication::applicationFilePath(), {QString::number(threads), QString::fromLatin1(which)});
        p.waitForFinished(-1);
        failed += p.exitCode() != 0;
    }
    return failed;
}
