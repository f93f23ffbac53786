// Feature extraction from video (docs/method.md, Features): clip indices (centring, edge padding, stride,
// --every), preprocessing (geometry, colour order, normalisation, bilinear with half-pixel
// centres), the ring buffer, and the whole engine on generated H.264 videos with stand-in
// TorchScript backbones whose outputs are known functions of their input clips; bad inputs; the
// dataset fill; cancel; and `xtas extract`'s error paths, exit codes and clean interruption.
#include "data/datasetmanifest.h"
#include "media/clipsampler.h"
#include "ml/backboneprobe.h"
#include "ml/featureextractor.h"
#include "testutil.h"

#include <QTemporaryDir>
#include <QJsonDocument>
#include <QtTest>

#include <numeric>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cmath>

using namespace xtas;

namespace {

// Output (B, 192): for every (channel c, clip position i), at 48 * s + 16 * c + i, s = 0: the
// spatial mean, 1: the top-left pixel, 2: the bottom-right pixel, 3: the pixel (H/2, W/3).
const QString kStatsModule = QStringLiteral(R"(
def forward(self, x):
    b = x.size(0)
    h = x.size(3)
    w = x.size(4)
    m = x.mean(dim=[3, 4]).reshape(b, -1)
    a = x[:, :, :, 0, 0].reshape(b, -1)
    z = x[:, :, :, h - 1, w - 1].reshape(b, -1)
    c = x[:, :, :, h // 2, w // 3].reshape(b, -1)
    return torch.cat([m, a, z, c], dim=1)
)");

// A 5-D output (B, 192, 16, H, W): channel k is input channel k % 3.
const QString kMapModule = QStringLiteral(R"(
def forward(self, x):
    return x.repeat(1, 64, 1, 1, 1)
)");

const QString kWrongSizeModule = QStringLiteral(R"(
def forward(self, x):
    return x.mean(dim=[3, 4]).reshape(x.size(0), -1)[:, 0:1].repeat(1, 100)
)");

// Slow enough (a chain of matmuls per batch) that a test can interrupt it.
const QString kSlowModule = QStringLiteral(R"(
def forward(self, x):
    a = torch.ones(256, 256)
    for i in range(30):
        a = torch.mm(a, a) * 0.001
    b = x.size(0)
    return x.mean(dim=[2, 3, 4]).repeat(1, 64) + a.sum() * 0.0
)");

constexpr int kW = 64, kH = 48;

// A video whose frames differ over time and space: a colour per frame, gradients across.
bool writeVideo(const QString &path, int frames, int width = kW, int height = kH)
{
    cv::VideoWriter writer(path.toStdString(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), 15.0, cv::Size(width, height));
    if (!writer.isOpened())
        return false;
    cv::Mat m(height, width, CV_8UC3);
    for (int t = 0; t < frames; ++t) {
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x)
                m.at<cv::Vec3b>(y, x) = cv::Vec3b(std::uint8_t((30 + 6 * t + x) % 256), std::uint8_t((220 - 5 * t + y) % 256),
                                                   std::uint8_t((90 + 3 * t + (x < width / 2 ? 0 : 60)) % 256));
        writer.write(m);
    }
    return true;
}

// The reference: the same file decoded by OpenCV here, every frame preprocessed.
std::vector<std::vector<float>> referenceFrames(const QString &path, const FramePreprocess &p)
{
    std::vector<std::vector<float>> frames;
    cv::VideoCapture cap(path.toStdString(), cv::CAP_FFMPEG);
    cv::Mat m;
    while (cap.read(m)) {
        frames.emplace_back(p.floatsPerFrame());
        preprocessBgrFrame(m.data, m.cols, m.rows, m.step, p, frames.back().data());
    }
    return frames;
}

// What kStatsModule gives for the clip centred on t, computed from the reference frames with
// the clip rule written out independently of clipFrameIndices.
std::vector<float> expectedStats(const std::vector<std::vector<float>> &frames, int t, int stride, int crop, bool clipEnd = false)
{
    const int T = int(frames.size());
    const std::size_t plane = std::size_t(crop) * std::size_t(crop);
    std::vector<float> out(192);
    for (int i = 0; i < 16; ++i) {
        const int f = std::clamp(t + (i - (clipEnd ? 15 : 8)) * stride, 0, T - 1);
        for (int c = 0; c < 3; ++c) {
            const float *p = frames[std::size_t(f)].data() + std::size_t(c) * plane;
            double sum = 0;
            for (std::size_t k = 0; k < plane; ++k)
                sum += p[k];
            const int at = 16 * c + i;
            out[std::size_t(at)] = float(sum / double(plane));
            out[std::size_t(48 + at)] = p[0];
            out[std::size_t(96 + at)] = p[plane - 1];
            out[std::size_t(144 + at)] = p[std::size_t(crop / 2) * std::size_t(crop) + std::size_t(crop / 3)];
        }
    }
    return out;
}

double maxColumnDiff(const FloatMatrix &m, int t, const std::vector<float> &expected)
{
    double worst = 0;
    for (int r = 0; r < m.rows(); ++r)
        worst = std::max(worst, double(std::abs(m.at(r, t) - expected[std::size_t(r)])));
    return worst;
}

ExtractOptions small(int stride = 1, int batch = 8, int every = 1)
{
    ExtractOptions o;
    o.crop = 32;
    o.shortSide = 36; // 64x48 -> 48x36, crop at (8, 2): a real resize and an off-centre crop
    o.stride = stride;
    o.batch = batch;
    o.every = every;
    return o;
}

// pytorchvideo's hub transform for X3D, written out in PyTorch (the same ops: /255, normalise,
// short_side_scale = interpolate bilinear align_corners=False, torchvision's centre crop), on a
// raw BGR frame; writes (3, crop * crop) float32.
const char kTorchTransform[] = R"(
import math, sys
import numpy as np, torch
src, out, w, h, side, crop = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5]), int(sys.argv[6])
bgr = np.fromfile(src, dtype=np.uint8).reshape(h, w, 3)
x = torch.from_numpy(bgr[:, :, ::-1].copy()).permute(2, 0, 1).float().unsqueeze(1)  # C, T=1, H, W
x = x / 255.0
mean = torch.tensor([0.45, 0.45, 0.45]).view(3, 1, 1, 1)
std = torch.tensor([0.225, 0.225, 0.225]).view(3, 1, 1, 1)
x = (x - mean) / std
c, t, hh, ww = x.shape
if ww < hh:
    nh, nw = int(math.floor((float(hh) / ww) * side)), side
else:
    nh, nw = side, int(math.floor((float(ww) / hh) * side))
x = torch.nn.functional.interpolate(x, size=(nh, nw), mode="bilinear", align_corners=False)
i = int(round((nh - crop) / 2.0))
j = int(round((nw - crop) / 2.0))
x = x[:, 0, i:i + crop, j:j + crop]
np.save(out, x.reshape(3, crop * crop).numpy().astype(np.float32))
)";

