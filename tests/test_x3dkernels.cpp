// The X3D kernels of ml/x3dkernels.h (what a frames-in-batch backbone's xtas:: ops run on a CPU
// with AVX-512) against direct loops in double, over the shapes X3D has and the edges it does not
// (tiny frames, one frame per clip, odd channel counts, other and non-square kernels, strides and
// padding), the fused ReLU, Swish and row sums, NaN, and the same bits however the rows are split
// across threads; and the ops themselves (ml/x3dops.h), through torch's dispatcher, against the
// same ops from torch's own operations.
#include "ml/x3dkernels.h"
#include "ml/x3dops.h"

#include <QtTest>

#include <array>
#include <cmath>
#include <limits>
#include <cstring>
#include <iterator>
#include <random>
#include <vector>

using namespace xtas::ml::x3dkernels;

namespace {

struct Case {
    DepthwiseShape s;
    std::int64_t clips = 1;
    std::vector<float> x, taps, bias;
    std::int64_t frames() const { return clips * s.frames; }
    std::int64_t rows() const { return frames() * s.outHeight(); }
    std::size_t outSize() const { return std::size_t(rows() * s.outWidth() * s.channels); }
};

Case makeCase(std::int64_t clips, std::int64_t frames, std::int64_t h, std::int64_t w, std::int64_t c, std::int64_t kt, std::int64_t kh,
              std::int64_t kw, std::int64_t sh, std::int64_t sw, std::int64_t ph, std::int64_t pw, unsigned seed)
{
    Case t;
    t.clips = clips;
    t.s.frames = frames;
    t.s.height = h;
    t.s.width = w;
    t.s.channels = c;
    t.s.kt = kt;
    t.s.kh = kh;
    t.s.kw = kw;
    t.s.strideH = sh;
    t.s.strideW = sw;
    t.s.padH = ph;
    t.s.padW = pw;
    std::mt19937 gen(seed);
    std::normal_distribution<float> normal;
    t.x.resize(std::size_t(clips * frames * h * w * c));
    t.taps.resize(std::size_t(kt * kh * kw * c));
    t.bias.resize(std::size_t(c));
    for (float &v : t.x)
        v = normal(gen);
    for (float &v : t.taps)
        v = 0.3f * normal(gen);
    for (float &v : t.bias)
        v = normal(gen);
    return t;
}

// out and the row sums by the definition, in double: every tap that lands inside the clip and
// the frame, zero elsewhere.
void direct(const Case &t, std::vector<double> &out, std::vector<double> &sums, std::vector<double> &scale)
{
    const DepthwiseShape &s = t.s;
    const std::int64_t C = s.channels, Ho = s.outHeight(), Wo = s.outWidth(), pt = s.kt / 2;
    out.assign(t.outSize(), 0.0);
    sums.assign(std::size_t(t.rows() * C), 0.0);
    scale.assign(t.outSize(), 0.0); // the sum of |x * tap| of each output: its rounding scale
    for (std::int64_t f = 0; f < t.frames(); ++f)
        for (std::int64_t ho = 0; ho < Ho; ++ho)
            for (std::int64_t wo = 0; wo < Wo; ++wo)
                for (std::int64_t c = 0; c < C; ++c) {
                    double acc = t.bias[std::size_t(c)], mag = std::abs(acc);
                    for (std::int64_t dt = -pt; dt <= pt; ++dt) {
                        const std::int64_t ft = f % s.frames + dt;
                        if (ft < 0 || ft >= s.frames)
                            continue;
                        for (std::int64_t i = 0; i < s.kh; ++i)
                            for (std::int64_t j = 0; j < s.kw; ++j) {
                                const std::int64_t h = ho * s.strideH - s.padH + i, w = wo * s.strideW - s.padW + j;
                                if (h < 0 || h >= s.height || w < 0 || w >= s.width)
                                    continue;
                                double v = t.x[std::size_t((((f + dt) * s.height + h) * s.width + w) * C + c)];
                                if (s.reluInput)
                                    v = std::max(v, 0.0);
                                const double p = v * t.taps[std::size_t((((dt + pt) * s.kh + i) * s.kw + j) * C + c)];
                                acc += p;
                                mag += std::abs(p);
                            }
                    }
                    const std::size_t at = std::size_t(((f * Ho + ho) * Wo + wo) * C + c);
                    sums[std::size_t((f * Ho + ho) * C + c)] += acc;
                    out[at] = s.silu ? acc / (1.0 + std::exp(-acc)) : acc;
                    scale[at] = mag;
                }
}

// The first output (or row sum) further from the direct loops than float rounding allows, or empty.
QString compare(const Case &t, bool withSums)
{
    std::vector<double> want, wantSums, scale;
    direct(t, want, wantSums, scale);
    std::vector<float> out(t.outSize(), std::nanf("")), sums(std::size_t(t.rows() * t.s.channels), std::nanf(""));
    depthwiseRowsAvx512(t.s, t.x.data(), t.taps.data(), t.bias.data(), out.data(), withSums ? sums.data() : nullptr, 0, t.rows());
    for (std::size_t i = 0; i < out.size(); ++i)
        if (!(std::abs(double(out[i]) - want[i]) <= 1e-5 * (scale[i] + 1.0)))
            return QStringLiteral("output %1: %2, expected %3").arg(i).arg(out[i]).arg(want[i]);
    if (withSums)
        for (std::size_t i = 0; i < sums.size(); ++i)
            if (!(std::abs(double(sums[i]) - wantSums[i]) <= 1e-4 * (std::abs(wantSums[i]) + double(t.s.outWidth()))))
                return QStringLiteral("row sum %1: %2, expected %3").arg(i).arg(sums[i]).arg(wantSums[i]);
    return {};
}

// The columns of depthwiseMatchesDirectLoops' rows: makeCase's arguments, in its order.
constexpr const char *kShapeColumns[] = {"clips", "frames", "height", "width", "channels", "kt", "kh", "kw", "sh", "sw", "ph", "pw"};

} // namespace

