// Feature extraction cost: decode + preprocessing throughput, the engine's clips per second with
// the split between decode and inference (they overlap on two threads), the machine's float32
// matmul peak, and what X3D-M (6.2 G multiply-adds per 16x224x224 clip, one clip per frame) costs
// per hour of video against that peak and, given an X3D-M-shaped TorchScript file
// (bench/x3d_standin.py: the real architecture with random weights), as measured.
// Run: build/release/bench/bench_extract [THREADS] [FRAMES] [BACKBONE.pt [CLIPS [BATCHES]]]
//      e.g. bench_extract 2 300 /tmp/x3d_standin.pt 24 1,2,4,8
#include "benchutil.h"
#include "media/clipsampler.h"
#include "ml/backboneprobe.h"
#include "ml/featureextractor.h"
#include "ml/trainer.h"

#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QTemporaryDir>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cstdio>

using namespace xtas;

namespace {

using bench::cpuModel;

// 640x480 (the robot wrist cameras), 30 fps, H.264: moving shapes over a gradient.
bool writeVideo(const QString &path, int frames)
{
    cv::VideoWriter writer(path.toStdString(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), 30.0, cv::Size(640, 480));
    if (!writer.isOpened())
        return false;
    cv::Mat m(480, 640, CV_8UC3);
    for (int t = 0; t < frames; ++t) {
        for (int y = 0; y < 480; ++y)
            for (int x = 0; x < 640; ++x)
                m.at<cv::Vec3b>(y, x) = cv::Vec3b(std::uint8_t(x / 3), std::uint8_t(y / 2), std::uint8_t((x + y + 4 * t) / 5));
        cv::circle(m, cv::Point(100 + 3 * t % 440, 240), 60, cv::Scalar(20, 200, 40), -1);
        cv::rectangle(m, cv::Rect(400, (5 * t) % 400, 120, 80), cv::Scalar(200, 30, 90), -1);
        writer.write(m);
    }
    return true;
}

// Frames per second of decode alone, and of decode + preprocessing to crop 224.
std::pair<double, double> decodeRates(const QString &video)
{
    cv::VideoCapture cap(video.toStdString(), cv::CAP_FFMPEG);
    cv::Mat m;
    QElapsedTimer t;
    t.start();
    int n = 0;
    while (cap.read(m))
        ++n;
    const double decode = n / (t.nsecsElapsed() * 1e-9);
    SequentialVideoDecoder d;
    if (!d.open(video))
        return {decode, 0};
    FramePreprocess p;
    std::vector<float> out(p.floatsPerFrame());
    t.restart();
    n = 0;
    while (d.next(p, out.data()))
        ++n;
    return {decode, n / (t.nsecsElapsed() * 1e-9)};
}

struct Run {
    ExtractStats stats;
    bool ok = false;
};

Run extract(const QString &backbone, const QString &video, int frames, int batch, int every = 1)
{
    ExtractOptions o;
    o.batch = batch;
    o.every = every;
    auto fx = FeatureExtractor::open(backbone, o);
    if (!fx) {
        std::fprintf(stderr, "%s\n", qPrintable(fx.error()));
        return {};
    }
    Run r;
    auto f = fx->extract(video, frames, {}, nullptr, &r.stats);
    if (!f) {
        std::fprintf(stderr, "%s\n", qPrintable(f.error()));
        return {};
    }
    r.ok = true;
    return r;
}

void printRun(const char *what, const Run &r)
{
    const ExtractStats &s = r.stats;
    std::printf("| %s | %d | %.2f | %.1f | %.1f | %.1f | %.2f |\n", what, s.clips, s.clips / s.seconds, s.decodeSeconds, s.inferenceSeconds,
                s.seconds, (s.decodeSeconds + s.inferenceSeconds) / s.seconds);
}

} // namespace

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    const QStringList args = app.arguments();
    const int threads = setTorchThreads(args.value(1).toInt());
    const int frames = args.size() > 2 ? args[2].toInt() : 300;
    const QString x3d = args.value(3);
    const int x3dClips = args.size() > 4 ? args[4].toInt() : 16;
    const QStringList batches = args.size() > 5 ? args[5].split(QLatin1Char(',')) : QStringList{QStringLiteral("1"), QStringLiteral("8")};
    QTemporaryDir dir;
    const QString video = QDir(dir.path()).filePath(QStringLiteral("bench.mp4"));
    if (!writeVideo(video, frames)) {
        std::fprintf(stderr, "no H.264 (avc1) encoder in this OpenCV build\n");
        return 1;
    }
    std::printf("%s, %d torch threads, 640x480 H.264 video of %d frames\n\n", qPrintable(cpuModel()), threads, frames);

    const auto [decode, decodePre] = decodeRates(video);
    std::printf("| stage | frames/s |\n|---|---|\n| decode 640x480 H.264 (OpenCV) | %.0f |\n| decode + preprocess to 3x224x224 | %.0f |\n\n",
                decode, decodePre);

    // A small stand-in: one strided 3-D convolution (0.13 G multiply-adds per clip), 5-D output.
    const QString small = QDir(dir.path()).filePath(QStringLiteral("standin.pt"));
    if (auto ok = probe::saveScriptModule(small, QStringLiteral(
                                                     "def forward(self, x):\n"
                                                     "    w = torch.ones(192, 3, 3, 7, 7) * 0.001\n"
                                                     "    return torch.conv3d(x, w, None, [2, 8, 8], [1, 3, 3])\n"));
        !ok) {
        std::fprintf(stderr, "%s\n", qPrintable(ok.error()));
        return 1;
    }
    std::printf("| backbone, batch | clips | clips/s | decode s | inference s | wall s | overlap (decode+inference)/wall |\n"
                "|---|---|---|---|---|---|---|\n");
    printRun("small stand-in (1 conv3d), batch 8", extract(small, video, frames, 8));
    printRun("small stand-in, batch 8, --every 4", extract(small, video, frames, 8, 4));

    double x3dBest = 0;
    int x3dBestBatch = 0;
    const QString shortVideo = QDir(dir.path()).filePath(QStringLiteral("short.mp4"));
    if (!x3d.isEmpty() && writeVideo(shortVideo, x3dClips)) {
        for (const QString &b : batches) {
            const Run r = extract(x3d, shortVideo, x3dClips, b.toInt());
            if (!r.ok)
                return 1;
            printRun(qPrintable(QStringLiteral("X3D-M stand-in (%1), batch %2").arg(QFileInfo(x3d).fileName(), b)), r);
            const double rate = r.stats.clips / r.stats.seconds;
            if (rate > x3dBest) {
                x3dBest = rate;
                x3dBestBatch = b.toInt();
            }
        }
    }

    const double peak = probe::matmulGflops(2048, 5);
    // fvcore (pytorchvideo's model zoo table) counts a multiply-add as one FLOP.
    const double x3dFlop = 2 * 6.2e9;
    const double atPeak = peak * 1e9 / x3dFlop;
    const double perHour = 30.0 * 3600.0; // clips per hour of 30 fps video
    std::printf("\nfloat32 matmul 2048x2048 peak: %.1f GFLOP/s (%d threads)\n", peak, threads);
    std::printf("X3D-M: 6.2 G multiply-adds = 12.4 GFLOP per 16x224x224 clip -> at most %.2f clips/s at that peak\n\n", atPeak);
    std::printf("| one hour of 30 fps video (108000 clips) | --every 1 | --every 4 | --every 15 |\n|---|---|---|---|\n");
    std::printf("| at the matmul peak (lower bound) | %.1f h | %.1f h | %.1f h |\n", perHour / atPeak / 3600, perHour / atPeak / 3600 / 4,
                perHour / atPeak / 3600 / 15);
    if (x3dBest > 0)
        std::printf("| measured X3D-M-shaped network, batch %d (%.2f clips/s, %.0f%% of peak) | %.1f h | %.1f h | %.1f h |\n", x3dBestBatch, x3dBest,
                    100.0 * x3dBest / atPeak, perHour / x3dBest / 3600, perHour / x3dBest / 3600 / 4, perHour / x3dBest / 3600 / 15);
    return 0;
}