bool havePythonTorch()
{
    static const bool have = [] {
        QProcess p;
        p.start(QStringLiteral("/usr/bin/python3"), {QStringLiteral("-c"), QStringLiteral("import numpy, torch")});
        return p.waitForFinished(120000) && p.exitStatus() == QProcess::NormalExit && p.exitCode() == 0;
    }();
    return have;
}

// The largest |a - b| relative to the largest |b| (both of one shape).
double relativeDifference(const FloatMatrix &a, const FloatMatrix &b)
{
    double diff = 0, scale = 1e-30;
    for (std::int64_t i = 0; i < std::int64_t(a.rows()) * a.cols(); ++i) {
        diff = std::max(diff, double(std::abs(a.data()[i] - b.data()[i])));
        scale = std::max(scale, double(std::abs(b.data()[i])));
    }
    return diff / scale;
}

// Runs /usr/bin/python3 with `args`: empty when it succeeded, else what it printed.
QString runPython(const QStringList &args)
{
    QProcess p;
    p.setProcessChannelMode(QProcess::MergedChannels);
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("PYTHONDONTWRITEBYTECODE"), QStringLiteral("1")); // no __pycache__ in the checkout
    p.setProcessEnvironment(env);
    p.start(QStringLiteral("/usr/bin/python3"), args);
    if (p.waitForFinished(900000) && p.exitStatus() == QProcess::NormalExit && p.exitCode() == 0)
        return {};
    return QStringLiteral("python3 %1 failed: %2").arg(args.join(QLatin1Char(' ')), QString::fromUtf8(p.readAll()));
}

} // namespace

class TestFeatureExtraction : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase();
    void clipIndices_data();
    void clipIndices();
    void centres();
    void clipEndIndices();
    void assembler_data();
    void assembler();
    void geometry();
    void colourAndNormalisation();
    void cropOffset();
    void bilinearHalfPixel();
    void matchesPytorchvideoTransform_data();
    void matchesPytorchvideoTransform();
    void extractMatchesReference_data();
    void extractMatchesReference();
    void everyInterpolates();
    void clipEndFeaturesUseOnlyThePast();
    void pools5dOutput();
    void exportLayoutsAgree();
    void readsBackboneJson();
    void badInputs();
    void cancel();
    void fillsDataset();
    void keepsWhatAnotherExtractionRecorded();
    void datasetVideoShorterThanLabels();
    void cliErrors();
    void cliExtractsAndInterrupts();

private:
    QTemporaryDir m_dir;
    QString m_video;  // 30 frames, 64x48
    QString m_stats;  // backbones
    QString m_map;
    bool m_haveEncoder = false;
    QString path(const QString &name) const { return QDir(m_dir.path()).filePath(name); }
};

void TestFeatureExtraction::initTestCase()
{
    QVERIFY(m_dir.isValid());
    m_video = path(QStringLiteral("clip.mp4"));
    m_haveEncoder = writeVideo(m_video, 30);
    m_stats = path(QStringLiteral("stats.pt"));
    m_map = path(QStringLiteral("map.pt"));
    auto ok = probe::saveScriptModule(m_stats, kStatsModule);
    QVERIFY2(ok.ok(), qPrintable(ok.error()));
    ok = probe::saveScriptModule(m_map, kMapModule);
    QVERIFY2(ok.ok(), qPrintable(ok.error()));
}

#define REQUIRE_ENCODER()                                                                               \
    if (!m_haveEncoder)                                                                                 \
        do { QTest::qSkip("no H.264 (avc1) encoder in this OpenCV build", __FILE__, __LINE__); return; } while (false)

void TestFeatureExtraction::clipIndices_data()
{
    QTest::addColumn<int>("centre");
    QTest::addColumn<int>("frames");
    QTest::addColumn<int>("stride");
    QTest::addColumn<QVector<int>>("expected");
    QTest::newRow("centred") << 20 << 40 << 1 << QVector<int>{12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27};
    QTest::newRow("first frame") << 0 << 40 << 1 << QVector<int>{0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7};
    QTest::newRow("last frame") << 39 << 40 << 1 << QVector<int>{31, 32, 33, 34, 35, 36, 37, 38, 39, 39, 39, 39, 39, 39, 39, 39};
    QTest::newRow("stride 5") << 50 << 100 << 5 << QVector<int>{10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60, 65, 70, 75, 80, 85};
    QTest::newRow("stride 5 both edges") << 2 << 12 << 5 << QVector<int>{0, 0, 0, 0, 0, 0, 0, 0, 2, 7, 11, 11, 11, 11, 11, 11};
    QTest::newRow("one frame") << 0 << 1 << 2 << QVector<int>(16, 0);
}

void TestFeatureExtraction::clipIndices()
{
    QFETCH(int, centre);
    QFETCH(int, frames);
    QFETCH(int, stride);
    QFETCH(QVector<int>, expected);
    ClipSampling s;
    s.stride = stride;
    const std::vector<int> got = clipFrameIndices(centre, frames, s);
    QCOMPARE(QVector<int>(got.begin(), got.end()), expected);
    QCOMPARE(s.span(), 15 * stride + 1);
}

void TestFeatureExtraction::clipEndIndices()
{
    // Frame t last in its clip: t-15 .. t, the start padded with the first frame.
    ClipSampling s;
    s.clipEnd = true;
    std::vector<int> got = clipFrameIndices(20, 40, s);
    QCOMPARE(QVector<int>(got.begin(), got.end()), (QVector<int>{5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20}));
    got = clipFrameIndices(3, 40, s);
    QCOMPARE(QVector<int>(got.begin(), got.end()), (QVector<int>{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 2, 3}));
    s.stride = 2;
    got = clipFrameIndices(39, 40, s);
    QCOMPARE(got.back(), 39);
    QCOMPARE(got.front(), 9);
    QCOMPARE(s.lastOffset(), 0);
    QCOMPARE(s.span(), 31);
    QCOMPARE(s.placementName(), QStringLiteral("end"));
}