class TestX3dKernels : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void depthwiseMatchesDirectLoops_data()
    {
        for (const char *name : kShapeColumns)
            QTest::addColumn<int>(name);
        // X3D's: 3x3x3, padding 1, stride 1 or 2; widths with runs of 8 interior outputs and a rest.
        QTest::newRow("X3D stride 1, 54 channels") << 2 << 4 << 6 << 29 << 54 << 3 << 3 << 3 << 1 << 1 << 1 << 1;
        QTest::newRow("X3D stride 2, 54 channels") << 1 << 3 << 7 << 40 << 54 << 3 << 3 << 3 << 2 << 2 << 1 << 1;
        QTest::newRow("X3D stride 2, odd width") << 1 << 2 << 5 << 37 << 33 << 3 << 3 << 3 << 2 << 2 << 1 << 1;
        QTest::newRow("432 channels, 7x7") << 1 << 3 << 7 << 7 << 432 << 3 << 3 << 3 << 1 << 1 << 1 << 1;
        QTest::newRow("16 channels exactly") << 1 << 3 << 4 << 20 << 16 << 3 << 3 << 3 << 1 << 1 << 1 << 1;
        QTest::newRow("5 channels") << 1 << 3 << 4 << 19 << 5 << 3 << 3 << 3 << 1 << 1 << 1 << 1;
        QTest::newRow("one frame per clip") << 3 << 1 << 4 << 18 << 20 << 3 << 3 << 3 << 1 << 1 << 1 << 1;
        QTest::newRow("two frames per clip") << 2 << 2 << 3 << 17 << 20 << 3 << 3 << 3 << 1 << 1 << 1 << 1;
        QTest::newRow("1x1 frames") << 1 << 3 << 1 << 1 << 40 << 3 << 3 << 3 << 1 << 1 << 1 << 1;
        QTest::newRow("2x2 frames, stride 2") << 1 << 3 << 2 << 2 << 40 << 3 << 3 << 3 << 2 << 2 << 1 << 1;
        QTest::newRow("no padding") << 1 << 3 << 5 << 21 << 24 << 3 << 3 << 3 << 1 << 1 << 0 << 0;
        QTest::newRow("padding wider than the kernel") << 1 << 3 << 4 << 12 << 24 << 3 << 3 << 3 << 1 << 1 << 4 << 4;
        QTest::newRow("5x5 kernel, 5 taps in time") << 1 << 6 << 8 << 23 << 24 << 5 << 5 << 5 << 1 << 1 << 2 << 2;
        QTest::newRow("1x1x1 kernel") << 1 << 2 << 3 << 12 << 24 << 1 << 1 << 1 << 1 << 1 << 0 << 0;
        QTest::newRow("stride 3") << 1 << 2 << 9 << 31 << 24 << 3 << 3 << 3 << 3 << 3 << 1 << 1;
        // Height and width apart: a swap of the two anywhere fails these.
        QTest::newRow("3x1 kernel, stride (2, 1), padding (1, 0)") << 1 << 3 << 9 << 22 << 24 << 3 << 3 << 1 << 2 << 1 << 1 << 0;
        QTest::newRow("1x3 kernel, stride (1, 2), padding (0, 1)") << 1 << 3 << 6 << 35 << 24 << 3 << 1 << 3 << 1 << 2 << 0 << 1;
        QTest::newRow("3x3 kernel, stride (1, 2), 5 by 41") << 1 << 3 << 5 << 41 << 40 << 3 << 3 << 3 << 1 << 2 << 1 << 1;
    }
    void depthwiseMatchesDirectLoops()
    {
        if (!hasAvx512())
            QSKIP("this CPU (or build) has no AVX-512: the ops use torch's operations here (opsMatchTorchOperations)");
        std::array<int, std::size(kShapeColumns)> v{};
        for (std::size_t i = 0; i < v.size(); ++i)
            v[i] = *static_cast<const int *>(QTest::qData(kShapeColumns[i], QMetaType::Int));
        Case t = makeCase(v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11], unsigned(v[4] * 131 + v[3]));
        for (const bool relu : {false, true})
            for (const bool silu : {false, true}) {
                t.s.reluInput = relu;
                t.s.silu = silu;
                const QString failure = compare(t, true);
                QVERIFY2(failure.isEmpty(), qPrintable(failure + QStringLiteral(" (relu %1, silu %2)").arg(relu).arg(silu)));
            }
    }

    // A NaN in the input reaches every output whose taps cover it, through the ReLU too (a ReLU
    // written as max(x, 0) would turn it into 0), and no other.
    void nanReachesItsOutputs()
    {
        if (!hasAvx512())
            QSKIP("this CPU (or build) has no AVX-512");
        Case t = makeCase(1, 3, 6, 30, 40, 3, 3, 3, 1, 1, 1, 1, 3);
        const std::int64_t f = 1, h = 2, w = 12, c = 21;
        t.x[std::size_t(((f * 6 + h) * 30 + w) * 40 + c)] = std::nanf("");
        for (const bool relu : {false, true}) {
            t.s.reluInput = relu;
            std::vector<float> out(t.outSize());
            depthwiseRowsAvx512(t.s, t.x.data(), t.taps.data(), t.bias.data(), out.data(), nullptr, 0, t.rows());
            int nans = 0;
            for (std::int64_t g = 0; g < 3; ++g)
                for (std::int64_t y = 0; y < 6; ++y)
                    for (std::int64_t x = 0; x < 30; ++x)
                        for (std::int64_t k = 0; k < 40; ++k) {
                            const bool reached = k == c && std::abs(g - f) <= 1 && std::abs(y - h) <= 1 && std::abs(x - w) <= 1;
                            const bool isNan = std::isnan(out[std::size_t(((g * 6 + y) * 30 + x) * 40 + k)]);
                            QVERIFY2(isNan == reached, qPrintable(QStringLiteral("frame %1 (%2, %3) channel %4, relu %5").arg(g).arg(y).arg(x).arg(k).arg(relu)));
                            nans += isNan;
                        }
            QCOMPARE(nans, 27);
        }
    }

    // Threads run disjoint row ranges: any split gives the bits of one call over all rows.
    void rowSplitKeepsTheBits()
    {
        if (!hasAvx512())
            QSKIP("this CPU (or build) has no AVX-512");
        Case t = makeCase(2, 5, 9, 27, 54, 3, 3, 3, 1, 1, 1, 1, 7);
        t.s.reluInput = true;
        std::vector<float> whole(t.outSize()), split(t.outSize()), wholeSums(std::size_t(t.rows() * 54)), splitSums(wholeSums.size());
        depthwiseRowsAvx512(t.s, t.x.data(), t.taps.data(), t.bias.data(), whole.data(), wholeSums.data(), 0, t.rows());
        for (std::int64_t a = 0; a < t.rows();) {
            const std::int64_t b = std::min(t.rows(), a + 1 + a % 7); // ranges of 1 to 7 rows
            depthwiseRowsAvx512(t.s, t.x.data(), t.taps.data(), t.bias.data(), split.data(), splitSums.data(), a, b);
            a = b;
        }
        QVERIFY(std::memcmp(whole.data(), split.data(), whole.size() * sizeof(float)) == 0);
        QVERIFY(std::memcmp(wholeSums.data(), splitSums.data(), wholeSums.size() * sizeof(float)) == 0);
    }

    // silu(x * scale) within float rounding of the formula, in place, from far below where the
    // result leaves float's normal range (smaller or -0 there) to far above, and at 0, infinities
    // and NaN.
    void scaleSiluMatchesTheFormula()
    {
        if (!hasAvx512())
            QSKIP("this CPU (or build) has no AVX-512");
        const std::int64_t C = 37, pixels = 50;
        std::vector<float> x(std::size_t(C * pixels));
        std::vector<float> scale(static_cast<std::size_t>(C));
        for (std::int64_t i = 0; i < C * pixels; ++i)
            x[std::size_t(i)] = float(-120.0 + 240.0 * double(i) / double(C * pixels - 1));
        for (std::int64_t c = 0; c < C; ++c)
            scale[std::size_t(c)] = float(0.25 + 0.05 * double(c));
        x[5] = 0.0f;
        x[6] = -0.0f;
        x[7] = std::numeric_limits<float>::infinity();
        x[8] = -std::numeric_limits<float>::infinity();
        x[9] = std::nanf("");
        std::vector<float> out = x;
        scaleSiluAvx512(out.data(), scale.data(), pixels, C, out.data());
        QCOMPARE(out[7], std::numeric_limits<float>::infinity());
        QVERIFY(std::isnan(out[8])); // -inf / (1 + inf), as float division gives
        QVERIFY(std::isnan(out[9]));
        for (std::int64_t i = 10; i < C * pixels; ++i) {
            const double y = double(x[std::size_t(i)] * scale[std::size_t(i % C)]);
            const double want = y / (1.0 + std::exp(-y)), got = out[std::size_t(i)];
            const bool ok = std::abs(got - want) <= 4e-7 * std::abs(want) || (std::abs(want) < 1e-36 && std::abs(got) <= std::abs(want));
            QVERIFY2(ok, qPrintable(QStringLiteral("silu(%1) = %2, expected %3").arg(y).arg(got).arg(want)));
        }
        QCOMPARE(out[5], 0.0f);
    }

    // The ops through torch's dispatcher (what a loaded backbone calls) against the same ops from
    // torch's own operations: with AVX-512 that compares xtas's kernels, with the per-clip mean and
    // scale of the excitation over several clips; elsewhere both are torch's. A wrong argument is
    // refused with the op's name.
    void opsMatchTorchOperations_data()
    {
        QTest::addColumn<bool>("excite");
        QTest::addColumn<bool>("silu");
        QTest::addColumn<int>("stride");
        QTest::newRow("depthwise3d") << false << false << 1;
        QTest::newRow("depthwise3d, Swish") << false << true << 1;
        QTest::newRow("depthwise3d, stride 2") << false << true << 2;
        QTest::newRow("depthwise3d_excite_silu") << true << false << 1;
        QTest::newRow("depthwise3d_excite_silu, stride 2") << true << false << 2;
    }
    void opsMatchTorchOperations()
    {
        QFETCH(bool, excite);
        QFETCH(bool, silu);
        QFETCH(int, stride);
        xtas::ml::X3dOpCase c;
        c.clips = 3;
        c.frames = 5;
        c.channels = 54;
        c.height = 11;
        c.width = 37;
        c.stride = stride;
        c.excite = excite;
        c.silu = silu;
        const auto d = xtas::ml::x3dOpDifference(c, 11);
        QVERIFY2(d.ok(), qPrintable(d.error()));
        QVERIFY2(*d < 1e-5, qPrintable(QString::number(*d)));
        c.biasSize = 53;
        const auto wrong = xtas::ml::x3dOpDifference(c, 11);
        QVERIFY(!wrong.ok());
        QVERIFY2(wrong.error().contains(excite ? QStringLiteral("xtas::depthwise3d_excite_silu: expected a float32 bias of 54")
                                               : QStringLiteral("xtas::depthwise3d: expected a float32 bias of 54")),
                 qPrintable(wrong.error()));
    }

    void avx512CopyIsBuiltWhereTheCpuHasIt()
    {
#if defined(__x86_64__) && defined(__GNUC__)
        QCOMPARE(hasAvx512(), bool(__builtin_cpu_supports("avx512f")));
#else
        QSKIP("not an x86-64 build: the portable copy only");
#endif
    }
};

QTEST_GUILESS_MAIN(TestX3dKernels)
#include "test_x3dkernels.moc"
