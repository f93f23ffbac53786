// Tests for SceneRenderer: frame size and type, determinism (across renderers and call orders),
// content that follows the labels (parts leave the tray, appear on the car), differences between
// views and domains, motion within a segment, robustness to unlabelled / unknown labels and
// out-of-range frames, writing a video the way the synthesizer does, and the render time.
// With XTAS_SCENE_SAMPLE_DIR set, sample frames (scene_left.png, scene_right.png,
// scene_hand.png and contact sheets) are written there for a person to look at.

#include "synth/scenerenderer.h"

#include <QDir>
#include <QTemporaryDir>
#include <QTest>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

using namespace xtas;

namespace {

struct Step {
    const char *name;
    int frames;
};

// A complete assembly with idle pauses at the places the tests look at (durations near the
// task grammar's means at 15 fps, a little shorter).
const std::vector<Step> kAssembly = {
    {"idle", 20},           {"pick_chassis", 32},     {"place_chassis", 32}, {"idle", 16},
    {"pick_axle", 24},      {"insert_axle", 24},      {"pick_axle", 24},     {"insert_axle", 24},
    {"idle", 16},           {"pick_wheel", 24},       {"mount_wheel", 28},   {"idle", 16},
    {"pick_wheel", 24},     {"mount_wheel", 28},      {"flip_car", 40},      {"pick_wheel", 24},
    {"mount_wheel", 28},    {"pick_wheel", 24},       {"mount_wheel", 28},   {"pick_screwdriver", 24},
    {"pick_bolt", 20},      {"insert_bolt", 24},      {"screw_bolt", 32},    {"pick_bolt", 20},
    {"insert_bolt", 24},    {"screw_bolt", 32},       {"place_screwdriver", 24}, {"idle", 16},
    {"pick_battery", 24},   {"insert_battery", 24},   {"close_cover", 28},   {"idle", 16},
    {"pick_body", 28},      {"align_body", 32},       {"place_body", 28},    {"idle", 16},
    {"fasten_clip", 28},    {"fasten_clip", 28},      {"inspect_car", 60},   {"adjust_part", 32},
    {"idle", 20},
};

FrameLabels labelsOf(const Vocabulary &vocab, const std::vector<Step> &steps)
{
    FrameLabels labels;
    for (const Step &s : steps) {
        const int id = vocab.id(QString::fromLatin1(s.name));
        labels.insert(labels.end(), std::size_t(s.frames), id);
    }
    return labels;
}

// [start, end) of the `occurrence`-th (0-based) step named `name`.
std::pair<int, int> stepRange(const char *name, int occurrence)
{
    int t = 0;
    for (const Step &s : kAssembly) {
        if (std::string(s.name) == name && occurrence-- == 0)
            return {t, t + s.frames};
        t += s.frames;
    }
    return {-1, -1};
}

double meanAbsDiff(const cv::Mat &a, const cv::Mat &b, const cv::Rect &roi = cv::Rect())
{
    const cv::Rect r = roi.area() > 0 ? roi : cv::Rect(0, 0, a.cols, a.rows);
    cv::Mat d;
    cv::absdiff(a(r), b(r), d);
    const cv::Scalar m = cv::mean(d);
    return (m[0] + m[1] + m[2]) / 3.0;
}

bool identical(const cv::Mat &a, const cv::Mat &b)
{
    return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

cv::Mat frameOf(const SceneRenderer &r, int t)
{
    cv::Mat m;
    r.render(t, m);
    return m;
}

SceneSpec specOf(SceneDomain domain, SceneView view, std::uint64_t seed = 7)
{
    SceneSpec s;
    s.domain = domain;
    s.view = view;
    s.seed = seed;
    return s;
}

} // namespace

class TestSceneRenderer : public QObject {
    Q_OBJECT

private:
    Vocabulary m_vocab = Vocabulary::toyCarAssembly();
    FrameLabels m_labels;

private Q_SLOTS:
    void initTestCase();
    void outputSizeAndType();
    void deterministic();
    void callOrderIndependent();
    void concurrentRenderMatchesSerial();
    void seedVariesTheScene();
    void carChangesWhenWheelMounted();
    void carChangesWhenBodyPlaced();
    void trayEmptiesWhenPartPicked();
    void viewsDiffer();
    void handAndRobotDiffer();
    void motionWithinSegments();
    void unlabelledAndUnknownLabels();
    void randomLabelsNeverBreak();
    void outOfRangeFramesClamp();
    void writesVideo();
    void sampleFrames();
};

void TestSceneRenderer::initTestCase()
{
    QCOMPARE(m_vocab.size(), 22);
    m_labels = labelsOf(m_vocab, kAssembly);
    for (int l : m_labels)
        QVERIFY(l >= 0);
}

void TestSceneRenderer::outputSizeAndType()
{
    SceneRenderer r(m_vocab, m_labels, specOf(SceneDomain::Robot, SceneView::Left));
    QCOMPARE(r.frameCount(), int(m_labels.size()));
    cv::Mat m;
    r.render(0, m);
    QCOMPARE(m.type(), CV_8UC3);
    QCOMPARE(m.cols, 320);
    QCOMPARE(m.rows, 240);

    SceneSpec s = specOf(SceneDomain::Hand, SceneView::Single);
    s.width = 200;
    s.height = 150;
    SceneRenderer small(m_vocab, m_labels, s);
    cv::Mat other(10, 10, CV_32FC1, cv::Scalar(0)); // a wrong-typed target is reallocated
    small.render(100, other);
    QCOMPARE(other.type(), CV_8UC3);
    QCOMPARE(other.cols, 200);
    QCOMPARE(other.rows, 150);

    s.width = 640;
    s.height = 480;
    SceneRenderer large(m_vocab, m_labels, s);
    large.render(100, other);
    QCOMPARE(other.cols, 640);
    QCOMPARE(other.rows, 480);
    // Not a blank frame: a scene with some contrast.
    cv::Scalar mean, stddev;
    cv::meanStdDev(other, mean, stddev);
    QVERIFY(stddev[0] + stddev[1] + stddev[2] > 30.0);
}

void TestSceneRenderer::deterministic()
{
    for (const SceneSpec &spec : {specOf(SceneDomain::Robot, SceneView::Left), specOf(SceneDomain::Robot, SceneView::Right),
                                  specOf(SceneDomain::Hand, SceneView::Single)}) {
        SceneRenderer a(m_vocab, m_labels, spec);
        SceneRenderer b(m_vocab, m_labels, spec);
        for (int t = 0; t < a.frameCount(); t += 13) {
            const cv::Mat fa = frameOf(a, t);
            QVERIFY2(identical(fa, frameOf(b, t)), qPrintable(QStringLiteral("frame %1 differs between renderers").arg(t)));
            QVERIFY2(identical(fa, frameOf(a, t)), qPrintable(QStringLiteral("frame %1 differs between calls").arg(t)));
        }
    }
}

void TestSceneRenderer::callOrderIndependent()
{
    const SceneSpec spec = specOf(SceneDomain::Robot, SceneView::Right, 99);
    SceneRenderer forward(m_vocab, m_labels, spec);
    std::vector<cv::Mat> frames;
    for (int t = 0; t < forward.frameCount(); t += 9)
        frames.push_back(frameOf(forward, t));
    SceneRenderer backward(m_vocab, m_labels, spec);
    const int n = int(frames.size());
    for (int i = n - 1; i >= 0; --i)
        QVERIFY(identical(frames[std::size_t(i)], frameOf(backward, i * 9)));
    // Scattered access on a renderer that has drawn other frames before.
    for (int i : {n / 2, 0, n - 1, n / 3, 1})
        QVERIFY(identical(frames[std::size_t(i)], frameOf(forward, i * 9)));
}

void TestSceneRenderer::concurrentRenderMatchesSerial()
{
    // The synthesizer renders on worker threads: render() is const and keeps no state.
    SceneRenderer shared(m_vocab, m_labels, specOf(SceneDomain::Hand, SceneView::Single, 5));
    const int n = shared.frameCount();
    std::vector<cv::Mat> frames(static_cast<std::size_t>(n));
    std::vector<std::thread> workers;
    for (int w = 0; w < 4; ++w)
        workers.emplace_back([&, w] {
            for (int t = w; t < n; t += 4)
                shared.render(t, frames[std::size_t(t)]);
        });
    for (std::thread &w : workers)
        w.join();
    SceneRenderer serial(m_vocab, m_labels, specOf(SceneDomain::Hand, SceneView::Single, 5));
    for (int t = 0; t < n; t += 3)
        QVERIFY(identical(frames[std::size_t(t)], frameOf(serial, t)));
}

void TestSceneRenderer::seedVariesTheScene()
{
    SceneRenderer a(m_vocab, m_labels, specOf(SceneDomain::Robot, SceneView::Left, 1));
    SceneRenderer b(m_vocab, m_labels, specOf(SceneDomain::Robot, SceneView::Left, 2));
    const int t = stepRange("mount_wheel", 1).first + 5;
    const double d = meanAbsDiff(frameOf(a, t), frameOf(b, t));
    qInfo("seed 1 vs seed 2: mean abs diff %.2f", d);
    QVERIFY(d > 1.0);
}

void TestSceneRenderer::carChangesWhenWheelMounted()
{
    // The right wrist camera looks at the car; the effector rests at home during idle.
    SceneRenderer r(m_vocab, m_labels, specOf(SceneDomain::Robot, SceneView::Right));
    const cv::Rect carArea(70, 60, 180, 130);
    const auto before = stepRange("idle", 2); // axles in, no wheel yet
    const auto after = stepRange("idle", 3);  // one wheel mounted
    QVERIFY(before.first >= 0 && after.first >= 0);
    const cv::Mat b = frameOf(r, before.second - 2);
    const cv::Mat a1 = frameOf(r, after.second - 6);
    const cv::Mat a2 = frameOf(r, after.second - 1);
    const double change = meanAbsDiff(b, a1, carArea);
    const double still = meanAbsDiff(a1, a2, carArea);
    qInfo("car area: before/after mount_wheel %.2f, within idle %.2f", change, still);
    QVERIFY(still < 1.5);
    QVERIFY(change > 3.0 * still + 0.5);

    // The same holds in the egocentric hand view.
    SceneRenderer h(m_vocab, m_labels, specOf(SceneDomain::Hand, SceneView::Single));
    const double hChange = meanAbsDiff(frameOf(h, before.second - 2), frameOf(h, after.second - 6));
    const double hStill = meanAbsDiff(frameOf(h, after.second - 6), frameOf(h, after.second - 1));
    qInfo("hand view: before/after mount_wheel %.2f, within idle %.2f", hChange, hStill);
    QVERIFY(hChange > 2.0 * hStill + 0.1);
}

void TestSceneRenderer::carChangesWhenBodyPlaced()
{
    SceneRenderer r(m_vocab, m_labels, specOf(SceneDomain::Robot, SceneView::Right));
    const cv::Rect carArea(70, 60, 180, 130);
    const auto before = stepRange("idle", 5); // battery in, cover closed
    const auto after = stepRange("idle", 6);  // body on
    const double change = meanAbsDiff(frameOf(r, before.second - 1), frameOf(r, after.second - 1), carArea);
    const double still = meanAbsDiff(frameOf(r, after.second - 6), frameOf(r, after.second - 1), carArea);
    qInfo("car area: before/after place_body %.2f, within idle %.2f", change, still);
    QVERIFY(change > 3.0 * still + 2.0);
}

void TestSceneRenderer::trayEmptiesWhenPartPicked()
{
    // The left wrist camera sees the tray; the chassis leaves it between the first two idles.
    SceneRenderer r(m_vocab, m_labels, specOf(SceneDomain::Robot, SceneView::Left));
    const cv::Rect trayArea(0, 0, 180, 240);
    const auto before = stepRange("idle", 0);
    const auto after = stepRange("idle", 1);
    const double change = meanAbsDiff(frameOf(r, before.second - 1), frameOf(r, after.second - 1), trayArea);
    const double still = meanAbsDiff(frameOf(r, after.second - 6), frameOf(r, after.second - 1), trayArea);
    qInfo("tray area: before/after pick_chassis %.2f, within idle %.2f", change, still);
    QVERIFY(change > 3.0 * still + 1.0);
}

void TestSceneRenderer::viewsDiffer()
{
    const int t = stepRange("mount_wheel", 1).first + 6;
    const cv::Mat left = frameOf(SceneRenderer(m_vocab, m_labels, specOf(SceneDomain::Robot, SceneView::Left)), t);
    const cv::Mat right = frameOf(SceneRenderer(m_vocab, m_labels, specOf(SceneDomain::Robot, SceneView::Right)), t);
    const cv::Mat single = frameOf(SceneRenderer(m_vocab, m_labels, specOf(SceneDomain::Robot, SceneView::Single)), t);
    const double lr = meanAbsDiff(left, right);
    qInfo("left vs right %.2f, left vs single %.2f", lr, meanAbsDiff(left, single));
    QVERIFY(lr > 10.0);
    QVERIFY(meanAbsDiff(left, single) > 10.0);
    QVERIFY(meanAbsDiff(right, single) > 10.0);
}

void TestSceneRenderer::handAndRobotDiffer()
{
    for (int t : {10, stepRange("mount_wheel", 0).first + 7, stepRange("screw_bolt", 0).first + 10}) {
        const cv::Mat hand = frameOf(SceneRenderer(m_vocab, m_labels, specOf(SceneDomain::Hand, SceneView::Single)), t);
        const cv::Mat robot = frameOf(SceneRenderer(m_vocab, m_labels, specOf(SceneDomain::Robot, SceneView::Single)), t);
        const double d = meanAbsDiff(hand, robot);
        qInfo("frame %d: hand vs robot %.2f", t, d);
        QVERIFY(d > 10.0);
    }
}

void TestSceneRenderer::motionWithinSegments()
{
    for (const SceneSpec &spec : {specOf(SceneDomain::Robot, SceneView::Left), specOf(SceneDomain::Robot, SceneView::Right),
                                  specOf(SceneDomain::Hand, SceneView::Single)}) {
        SceneRenderer r(m_vocab, m_labels, spec);
        for (const char *name : {"pick_chassis", "place_chassis", "mount_wheel", "flip_car", "screw_bolt",
                                 "close_cover", "align_body", "inspect_car", "adjust_part", "fasten_clip"}) {
            const auto range = stepRange(name, 0);
            const int len = range.second - range.first;
            const cv::Mat a = frameOf(r, range.first + len / 5);
            const cv::Mat b = frameOf(r, range.first + (3 * len) / 5);
            const double d = meanAbsDiff(a, b);
            QVERIFY2(d > 0.4, qPrintable(QStringLiteral("%1 (view %2): frames barely change (%3)")
                                             .arg(QLatin1String(name)).arg(int(spec.view)).arg(d)));
        }
        // No jumps where one segment hands over to the next: the change across a boundary is
        // like the change between neighbouring frames on either side of it.
        int t = 0;
        for (std::size_t i = 0; i + 1 < kAssembly.size(); ++i) {
            t += kAssembly[i].frames;
            const double across = meanAbsDiff(frameOf(r, t - 1), frameOf(r, t));
            const double beforeIt = meanAbsDiff(frameOf(r, t - 2), frameOf(r, t - 1));
            const double afterIt = meanAbsDiff(frameOf(r, t), frameOf(r, t + 1));
            QVERIFY2(across <= 2.0 * std::max(beforeIt, afterIt) + 1.5,
                     qPrintable(QStringLiteral("view %1: a jump from %2 to %3 at frame %4 (%5 vs %6 / %7)")
                                    .arg(int(spec.view)).arg(QLatin1String(kAssembly[i].name))
                                    .arg(QLatin1String(kAssembly[i + 1].name)).arg(t).arg(across).arg(beforeIt).arg(afterIt)));
        }
    }
}

void TestSceneRenderer::unlabelledAndUnknownLabels()
{
    // All unlabelled.
    SceneRenderer none(m_vocab, FrameLabels(40, kUnlabelled), specOf(SceneDomain::Robot, SceneView::Left));
    cv::Mat m;
    for (int t = 0; t < 40; t += 3) {
        none.render(t, m);
        QCOMPARE(m.cols, 320);
        QCOMPARE(m.type(), CV_8UC3);
    }
    // Idle-like: the scene hardly changes over an unlabelled stretch.
    QVERIFY(meanAbsDiff(frameOf(none, 30), frameOf(none, 39)) < 3.0);

    // Mixed: labels outside the vocabulary, unlabelled gaps, real actions.
    FrameLabels mixed = m_labels;
    for (std::size_t i = 30; i < 60; ++i)
        mixed[i] = kUnlabelled;
    for (std::size_t i = 100; i < 120; ++i)
        mixed[i] = 99;
    for (std::size_t i = 200; i < 210; ++i)
        mixed[i] = -7;
    for (const SceneSpec &spec : {specOf(SceneDomain::Robot, SceneView::Right), specOf(SceneDomain::Hand, SceneView::Single)}) {
        SceneRenderer r(m_vocab, mixed, spec);
        for (int t = 0; t < r.frameCount(); t += 5)
            r.render(t, m);
        QCOMPARE(m.rows, 240);
    }

    // A vocabulary with other names: everything is drawn idle.
    const Vocabulary other(QStringList{QStringLiteral("background"), QStringLiteral("stir"), QStringLiteral("pour")});
    SceneRenderer foreign(other, FrameLabels{0, 0, 1, 1, 1, 2, 2, 5, -1}, specOf(SceneDomain::Hand, SceneView::Single));
    for (int t = 0; t < foreign.frameCount(); ++t)
        foreign.render(t, m);
    QCOMPARE(m.cols, 320);

    // No frames at all.
    SceneRenderer empty(m_vocab, FrameLabels{}, specOf(SceneDomain::Robot, SceneView::Left));
    QCOMPARE(empty.frameCount(), 0);
    empty.render(0, m);
    QCOMPARE(m.cols, 320);
    QCOMPARE(m.rows, 240);
    empty.render(12, m);
    QCOMPARE(m.type(), CV_8UC3);
}

void TestSceneRenderer::randomLabelsNeverBreak()
{
    // Any order of actions (mistakes, repeats, parts placed without a pick, more parts than the
    // car has room for), including very short segments and unlabelled gaps.
    std::mt19937 rng(2024);
    std::uniform_int_distribution<int> label(-1, 22), length(1, 30);
    FrameLabels labels;
    for (int s = 0; s < 300; ++s)
        labels.insert(labels.end(), std::size_t(length(rng)), label(rng));
    for (const SceneSpec &spec : {specOf(SceneDomain::Robot, SceneView::Left), specOf(SceneDomain::Hand, SceneView::Single)}) {
        SceneRenderer r(m_vocab, labels, spec);
        QCOMPARE(r.frameCount(), int(labels.size()));
        cv::Mat m;
        cv::Scalar mean, stddev;
        for (int t = 0; t < r.frameCount(); t += 7) {
            r.render(t, m);
            QCOMPARE(m.size(), cv::Size(320, 240));
            cv::meanStdDev(m, mean, stddev);
            QVERIFY(stddev[0] > 5.0); // still a scene, never a blank or broken frame
        }
    }
}

void TestSceneRenderer::outOfRangeFramesClamp()
{
    SceneRenderer r(m_vocab, m_labels, specOf(SceneDomain::Robot, SceneView::Left));
    const int last = r.frameCount() - 1;
    QVERIFY(identical(frameOf(r, -5), frameOf(r, 0)));
    QVERIFY(identical(frameOf(r, std::numeric_limits<int>::min()), frameOf(r, 0)));
    QVERIFY(identical(frameOf(r, last + 10), frameOf(r, last)));
    QVERIFY(identical(frameOf(r, std::numeric_limits<int>::max()), frameOf(r, last)));
}

void TestSceneRenderer::writesVideo()
{
    // The synthesizer writes H.264 in .mp4 (fourcc avc1) at 15 fps.
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const std::string path = QDir(dir.path()).filePath(QStringLiteral("demo_left.mp4")).toStdString();
    SceneRenderer r(m_vocab, m_labels, specOf(SceneDomain::Robot, SceneView::Left));
    const int count = 45;
    {
        cv::VideoWriter writer(path, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), 15.0, cv::Size(320, 240));
        QVERIFY2(writer.isOpened(), "no H.264 (avc1) encoder in this OpenCV build");
        cv::Mat m;
        for (int t = 0; t < count; ++t) {
            r.render(stepRange("pick_chassis", 0).first + t, m);
            writer.write(m);
        }
    }
    cv::VideoCapture cap(path);
    QVERIFY(cap.isOpened());
    QCOMPARE(int(cap.get(cv::CAP_PROP_FRAME_COUNT)), count);
    QCOMPARE(cap.get(cv::CAP_PROP_FPS), 15.0);
    int read = 0;
    cv::Mat m;
    cv::Mat first;
    while (cap.read(m)) {
        QCOMPARE(m.cols, 320);
        QCOMPARE(m.rows, 240);
        if (read == 0)
            first = m.clone();
        ++read;
    }
    QCOMPARE(read, count);
    // Lossy, but recognisably the rendered frame.
    const double err = meanAbsDiff(first, frameOf(r, stepRange("pick_chassis", 0).first));
    qInfo("avc1 round trip: %d frames, mean abs error of the first frame %.2f", read, err);
    QVERIFY(err < 8.0);
}