void TestFeatureExtraction::centres()
{
    QCOMPARE(computedCentres(10, 1), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
    QCOMPARE(computedCentres(10, 4), (std::vector<int>{0, 4, 8, 9}));
    QCOMPARE(computedCentres(9, 4), (std::vector<int>{0, 4, 8}));
    QCOMPARE(computedCentres(1, 30), (std::vector<int>{0}));
    QVERIFY(computedCentres(0, 1).empty());
}

void TestFeatureExtraction::assembler_data()
{
    QTest::addColumn<int>("frames");
    QTest::addColumn<int>("stride");
    QTest::addColumn<int>("every");
    QTest::addColumn<bool>("clipEnd");
    for (int frames : {1, 5, 16, 40, 97})
        for (int stride : {1, 2, 5})
            for (int every : {1, 3, 30})
                for (bool end : {false, true})
                    QTest::addRow("T%d s%d k%d %s", frames, stride, every, end ? "end" : "centre") << frames << stride << every << end;
}

void TestFeatureExtraction::assembler()
{
    // Frames of one float holding their index: every emitted clip must be exactly the indices.
    QFETCH(int, frames);
    QFETCH(int, stride);
    QFETCH(int, every);
    QFETCH(bool, clipEnd);
    ClipSampling s;
    s.stride = stride;
    s.every = every;
    s.clipEnd = clipEnd;
    ClipAssembler a(s, 1);
    std::vector<int> centres;
    bool exact = true;
    const ClipAssembler::Sink sink = [&](int centre, const std::vector<const float *> &clip) {
        centres.push_back(centre);
        const std::vector<int> want = clipFrameIndices(centre, frames, s);
        QCOMPARE(int(clip.size()), 16);
        for (int i = 0; i < 16; ++i)
            exact = exact && int(*clip[std::size_t(i)]) == want[std::size_t(i)];
    };
    for (int f = 0; f < frames; ++f) {
        *a.nextFrame() = float(f);
        a.commit(sink);
        // A clip is emitted as soon as its last frame arrived, not later.
        for (int c : centres)
            QVERIFY(c + s.lastOffset() <= f);
    }
    a.finish(sink);
    QVERIFY(exact);
    QCOMPARE(centres, computedCentres(frames, every));
    QCOMPARE(a.framesCommitted(), frames);
}

void TestFeatureExtraction::geometry()
{
    FramePreprocess p; // 256 / 224
    ResizeCrop g = resizeCropGeometry(640, 480, p);
    QCOMPARE(g.width, 341); // floor(640 / 480 * 256)
    QCOMPARE(g.height, 256);
    QCOMPARE(g.x, 58);      // (341 - 224) / 2 = 58.5, Python rounds half to even
    QCOMPARE(g.y, 16);
    g = resizeCropGeometry(480, 640, p);
    QCOMPARE(g.width, 256);
    QCOMPARE(g.height, 341);
    QCOMPARE(g.x, 16);
    QCOMPARE(g.y, 58);
    p.crop = 256;
    p.shortSide = 256;
    g = resizeCropGeometry(1920, 1080, p);
    QCOMPARE(g.width, 455);
    QCOMPARE(g.x, 100); // 99.5 -> 100 (even)
    QCOMPARE(g.y, 0);
    QCOMPARE(defaultShortSide(224), 256);
    QCOMPARE(defaultShortSide(160), 182); // the pytorchvideo hub's X3D-S/XS
    QCOMPARE(defaultShortSide(256), 256); // docs/method.md, Features: short side 256, crop 256
    QCOMPARE(defaultShortSide(312), 312);
}

void TestFeatureExtraction::colourAndNormalisation()
{
    // A solid BGR frame: every output plane is constant, R first, (v / 255 - mean) / std.
    cv::Mat m(240, 320, CV_8UC3, cv::Scalar(10, 100, 200)); // B, G, R
    FramePreprocess p;
    p.mean = {{0.5f, 0.4f, 0.3f}};
    p.stddev = {{0.2f, 0.25f, 0.3f}};
    std::vector<float> out(p.floatsPerFrame());
    preprocessBgrFrame(m.data, m.cols, m.rows, m.step, p, out.data());
    const float want[3] = {(200 / 255.0f - 0.5f) / 0.2f, (100 / 255.0f - 0.4f) / 0.25f, (10 / 255.0f - 0.3f) / 0.3f};
    const std::size_t plane = 224 * 224;
    for (int c = 0; c < 3; ++c)
        for (std::size_t k = 0; k < plane; k += 997)
            QVERIFY2(std::abs(out[std::size_t(c) * plane + k] - want[c]) < 1e-5, qPrintable(QStringLiteral("channel %1").arg(c)));
}

void TestFeatureExtraction::cropOffset()
{
    // 300x224 with short side 224: no resize, the crop starts at x = 38 (76 / 2).
    cv::Mat m(224, 300, CV_8UC3);
    for (int y = 0; y < 224; ++y)
        for (int x = 0; x < 300; ++x)
            m.at<cv::Vec3b>(y, x) = cv::Vec3b(std::uint8_t(y), 0, std::uint8_t(x % 256));
    FramePreprocess p;
    p.shortSide = 224;
    p.mean = {{0, 0, 0}};
    p.stddev = {{1, 1, 1}};
    std::vector<float> out(p.floatsPerFrame());
    preprocessBgrFrame(m.data, m.cols, m.rows, m.step, p, out.data());
    const std::size_t plane = 224 * 224;
    for (int y : {0, 100, 223})
        for (int x : {0, 1, 150, 223}) {
            QCOMPARE(out[std::size_t(y) * 224 + std::size_t(x)] * 255.0f, float((38 + x) % 256)); // R = x
            QCOMPARE(out[2 * plane + std::size_t(y) * 224 + std::size_t(x)] * 255.0f, float(y)); // B = y
        }
}

void TestFeatureExtraction::bilinearHalfPixel()
{
    // A 2x downscale with half-pixel centres averages pixel pairs: columns alternating 50/100 give
    // 75 everywhere (align_corners=True or nearest would not).
    cv::Mat m(64, 128, CV_8UC3);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 128; ++x)
            m.at<cv::Vec3b>(y, x) = cv::Vec3b(0, std::uint8_t(x % 2 ? 100 : 50), 0);
    FramePreprocess p;
    p.shortSide = 32;
    p.crop = 32;
    p.mean = {{0, 0, 0}};
    p.stddev = {{1, 1, 1}};
    std::vector<float> out(p.floatsPerFrame());
    preprocessBgrFrame(m.data, m.cols, m.rows, m.step, p, out.data());
    QCOMPARE(resizeCropGeometry(128, 64, p).width, 64);
    for (std::size_t k = 0; k < 32 * 32; ++k)
        QVERIFY(std::abs(out[32 * 32 + k] * 255.0f - 75.0f) < 1e-3);
}

void TestFeatureExtraction::matchesPytorchvideoTransform_data()
{
    QTest::addColumn<int>("width");
    QTest::addColumn<int>("height");
    QTest::addColumn<int>("shortSide");
    QTest::addColumn<int>("crop");
    QTest::newRow("640x480, 256/224") << 640 << 480 << 256 << 224;
    QTest::newRow("480x640, 256/224") << 480 << 640 << 256 << 224;
    QTest::newRow("333x250, 256/256 (upscale)") << 333 << 250 << 256 << 256;
    QTest::newRow("100x75, 36/32") << 100 << 75 << 36 << 32;
}

