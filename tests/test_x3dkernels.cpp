// The X3D kernels of ml/x3dkernels.h (what a frames-in-batch backbone's xtas:: ops run) against
// direct loops in double: both copies (portable, and AVX-512 where the CPU has it) over the shapes
// X3D has and the edges it does not (tiny frames, one frame per clip, odd channel counts, other
// kernels and strides), the fused ReLU, Swish and row sums, and the same bits however the rows are
// split across threads.
#include "ml/x3dkernels.h"

#include <QtTest>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

using namespace xtas::ml::x3dkernels;

namespace {

using Kernel = void (*)(const DepthwiseShape &, const float *, const float *, const float *, float *, float *, std::int64_t, std::int64_t);

struct Case {
    DepthwiseShape s;
    std::int64_t clips = 1;
    std::vector<float> x, taps, bias;
    std::int64_t frames() const { return clips * s.frames; }
    std::int64_t rows() const { return frames() * s.outHeight(); }
    std::size_t outSize() const { return std::size_t(rows() * s.outWidth() * s.channels); }
};

Case makeCase(std::int64_t clips, std::int64_t frames, std::int64_t h, std::int64_t w, std::int64_t c, std::int64_t kt, std::int64_t k,
              std::int64_t stride, std::int64_t pad, unsigned seed)
{
    Case t;
    t.clips = clips;
    t.s.frames = frames;
    t.s.height = h;
    t.s.width = w;
    t.s.channels = c;
    t.s.kt = kt;
    t.s.kh = t.s.kw = k;
    t.s.strideH = t.s.strideW = stride;
    t.s.padH = t.s.padW = pad;
    std::mt19937 gen(seed);
    std::normal_distribution<float> normal;
    t.x.resize(std::size_t(clips * frames * h * w * c));
    t.taps.resize(std::size_t(kt * k * k * c));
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

// The first output (or sum) further from the direct loops than float rounding allows, or empty.
QString compare(const Case &t, Kernel kernel, bool withSums)
{
    std::vector<double> want, wantSums, scale;
    direct(t, want, wantSums, scale);
    std::vector<float> out(t.outSize(), std::nanf("")), sums(std::size_t(t.rows() * t.s.channels), std::nanf(""));
    kernel(t.s, t.x.data(), t.taps.data(), t.bias.data(), out.data(), withSums ? sums.data() : nullptr, 0, t.rows());
    for (std::size_t i = 0; i < out.size(); ++i)
        if (!(std::abs(double(out[i]) - want[i]) <= 1e-5 * (scale[i] + 1.0)))
            return QStringLiteral("output %1: %2, expected %3").arg(i).arg(out[i]).arg(want[i]);
    if (withSums)
        for (std::size_t i = 0; i < sums.size(); ++i)
            if (!(std::abs(double(sums[i]) - wantSums[i]) <= 1e-4 * (std::abs(wantSums[i]) + double(t.s.outWidth()))))
                return QStringLiteral("row sum %1: %2, expected %3").arg(i).arg(sums[i]).arg(wantSums[i]);
    return {};
}

} // namespace

class TestX3dKernels : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void depthwiseMatchesDirectLoops_data()
    {
        QTest::addColumn<int>("clips");
        QTest::addColumn<int>("frames");
        QTest::addColumn<int>("height");
        QTest::addColumn<int>("width");
        QTest::addColumn<int>("channels");
        QTest::addColumn<int>("kt");
        QTest::addColumn<int>("k");
        QTest::addColumn<int>("stride");
        QTest::addColumn<int>("pad");
        // X3D's: 3x3x3, padding 1, stride 1 or 2; widths with runs of 8 interior outputs and a rest.
        QTest::newRow("X3D stride 1, 54 channels") << 2 << 4 << 6 << 29 << 54 << 3 << 3 << 1 << 1;
        QTest::newRow("X3D stride 2, 54 channels") << 1 << 3 << 7 << 40 << 54 << 3 << 3 << 2 << 1;
        QTest::newRow("X3D stride 2, odd width") << 1 << 2 << 5 << 37 << 33 << 3 << 3 << 2 << 1;
        QTest::newRow("432 channels, 7x7") << 1 << 3 << 7 << 7 << 432 << 3 << 3 << 1 << 1;
        QTest::newRow("16 channels exactly") << 1 << 3 << 4 << 20 << 16 << 3 << 3 << 1 << 1;
        QTest::newRow("5 channels") << 1 << 3 << 4 << 19 << 5 << 3 << 3 << 1 << 1;
        QTest::newRow("one frame per clip") << 3 << 1 << 4 << 18 << 20 << 3 << 3 << 1 << 1;
        QTest::newRow("two frames per clip") << 2 << 2 << 3 << 17 << 20 << 3 << 3 << 1 << 1;
        QTest::newRow("1x1 frames") << 1 << 3 << 1 << 1 << 40 << 3 << 3 << 1 << 1;
        QTest::newRow("2x2 frames, stride 2") << 1 << 3 << 2 << 2 << 40 << 3 << 3 << 2 << 1;
        QTest::newRow("no padding") << 1 << 3 << 5 << 21 << 24 << 3 << 3 << 1 << 0;
        QTest::newRow("5x5 kernel, 5 taps in time") << 1 << 6 << 8 << 23 << 24 << 5 << 5 << 1 << 2;
        QTest::newRow("1x1x1 kernel") << 1 << 2 << 3 << 12 << 24 << 1 << 1 << 1 << 0;
        QTest::newRow("stride 3") << 1 << 2 << 9 << 31 << 24 << 3 << 3 << 3 << 1;
    }
    void depthwiseMatchesDirectLoops()
    {
        QFETCH(int, clips);
        QFETCH(int, frames);
        QFETCH(int, height);
        QFETCH(int, width);
        QFETCH(int, channels);
        QFETCH(int, kt);
        QFETCH(int, k);
        QFETCH(int, stride);
        QFETCH(int, pad);
        Case t = makeCase(clips, frames, height, width, channels, kt, k, stride, pad, unsigned(channels * 131 + width));
        for (const bool relu : {false, true})
            for (const bool silu : {false, true}) {
                t.s.reluInput = relu;
                t.s.silu = silu;
                const bool sums = !silu; // the excitation's sums come with the output before its Swish
                const QString where = QStringLiteral(" (relu %1, silu %2)").arg(relu).arg(silu);
                const QString portable = compare(t, depthwiseRowsPortable, sums);
                QVERIFY2(portable.isEmpty(), qPrintable(QStringLiteral("portable: ") + portable + where));
                if (hasAvx512()) {
                    const QString avx = compare(t, depthwiseRowsAvx512, sums);
                    QVERIFY2(avx.isEmpty(), qPrintable(QStringLiteral("AVX-512: ") + avx + where));
                }
            }
        if (!hasAvx512())
            QSKIP("this CPU has no AVX-512: only the portable copy was checked");
    }