void TestSceneRenderer::sampleFrames()
{
    const QString dirName = qEnvironmentVariable("XTAS_SCENE_SAMPLE_DIR");
    if (dirName.isEmpty())
        QSKIP("set XTAS_SCENE_SAMPLE_DIR to a folder to write sample frames there (for looking at them)");
    QDir dir(dirName);
    QVERIFY(dir.mkpath(QStringLiteral(".")));
    const auto mount = stepRange("mount_wheel", 1); // mid-assembly: a wheel on its way to the car
    const int t = mount.first + (mount.second - mount.first) * 3 / 5;
    struct Sample {
        const char *file;
        SceneSpec spec;
    };
    for (const Sample &s : {Sample{"scene_left", specOf(SceneDomain::Robot, SceneView::Left)},
                            Sample{"scene_right", specOf(SceneDomain::Robot, SceneView::Right)},
                            Sample{"scene_hand", specOf(SceneDomain::Hand, SceneView::Single)}}) {
        SceneRenderer r(m_vocab, m_labels, s.spec);
        QVERIFY(cv::imwrite(dir.filePath(QLatin1String(s.file) + QStringLiteral(".png")).toStdString(), frameOf(r, t)));
        // A contact sheet: 4 x 4 frames spread over the demonstration.
        cv::Mat sheet(4 * 240, 4 * 320, CV_8UC3);
        for (int i = 0; i < 16; ++i) {
            const int ft = (r.frameCount() - 1) * i / 15;
            frameOf(r, ft).copyTo(sheet(cv::Rect((i % 4) * 320, (i / 4) * 240, 320, 240)));
        }
        QVERIFY(cv::imwrite(dir.filePath(QLatin1String(s.file) + QStringLiteral("_sheet.png")).toStdString(), sheet));
    }
}

QTEST_GUILESS_MAIN(TestSceneRenderer)
#include "test_scenerenderer.moc"