void TestFeatureExtraction::matchesPytorchvideoTransform()
{
    if (!havePythonTorch()) {
        QTest::qSkip("/usr/bin/python3 has no numpy/torch (apt install python3-torch): PyTorch cross-check skipped", __FILE__, __LINE__);
        return;
    }
    QFETCH(int, width);
    QFETCH(int, height);
    QFETCH(int, shortSide);
    QFETCH(int, crop);
    // Random texture: every interpolation weight matters.
    cv::Mat m(height, width, CV_8UC3);
    cv::randu(m, cv::Scalar(0, 0, 0), cv::Scalar(256, 256, 256));
    const QString raw = path(QStringLiteral("frame_%1x%2.bgr").arg(width).arg(height));
    const QString npy = path(QStringLiteral("frame_%1x%2.npy").arg(width).arg(height));
    test::writeFile(raw, QByteArray(reinterpret_cast<const char *>(m.data), int(m.total() * 3)));
    QProcess p;
    p.setProcessChannelMode(QProcess::MergedChannels);
    p.start(QStringLiteral("/usr/bin/python3"), {QStringLiteral("-c"), QString::fromLatin1(kTorchTransform), raw, npy, QString::number(width),
                                                 QString::number(height), QString::number(shortSide), QString::number(crop)});
    QVERIFY(p.waitForFinished(120000));
    QVERIFY2(p.exitCode() == 0, p.readAll().constData());
    auto want = readNpyMatrix(npy);
    QVERIFY2(want.ok(), qPrintable(want.error()));
    FramePreprocess pre;
    pre.shortSide = shortSide;
    pre.crop = crop;
    std::vector<float> got(pre.floatsPerFrame());
    preprocessBgrFrame(m.data, m.cols, m.rows, m.step, pre, got.data());
    QCOMPARE(want->rows() * want->cols(), int(got.size()));
    double worst = 0;
    for (std::size_t k = 0; k < got.size(); ++k)
        worst = std::max(worst, double(std::abs(got[k] - want->data()[k])));
    qInfo("max abs difference to PyTorch: %.2e", worst);
    QVERIFY2(worst < 5e-4, qPrintable(QStringLiteral("max abs difference %1").arg(worst))); // a pixel of shift gives ~1
}

void TestFeatureExtraction::extractMatchesReference_data()
{
    QTest::addColumn<int>("stride");
    QTest::addColumn<int>("batch");
    QTest::newRow("stride 1, batch 8") << 1 << 8;
    QTest::newRow("stride 1, batch 1") << 1 << 1;
    QTest::newRow("stride 2, batch 7") << 2 << 7;
    QTest::newRow("stride 5, batch 30") << 5 << 30;
    QTest::newRow("stride 5, batch 64") << 5 << 64;
}

void TestFeatureExtraction::extractMatchesReference()
{
    REQUIRE_ENCODER();
    QFETCH(int, stride);
    QFETCH(int, batch);
    auto fx = FeatureExtractor::open(m_stats, small(stride, batch));
    QVERIFY2(fx.ok(), qPrintable(fx.error()));
    QCOMPARE(fx->options().crop, 32);
    QCOMPARE(fx->options().shortSide, 36);
    std::vector<ExtractProgress> reports;
    ExtractStats stats;
    auto features = fx->extract(m_video, -1, [&](const ExtractProgress &p) { reports.push_back(p); }, nullptr, &stats);
    QVERIFY2(features.ok(), qPrintable(features.error()));
    QCOMPARE(features->rows(), 192);
    QCOMPARE(features->cols(), 30);
    const auto ref = referenceFrames(m_video, fx->preprocess());
    QCOMPARE(int(ref.size()), 30);
    for (int t = 0; t < 30; ++t) {
        const double diff = maxColumnDiff(*features, t, expectedStats(ref, t, stride, 32));
        QVERIFY2(diff < 1e-4, qPrintable(QStringLiteral("frame %1: max abs diff %2").arg(t).arg(diff)));
    }
    // One report per batch, then the final one.
    QCOMPARE(int(reports.size()), (30 + batch - 1) / batch + 1);
    QCOMPARE(reports.back().frames, 30);
    QCOMPARE(reports.back().clips, 30);
    QCOMPARE(stats.clips, 30);
    QCOMPARE(stats.frames, 30);
    for (std::size_t i = 1; i < reports.size(); ++i)
        QVERIFY(reports[i].frames >= reports[i - 1].frames);
}

void TestFeatureExtraction::everyInterpolates()
{
    REQUIRE_ENCODER();
    auto all = FeatureExtractor::open(m_stats, small(1, 4, 1));
    auto sparse = FeatureExtractor::open(m_stats, small(1, 4, 7));
    QVERIFY(all.ok() && sparse.ok());
    auto a = all->extract(m_video);
    ExtractStats stats;
    auto s = sparse->extract(m_video, -1, {}, nullptr, &stats);
    QVERIFY2(a.ok() && s.ok(), qPrintable(a.error() + s.error()));
    QCOMPARE(s->cols(), 30);
    QCOMPARE(stats.clips, 6); // 0, 7, 14, 21, 28 and the last frame 29
    const std::vector<int> computed{0, 7, 14, 21, 28, 29};
    for (int t = 0; t < 30; ++t) {
        const auto hi = std::upper_bound(computed.begin(), computed.end(), t);
        const int b = hi == computed.end() ? 29 : *hi, lo = *std::prev(hi);
        for (int r = 0; r < 192; ++r) {
            const float want = t == lo ? a->at(r, t) : a->at(r, lo) + (a->at(r, b) - a->at(r, lo)) * float(t - lo) / float(b - lo);
            QVERIFY2(std::abs(s->at(r, t) - want) < 1e-4, qPrintable(QStringLiteral("frame %1 row %2").arg(t).arg(r)));
        }
    }
}

void TestFeatureExtraction::clipEndFeaturesUseOnlyThePast()
{
    REQUIRE_ENCODER();
    ExtractOptions o = small(2, 1);
    o.clipEnd = true;
    auto fx = FeatureExtractor::open(m_stats, o);
    QVERIFY2(fx.ok(), qPrintable(fx.error()));
    std::vector<int> order;
    std::vector<std::vector<float>> streamed;
    auto features = fx->extract(m_video, -1, {}, nullptr, nullptr, [&](int frame, const float *f) {
        order.push_back(frame);
        streamed.emplace_back(f, f + 192);
    });
    QVERIFY2(features.ok(), qPrintable(features.error()));
    const auto ref = referenceFrames(m_video, fx->preprocess());
    for (int t = 0; t < 30; ++t) {
        const double diff = maxColumnDiff(*features, t, expectedStats(ref, t, 2, 32, true));
        QVERIFY2(diff < 1e-4, qPrintable(QStringLiteral("frame %1: max abs diff %2").arg(t).arg(diff)));
        for (int r = 0; r < 192; ++r)
            QCOMPARE(streamed[std::size_t(t)][std::size_t(r)], features->at(r, t));
    }
    std::vector<int> frames(30);
    std::iota(frames.begin(), frames.end(), 0);
    QCOMPARE(order, frames); // one feature per frame, in frame order, as each frame arrives
    const QJsonObject info = fx->describe(30);
    QCOMPARE(info.value(QStringLiteral("placement")).toString(), QStringLiteral("end"));
    QCOMPARE(info.value(QStringLiteral("stride")).toInt(), 2);
    QCOMPARE(info.value(QStringLiteral("every")).toInt(), 1);
}