    // Threads run disjoint row ranges: any split gives the bits of one call over all rows.
    void rowSplitKeepsTheBits()
    {
        Case t = makeCase(2, 5, 9, 27, 54, 3, 3, 1, 1, 7);
        t.s.reluInput = true;
        for (const Kernel kernel : {Kernel(depthwiseRowsPortable), Kernel(depthwiseRows)}) {
            std::vector<float> whole(t.outSize()), split(t.outSize()), wholeSums(std::size_t(t.rows() * 54)), splitSums(wholeSums.size());
            kernel(t.s, t.x.data(), t.taps.data(), t.bias.data(), whole.data(), wholeSums.data(), 0, t.rows());
            for (std::int64_t a = 0; a < t.rows();) {
                const std::int64_t b = std::min(t.rows(), a + 1 + a % 7); // ranges of 1 to 7 rows
                kernel(t.s, t.x.data(), t.taps.data(), t.bias.data(), split.data(), splitSums.data(), a, b);
                a = b;
            }
            QVERIFY(std::memcmp(whole.data(), split.data(), whole.size() * sizeof(float)) == 0);
            QVERIFY(std::memcmp(wholeSums.data(), splitSums.data(), wholeSums.size() * sizeof(float)) == 0);
        }
    }

    // silu(x * scale): within float rounding of the formula, from far below where e^-y overflows
    // to far above, in place too.
    void scaleSiluMatchesTheFormula()
    {
        const std::int64_t C = 37, pixels = 50;
        std::vector<float> x(std::size_t(C * pixels));
        std::vector<float> scale(static_cast<std::size_t>(C));
        for (std::int64_t i = 0; i < C * pixels; ++i)
            x[std::size_t(i)] = float(-120.0 + 240.0 * double(i) / double(C * pixels - 1));
        for (std::int64_t c = 0; c < C; ++c)
            scale[std::size_t(c)] = float(0.25 + 0.05 * double(c));
        x[5] = 0.0f;
        x[6] = -0.0f;
        for (const bool avx : {false, true}) {
            if (avx && !hasAvx512())
                continue;
            std::vector<float> out = x;
            (avx ? scaleSiluAvx512 : scaleSiluPortable)(out.data(), scale.data(), pixels, C, out.data()); // in place
            for (std::int64_t i = 0; i < C * pixels; ++i) {
                const double y = double(x[std::size_t(i)] * scale[std::size_t(i % C)]);
                const double want = y / (1.0 + std::exp(-y));
                const double got = out[std::size_t(i)];
                QVERIFY2(std::isfinite(got) && std::abs(got - want) <= 4e-7 * std::abs(want) + 1e-30,
                         qPrintable(QStringLiteral("%1: silu(%2) = %3, expected %4").arg(avx ? "AVX-512" : "portable").arg(y).arg(got).arg(want)));
            }
        }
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