// tools/export_x3d.py's three layouts of X3D (tools/backbone_export.py): the converter's and the
// depthwise swap's own checks against the eager network, then the X3D-M stand-in exported all
// three ways and run by the extractor on the same video, at batch 1 and 3: the same features
// within float32 rounding.
void TestFeatureExtraction::exportLayoutsAgree()
{
    REQUIRE_ENCODER();
    if (!havePythonTorch())
        QSKIP("/usr/bin/python3 has no torch (apt install python3-torch): the backbone export is not checked");
    QString failure = runPython({QStringLiteral(XTAS_SOURCE_DIR "/tests/check_depthwise2d.py")});
    QVERIFY2(failure.isEmpty(), qPrintable(failure));
    failure = runPython({QStringLiteral(XTAS_SOURCE_DIR "/tests/check_framesinbatch.py")});
    QVERIFY2(failure.isEmpty(), qPrintable(failure));
    const QString standIn = QStringLiteral(XTAS_SOURCE_DIR "/bench/x3d_standin.py");
    QHash<QString, QString> files;
    for (const QString &layout : {QStringLiteral("frames"), QStringLiteral("depthwise2d"), QStringLiteral("conv3d")}) {
        files[layout] = path(QStringLiteral("x3d_%1.pt").arg(layout));
        failure = runPython({standIn, files[layout], QStringLiteral("--crop"), QStringLiteral("32"), QStringLiteral("--layout"), layout});
        QVERIFY2(failure.isEmpty(), qPrintable(failure));
    }
    auto reference = FeatureExtractor::open(files[QStringLiteral("conv3d")], small(1, 1));
    auto planar = FeatureExtractor::open(files[QStringLiteral("depthwise2d")], small(1, 1));
    auto frames = FeatureExtractor::open(files[QStringLiteral("frames")], small(1, 1));
    auto frames3 = FeatureExtractor::open(files[QStringLiteral("frames")], small(1, 3));
    QVERIFY2(reference.ok() && planar.ok() && frames.ok() && frames3.ok(),
             qPrintable(reference.error() + planar.error() + frames.error() + frames3.error()));
    const auto r = reference->extract(m_video), p = planar->extract(m_video), f = frames->extract(m_video), f3 = frames3->extract(m_video);
    QVERIFY2(r.ok() && p.ok() && f.ok() && f3.ok(), qPrintable(r.error() + p.error() + f.error() + f3.error()));
    for (const auto *m : {&*r, &*p, &*f, &*f3}) {
        QCOMPARE(m->rows(), 192);
        QCOMPARE(m->cols(), 30);
    }
    const double byPlanar = relativeDifference(*p, *r), byFrames = relativeDifference(*f, *r), byBatch = relativeDifference(*f3, *f);
    qInfo("against the conv3d export: depthwise2d %.1e, frames %.1e; frames at batch 3 against 1 %.1e (relative)", byPlanar, byFrames, byBatch);
    QVERIFY2(byPlanar < 1e-5, qPrintable(QString::number(byPlanar)));
    QVERIFY2(byFrames < 1e-5, qPrintable(QString::number(byFrames)));
    QVERIFY2(byBatch < 1e-5, qPrintable(QString::number(byBatch)));

    // At crop 96 the frames are wide enough (48 to 3 pixels) for the depthwise kernel's runs of 8
    // outputs, stride 1 and 2 (ml/x3dkernels.h), which crop 32 never reaches.
    ExtractOptions wide = small(1, 2);
    wide.crop = 96;
    wide.shortSide = 108;
    auto planarWide = FeatureExtractor::open(files[QStringLiteral("depthwise2d")], wide);
    auto framesWide = FeatureExtractor::open(files[QStringLiteral("frames")], wide);
    QVERIFY2(planarWide.ok() && framesWide.ok(), qPrintable(planarWide.error() + framesWide.error()));
    const auto pw = planarWide->extract(m_video), fw = framesWide->extract(m_video);
    QVERIFY2(pw.ok() && fw.ok(), qPrintable(pw.error() + fw.error()));
    const double byWide = relativeDifference(*fw, *pw);
    qInfo("at crop 96, frames against depthwise2d %.1e (relative)", byWide);
    QVERIFY2(byWide < 1e-5, qPrintable(QString::number(byWide)));
}

void TestFeatureExtraction::pools5dOutput()
{
    REQUIRE_ENCODER();
    auto fx = FeatureExtractor::open(m_map, small(2, 5));
    QVERIFY2(fx.ok(), qPrintable(fx.error()));
    auto features = fx->extract(m_video);
    QVERIFY2(features.ok(), qPrintable(features.error()));
    const auto ref = referenceFrames(m_video, fx->preprocess());
    for (int t : {0, 3, 15, 29}) {
        const std::vector<float> st = expectedStats(ref, t, 2, 32);
        for (int k = 0; k < 192; ++k) {
            double mean = 0;
            for (int i = 0; i < 16; ++i)
                mean += st[std::size_t(16 * (k % 3) + i)] / 16.0;
            QVERIFY2(std::abs(features->at(k, t) - mean) < 1e-4, qPrintable(QStringLiteral("frame %1 channel %2").arg(t).arg(k)));
        }
    }
}

void TestFeatureExtraction::readsBackboneJson()
{
    const QString pt = path(QStringLiteral("json/tiny.pt"));
    QVERIFY(probe::saveScriptModule(pt, QStringLiteral("def forward(self, x):\n    return x.mean(dim=[2, 3, 4]).repeat(1, 16)\n")).ok());
    test::writeFile(path(QStringLiteral("json/tiny.json")),
                    R"({"model": "tiny", "clip_length": 8, "output_dim": 48,
                        "preprocessing": {"color": "rgb", "scale": 255, "mean": [0.4, 0.5, 0.6], "std": 0.3, "crop": 24, "short_side": 30}})");
    auto fx = FeatureExtractor::open(pt);
    QVERIFY2(fx.ok(), qPrintable(fx.error()));
    QCOMPARE(fx->backbone().model, QStringLiteral("tiny"));
    QCOMPARE(fx->sampling().clipLength, 8);
    QCOMPARE(fx->outputDim(), 48);
    QCOMPARE(fx->options().crop, 24);
    QCOMPARE(fx->options().shortSide, 30);
    QCOMPARE(fx->preprocess().mean[2], 0.6f);
    QCOMPARE(fx->preprocess().stddev[1], 0.3f);
    // Another crop than the JSON's: its short side no longer applies, the default rule does.
    ExtractOptions o;
    o.crop = 224;
    auto other = FeatureExtractor::open(pt, o);
    QVERIFY2(other.ok(), qPrintable(other.error()));
    QCOMPARE(other->options().shortSide, 256);
    if (m_haveEncoder) {
        auto f = fx->extract(m_video);
        QVERIFY2(f.ok(), qPrintable(f.error()));
        QCOMPARE(f->rows(), 48);
        QCOMPARE(f->cols(), 30);
    }
    // A bad field names the JSON file and the field.
    test::writeFile(path(QStringLiteral("json/tiny.json")), R"({"preprocessing": {"crop": 24, "short_side": 16}})");
    auto bad = FeatureExtractor::open(pt);
    QVERIFY(!bad.ok());
    QVERIFY2(bad.error().contains(path(QStringLiteral("json/tiny.json"))) && bad.error().contains(QLatin1String("short_side")), qPrintable(bad.error()));
    test::writeFile(path(QStringLiteral("json/tiny.json")), R"({"output_dim": "many"})");
    bad = FeatureExtractor::open(pt);
    QVERIFY2(!bad.ok() && bad.error().contains(QLatin1String("$.output_dim")), qPrintable(bad.error()));
    test::writeFile(path(QStringLiteral("json/tiny.json")), R"({"output_dim": 48,)");
    bad = FeatureExtractor::open(pt);
    QVERIFY2(!bad.ok() && bad.error().contains(QLatin1String("tiny.json: offset")), qPrintable(bad.error()));
}

void TestFeatureExtraction::badInputs()
{
    const QString missing = path(QStringLiteral("nothing.pt"));
    auto fx = FeatureExtractor::open(missing);
    QVERIFY2(!fx.ok() && fx.error().contains(missing) && fx.error().contains(QLatin1String("not found")), qPrintable(fx.error()));

    const QString text = path(QStringLiteral("text.pt"));
    test::writeFile(text, "not a model");
    fx = FeatureExtractor::open(text);
    QVERIFY2(!fx.ok() && fx.error().contains(text) && fx.error().contains(QLatin1String("not a TorchScript module")), qPrintable(fx.error()));

    const QString wrong = path(QStringLiteral("wrong.pt"));
    QVERIFY(probe::saveScriptModule(wrong, kWrongSizeModule).ok());
    fx = FeatureExtractor::open(wrong, small());
    QVERIFY2(!fx.ok() && fx.error().contains(wrong) && fx.error().contains(QLatin1String("(1, 100)")) &&
                 fx.error().contains(QLatin1String("(1, 3, 16, 32, 32)")) && fx.error().contains(QLatin1String("192")),
             qPrintable(fx.error()));

    const QString failing = path(QStringLiteral("failing.pt"));
    QVERIFY(probe::saveScriptModule(failing, QStringLiteral("def forward(self, x):\n    return x.reshape(7, -1)\n")).ok());
    fx = FeatureExtractor::open(failing, small());
    QVERIFY2(!fx.ok() && fx.error().contains(failing) && fx.error().contains(QLatin1String("fails")), qPrintable(fx.error()));

    ExtractOptions tooSmall = small();
    tooSmall.shortSide = 20;
    fx = FeatureExtractor::open(m_stats, tooSmall);
    QVERIFY2(!fx.ok() && fx.error().contains(QLatin1String("smaller than the crop")), qPrintable(fx.error()));

    fx = FeatureExtractor::open(m_stats, small());
    QVERIFY(fx.ok());
    const QString noVideo = path(QStringLiteral("missing.mp4"));
    auto f = fx->extract(noVideo);
    QVERIFY2(!f.ok() && f.error().contains(noVideo) && f.error().contains(QLatin1String("not found")), qPrintable(f.error()));
    const QString garbage = path(QStringLiteral("garbage.mp4"));
    test::writeFile(garbage, QByteArray(4096, 'x'));
    f = fx->extract(garbage);
    QVERIFY2(!f.ok() && f.error().contains(garbage), qPrintable(f.error()));
    if (m_haveEncoder) {
        f = fx->extract(m_video, 35);
        QVERIFY2(!f.ok() && f.error().contains(m_video) && f.error().contains(QLatin1String("ends after 30 frames")) &&
                     f.error().contains(QLatin1String("35")),
                 qPrintable(f.error()));
        f = fx->extract(m_video, 27);
        QVERIFY2(!f.ok() && f.error().contains(m_video) && f.error().contains(QLatin1String("more than 27 frames")), qPrintable(f.error()));
        f = fx->extract(m_video, 30);
        QVERIFY2(f.ok(), qPrintable(f.error()));
    }
}

void TestFeatureExtraction::cancel()
{
    REQUIRE_ENCODER();
    auto fx = FeatureExtractor::open(m_stats, small(1, 2));
    QVERIFY(fx.ok());
    std::atomic<bool> stop{false};
    int reports = 0;
    auto f = fx->extract(m_video, -1, [&](const ExtractProgress &) { ++reports; stop = true; }, &stop);
    QVERIFY(!f.ok());
    QVERIFY2(f.error().contains(QLatin1String("interrupted")) && f.error().contains(m_video), qPrintable(f.error()));
    QCOMPARE(reports, 1);
    // Cancelled before it starts: nothing runs.
    f = fx->extract(m_video, -1, {}, &stop);
    QVERIFY(!f.ok() && f.error().contains(QLatin1String("interrupted")));
    // The extractor stays usable.
    stop = false;
    f = fx->extract(m_video, -1, {}, &stop);
    QVERIFY2(f.ok(), qPrintable(f.error()));
}

namespace {

// A dataset.json with robot demo d1 (left: video + labels, no features; right: video + labels +
// features already there) and hand demo h1 (labels only, no video).
QString makeDataset(const QString &root, const QString &video, int labelFrames)
{
    Dataset ds;
    ds.root = root;
    ds.vocabulary = Vocabulary({QStringLiteral("a"), QStringLiteral("b")});
    QDir().mkpath(root + QStringLiteral("/videos"));
    QFile::copy(video, root + QStringLiteral("/videos/d1_left.mp4"));
    QFile::copy(video, root + QStringLiteral("/videos/d1_right.mp4"));
    QByteArray labels;
    for (int t = 0; t < labelFrames; ++t)
        labels += t < labelFrames / 2 ? "a\n" : "b\n";
    test::writeFile(root + QStringLiteral("/mapping.txt"), "0 a\n1 b\n");
    Demonstration d;
    d.id = QStringLiteral("d1");
    for (const QString &view : {QStringLiteral("left"), QStringLiteral("right")}) {
        StreamInfo s;
        s.name = QStringLiteral("d1_") + view;
        s.view = view;
        s.video = QStringLiteral("videos/%1.mp4").arg(s.name);
        s.labels = QStringLiteral("groundTruth/%1.txt").arg(s.name);
        s.splits = {QStringLiteral("robot_train")};
        test::writeFile(root + QLatin1Char('/') + s.labels, labels);
        if (view == QLatin1String("right")) {
            s.features = QStringLiteral("features/d1_right.npy");
            if (!writeNpy(root + QStringLiteral("/features/d1_right.npy"), FloatMatrix(192, labelFrames, 7.0f)))
                return QString();
        }
        d.streams.push_back(s);
    }
    ds.demonstrations.push_back(d);
    Demonstration h;
    h.id = QStringLiteral("h1");
    h.domain = Domain::Hand;
    StreamInfo s;
    s.name = QStringLiteral("h1");
    s.labels = QStringLiteral("groundTruth/h1.txt");
    s.splits = {QStringLiteral("hand_train")};
    test::writeFile(root + QStringLiteral("/groundTruth/h1.txt"), labels);
    h.streams.push_back(s);
    ds.demonstrations.push_back(h);
    if (!writeManifest(ds))
        return QString();
    return root;
}

} // namespace

void TestFeatureExtraction::fillsDataset()
{
    REQUIRE_ENCODER();
    const QString root = makeDataset(path(QStringLiteral("ds")), m_video, 30);
    QVERIFY(!root.isEmpty());
    auto ds = Dataset::open(root);
    QVERIFY2(ds.ok(), qPrintable(ds.error()));
    auto fx = FeatureExtractor::open(m_stats, small(1, 8));
    QVERIFY(fx.ok());
    std::vector<DatasetExtractProgress> reports;
    auto r = extractDatasetFeatures(*ds, *fx, {}, [&](const DatasetExtractProgress &p) { reports.push_back(p); });
    QVERIFY2(r.ok(), qPrintable(r.error()));
    QCOMPARE(r->written, QStringList{QStringLiteral("d1_left")});
    QCOMPARE(r->present, QStringList{QStringLiteral("d1_right")});
    QCOMPARE(r->noVideo, QStringList{QStringLiteral("h1")});
    QVERIFY(!reports.empty());
    QCOMPARE(reports.back().framesDone, qint64(30));
    QCOMPARE(reports.back().framesTotal, qint64(30));
    QCOMPARE(reports.back().streams, 1);
    // The manifest names the new file; the features equal a direct extraction.
    auto reopened = Dataset::open(root);
    QVERIFY2(reopened.ok(), qPrintable(reopened.error()));
    QCOMPARE(reopened->stream(reopened->find(QStringLiteral("d1_left"))).features, QStringLiteral("features/d1_left.npy"));
    // How the features were made: beside the .npy and in the manifest.
    const QJsonObject clip = reopened->stream(reopened->find(QStringLiteral("d1_left"))).featureClip;
    QCOMPARE(clip.value(QStringLiteral("placement")).toString(), QStringLiteral("centre"));
    QCOMPARE(clip.value(QStringLiteral("every")).toInt(), 1);
    QCOMPARE(clip.value(QStringLiteral("stride")).toInt(), 1);
    const QJsonObject sidecar = QJsonDocument::fromJson(test::readFile(QDir(root).filePath(QStringLiteral("features/d1_left.json")))).object();
    QCOMPARE(sidecar.value(QStringLiteral("schema")).toString(), QStringLiteral("xtas-features"));
    QCOMPARE(sidecar.value(QStringLiteral("frames")).toInt(), 30);
    QCOMPARE(sidecar.value(QStringLiteral("clip_length")).toInt(), 16);
    auto written = reopened->loadFeatures(reopened->find(QStringLiteral("d1_left")));
    QVERIFY2(written.ok(), qPrintable(written.error()));
    auto direct = fx->extract(m_video);
    QVERIFY(direct.ok());
    QCOMPARE(written->rows(), 192);
    QCOMPARE(written->cols(), 30);
    QVERIFY(std::equal(direct->data(), direct->data() + 192 * 30, written->data()));
    // Nothing left to do; --overwrite recomputes the existing one too; a split limits the job.
    r = extractDatasetFeatures(*reopened, *fx, {});
    QVERIFY(r.ok() && r->written.isEmpty());
    DatasetExtractOptions o;
    o.overwrite = true;
    o.split = QStringLiteral("robot_train");
    r = extractDatasetFeatures(*reopened, *fx, o);
    QVERIFY2(r.ok(), qPrintable(r.error()));
    QCOMPARE(r->written, (QStringList{QStringLiteral("d1_left"), QStringLiteral("d1_right")}));
    QVERIFY(r->noVideo.isEmpty());
    o.split = QStringLiteral("nope");
    r = extractDatasetFeatures(*reopened, *fx, o);
    QVERIFY2(!r.ok() && r.error().contains(QLatin1String("nope")), qPrintable(r.error()));
}

void TestFeatureExtraction::keepsWhatAnotherExtractionRecorded()
{
    // A second xtas extract (another split, not a shard) records h1's features in dataset.json
    // while this one is busy with d1_left: both entries must be there afterwards.
    REQUIRE_ENCODER();
    const QString root = makeDataset(path(QStringLiteral("ds-concurrent")), m_video, 30);
    QVERIFY(!root.isEmpty());
    auto ds = Dataset::open(root);
    QVERIFY2(ds.ok(), qPrintable(ds.error()));
    auto fx = FeatureExtractor::open(m_stats, small(1, 8));
    QVERIFY(fx.ok());
    bool otherWrote = false;
    QString otherError;
    const auto other = [&](const DatasetExtractProgress &) {
        if (otherWrote)
            return;
        otherWrote = true;
        auto onDisk = Dataset::open(root);
        if (!onDisk) {
            otherError = onDisk.error();
            return;
        }
        onDisk->demonstrations[1].streams[0].features = QStringLiteral("features/h1.npy");
        if (!writeNpy(root + QStringLiteral("/features/h1.npy"), FloatMatrix(192, 30, 1.0f)))
            otherError = QStringLiteral("cannot write features/h1.npy");
        else if (auto ok = writeManifest(*onDisk); !ok)
            otherError = ok.error();
    };
    DatasetExtractOptions o;
    o.split = QStringLiteral("robot_train");
    auto r = extractDatasetFeatures(*ds, *fx, o, other);
    QVERIFY2(r.ok(), qPrintable(r.error()));
    QVERIFY2(otherWrote && otherError.isEmpty(), qPrintable(otherError));
    QCOMPARE(r->written, QStringList{QStringLiteral("d1_left")});
    auto reopened = Dataset::open(root);
    QVERIFY2(reopened.ok(), qPrintable(reopened.error()));
    QCOMPARE(reopened->stream(reopened->find(QStringLiteral("d1_left"))).features, QStringLiteral("features/d1_left.npy"));
    QCOMPARE(reopened->stream(reopened->find(QStringLiteral("h1"))).features, QStringLiteral("features/h1.npy"));
}

void TestFeatureExtraction::datasetVideoShorterThanLabels()
{
    REQUIRE_ENCODER();
    const QString root = makeDataset(path(QStringLiteral("short")), m_video, 33);
    QVERIFY(!root.isEmpty());
    auto ds = Dataset::open(root);
    QVERIFY(ds.ok());
    auto fx = FeatureExtractor::open(m_stats, small());
    QVERIFY(fx.ok());
    auto r = extractDatasetFeatures(*ds, *fx, {});
    QVERIFY(!r.ok());
    QVERIFY2(r.error().contains(root + QStringLiteral("/videos/d1_left.mp4")) && r.error().contains(QLatin1String("ends after 30 frames")) &&
                 r.error().contains(QLatin1String("33")) && r.error().contains(QLatin1String("groundTruth/d1_left.txt")),
             qPrintable(r.error()));
    QVERIFY(!QFileInfo::exists(root + QStringLiteral("/features/d1_left.npy")));
    auto reopened = Dataset::open(root);
    QVERIFY(reopened.ok());
    QVERIFY(reopened->stream(reopened->find(QStringLiteral("d1_left"))).features.isEmpty());
}

void TestFeatureExtraction::cliErrors()
{
    const QString out = path(QStringLiteral("cli/out.npy"));
    // Usage errors: 2.
    test::Run r = test::runXtas({QStringLiteral("extract"), QStringLiteral("--video"), m_video, QStringLiteral("--out"), out});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains(QLatin1String("--backbone is required")), qPrintable(r.err));
    r = test::runXtas({QStringLiteral("extract"), QStringLiteral("--backbone"), m_stats, QStringLiteral("--video"), m_video});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains(QLatin1String("--out")), qPrintable(r.err));
    r = test::runXtas({QStringLiteral("extract"), QStringLiteral("--backbone"), m_stats, QStringLiteral("--video"), m_video,
                       QStringLiteral("--data"), m_dir.path(), QStringLiteral("--out"), out});
    QCOMPARE(r.code, 2);
    r = test::runXtas({QStringLiteral("extract"), QStringLiteral("--backbone"), m_stats, QStringLiteral("--video"), m_video,
                       QStringLiteral("--out"), out, QStringLiteral("--every"), QStringLiteral("0")});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains(QLatin1String("--every")), qPrintable(r.err));
    // Bad input: 1, the message names the file.
    const QString missing = path(QStringLiteral("cli/none.pt"));
    r = test::runXtas({QStringLiteral("extract"), QStringLiteral("--backbone"), missing, QStringLiteral("--video"), m_video, QStringLiteral("--out"), out});
    QCOMPARE(r.code, 1);
    QVERIFY2(r.err.contains(missing) && r.err.contains(QLatin1String("not found")), qPrintable(r.err));
    const QString wrong = path(QStringLiteral("cli/wrong.pt"));
    QVERIFY(probe::saveScriptModule(wrong, kWrongSizeModule).ok());
    r = test::runXtas({QStringLiteral("extract"), QStringLiteral("--backbone"), wrong, QStringLiteral("--video"), m_video, QStringLiteral("--out"), out,
                       QStringLiteral("--crop"), QStringLiteral("32")});
    QCOMPARE(r.code, 1);
    QVERIFY2(r.err.contains(wrong) && r.err.contains(QLatin1String("(1, 100)")), qPrintable(r.err));
    const QString garbage = path(QStringLiteral("cli/garbage.mp4"));
    test::writeFile(garbage, QByteArray(4096, 'x'));
    r = test::runXtas({QStringLiteral("extract"), QStringLiteral("--backbone"), m_stats, QStringLiteral("--video"), garbage, QStringLiteral("--out"), out,
                       QStringLiteral("--crop"), QStringLiteral("32")});
    QCOMPARE(r.code, 1);
    QVERIFY2(r.err.contains(garbage), qPrintable(r.err));
    if (m_haveEncoder) {
        r = test::runXtas({QStringLiteral("extract"), QStringLiteral("--backbone"), m_stats, QStringLiteral("--video"), m_video, QStringLiteral("--out"), out,
                           QStringLiteral("--crop"), QStringLiteral("32"), QStringLiteral("--frames"), QStringLiteral("40")});
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(m_video) && r.err.contains(QLatin1String("ends after 30 frames")), qPrintable(r.err));
        const QString root = makeDataset(path(QStringLiteral("cli/short")), m_video, 31);
        r = test::runXtas({QStringLiteral("extract"), QStringLiteral("--backbone"), m_stats, QStringLiteral("--data"), root,
                           QStringLiteral("--crop"), QStringLiteral("32")});
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(QLatin1String("d1_left.mp4")) && r.err.contains(QLatin1String("groundTruth/d1_left.txt")), qPrintable(r.err));
    }
    QVERIFY(!QFileInfo::exists(out));
}

void TestFeatureExtraction::cliExtractsAndInterrupts()
{
    REQUIRE_ENCODER();
    const QString out = path(QStringLiteral("cli2/clip.npy"));
    test::Run r = test::runXtas({QStringLiteral("extract"), QStringLiteral("--backbone"), m_stats, QStringLiteral("--video"), m_video,
                                 QStringLiteral("--out"), out, QStringLiteral("--crop"), QStringLiteral("32"), QStringLiteral("--short-side"),
                                 QStringLiteral("36"), QStringLiteral("--stride"), QStringLiteral("2"), QStringLiteral("--batch"), QStringLiteral("4"),
                                 QStringLiteral("--threads"), QStringLiteral("1")});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY2(r.err.contains(QLatin1String("stream clip frame ")) && r.err.contains(QLatin1String(" eta ")), qPrintable(r.err));
    auto written = readNpyMatrix(out);
    QVERIFY2(written.ok(), qPrintable(written.error()));
    auto fx = FeatureExtractor::open(m_stats, small(2, 4));
    QVERIFY(fx.ok());
    auto direct = fx->extract(m_video);
    QVERIFY(direct.ok());
    QCOMPARE(written->rows(), 192);
    QCOMPARE(written->cols(), 30);
    // Another process, maybe another thread count: equal up to the order of float sums.
    for (int k = 0; k < 192 * 30; ++k)
        QVERIFY2(std::abs(direct->data()[k] - written->data()[k]) < 1e-5, qPrintable(QStringLiteral("element %1").arg(k)));

    // Interrupted (SIGTERM, handled like Ctrl-C): exit 130, no .npy and no temporary file left.
    const QString longVideo = path(QStringLiteral("cli2/long.mp4"));
    QVERIFY(writeVideo(longVideo, 300));
    const QString slow = path(QStringLiteral("cli2/slow.pt"));
    QVERIFY(probe::saveScriptModule(slow, kSlowModule).ok());
    const QString out2 = path(QStringLiteral("cli2/long.npy"));
    QProcess p;
    p.setReadChannel(QProcess::StandardError);
    p.start(QStringLiteral(XTAS_BIN), {QStringLiteral("extract"), QStringLiteral("--backbone"), slow, QStringLiteral("--video"), longVideo,
                                       QStringLiteral("--out"), out2, QStringLiteral("--crop"), QStringLiteral("32"), QStringLiteral("--batch"),
                                       QStringLiteral("1"), QStringLiteral("--threads"), QStringLiteral("1")});
    QByteArray err;
    while (!err.contains("stream long frame ") && p.waitForReadyRead(60000))
        err += p.readAllStandardError();
    QVERIFY2(err.contains("stream long frame "), err.constData());
    QCOMPARE(p.state(), QProcess::Running);
    p.terminate();
    QVERIFY(p.waitForFinished(60000));
    err += p.readAllStandardError();
    QCOMPARE(p.exitStatus(), QProcess::NormalExit);
    QVERIFY2(p.exitCode() == 130, err.constData());
    QVERIFY2(err.contains("interrupted"), err.constData());
    QVERIFY(!QFileInfo::exists(out2));
    const QStringList left = QDir(path(QStringLiteral("cli2"))).entryList(QDir::Files);
    // The first run's features and the JSON saying how they were made; nothing of the interrupted one.
    QCOMPARE(left, (QStringList{QStringLiteral("clip.json"), QStringLiteral("clip.npy"), QStringLiteral("long.mp4"), QStringLiteral("slow.pt")}));
}

QTEST_GUILESS_MAIN(TestFeatureExtraction)
#include "test_featureextraction.moc"
