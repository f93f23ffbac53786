#include "synth/featuregenerator.h"

#include "common/random.h"

#include <Eigen/Dense>

#include <QHash>

#include <algorithm>
#include <cmath>

namespace xtas {

namespace {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

Vector gaussianVector(Rng &rng, int n)
{
    Vector v(n);
    for (int i = 0; i < n; ++i)
        v[i] = rng.normal();
    return v;
}

// An orthogonal matrix `amount` of the way from the identity to a random rotation.
Matrix partialRotation(Rng &rng, int n, double amount)
{
    Matrix g(n, n);
    for (int r = 0; r < n; ++r)
        for (int c = 0; c < n; ++c)
            g(r, c) = rng.normal() / std::sqrt(double(n));
    const Matrix mixed = (1.0 - amount) * Matrix::Identity(n, n) + amount * g;
    Eigen::HouseholderQR<Matrix> qr(mixed);
    Matrix q = qr.householderQ();
    // Fix the signs so that amount = 0 gives exactly the identity.
    const Matrix r = qr.matrixQR().triangularView<Eigen::Upper>();
    for (int c = 0; c < n; ++c)
        if (r(c, c) < 0)
            q.col(c) *= -1.0;
    return q;
}

// Verb families: actions whose first word means the same kind of motion share a component.
QString verbFamily(const QString &verb)
{
    static const QHash<QString, QString> families{
        {QStringLiteral("place"), QStringLiteral("put")},  {QStringLiteral("insert"), QStringLiteral("put")},
        {QStringLiteral("mount"), QStringLiteral("put")},  {QStringLiteral("screw"), QStringLiteral("fasten")},
        {QStringLiteral("fasten"), QStringLiteral("fasten")}, {QStringLiteral("flip"), QStringLiteral("handle")},
        {QStringLiteral("inspect"), QStringLiteral("handle")}, {QStringLiteral("adjust"), QStringLiteral("handle")},
    };
    return families.value(verb, verb);
}

} // namespace

struct FeatureGenerator::Impl {
    SynthConfig config;
    int dims = 0;
    int signal = 0;
    std::vector<Vector> prototypes; // per class, in signal space (k)
    std::vector<Vector> motion;     // per class drift direction (k)
    std::vector<bool> pickLike;     // seen well by the left (tray-side) camera
    Matrix embedding;               // D x k: signal space -> feature space
    Matrix robotRotation;           // D x D
    Vector robotOffset;             // D
    Matrix leftRotation, rightRotation;
    // D x k maps for each (domain, view), precomputed once.
    Matrix handMap, robotLeftMap, robotRightMap, robotSingleMap;
};

FeatureGenerator::FeatureGenerator(const Vocabulary &vocabulary, const SynthConfig &config)
    : m_impl(std::make_unique<Impl>())
{
    Impl &m = *m_impl;
    m.config = config;
    m.dims = config.featureDim;
    m.signal = std::clamp(config.signalDims, 1, m.dims);
    Rng rng(deriveSeed(config.seed, 0xFEA7));
    const int k = m.signal;

    QHash<QString, Vector> verbs, objects;
    for (int c = 0; c < vocabulary.size(); ++c) {
        const QString name = vocabulary.name(c);
        const QString verb = verbFamily(name.section(QLatin1Char('_'), 0, 0));
        const QString object = name.section(QLatin1Char('_'), 1);
        if (!verbs.contains(verb))
            verbs.insert(verb, gaussianVector(rng, k));
        if (!object.isEmpty() && !objects.contains(object))
            objects.insert(object, gaussianVector(rng, k));
        Vector p = gaussianVector(rng, k) + config.verbWeight * verbs.value(verb);
        if (!object.isEmpty())
            p += config.objectWeight * objects.value(object);
        // Unit standard deviation per signal dimension, whatever the weights.
        p *= std::sqrt(double(k)) / p.norm();
        m.prototypes.push_back(p);
        Vector d = gaussianVector(rng, k);
        m.motion.push_back(d * (config.motionWeight * std::sqrt(double(k)) / d.norm()));
        m.pickLike.push_back(name.startsWith(QLatin1String("pick_")) || name == QLatin1String("idle"));
    }
    m.embedding = partialRotation(rng, m.dims, 1.0).leftCols(k);
    m.robotRotation = partialRotation(rng, m.dims, config.domainRotation);
    m.robotOffset = gaussianVector(rng, m.dims) * config.domainOffset;
    m.leftRotation = partialRotation(rng, m.dims, config.viewRotation);
    m.rightRotation = partialRotation(rng, m.dims, config.viewRotation);
    m.handMap = m.embedding;
    m.robotSingleMap = m.robotRotation * m.embedding;
    // What both embodiments see alike (the parts, the car, the tray) reaches the robot's features
    // unrotated: the only part of the visual signal hand pretraining can transfer.
    const int shared = std::clamp(int(std::lround(config.sharedSignal * k)), 0, k);
    m.robotSingleMap.leftCols(shared) = m.embedding.leftCols(shared);
    m.robotLeftMap = m.leftRotation * m.robotSingleMap;
    m.robotRightMap = m.rightRotation * m.robotSingleMap;
}

FeatureGenerator::~FeatureGenerator() = default;

FloatMatrix FeatureGenerator::generate(const FrameLabels &demoLabels, int firstFrame, int frames, SynthDomain domain,
                                       SynthView view, std::uint64_t streamSeed) const
{
    const Impl &m = *m_impl;
    const int D = m.dims;
    const int k = m.signal;
    const int total = int(demoLabels.size());
    const int classes = int(m.prototypes.size());
    Rng rng(streamSeed);

    const Matrix &map = domain == SynthDomain::Hand ? m.handMap
                        : view == SynthView::Left   ? m.robotLeftMap
                        : view == SynthView::Right  ? m.robotRightMap
                                                    : m.robotSingleMap;
    const double sigma = domain == SynthDomain::Hand ? m.config.handNoise : m.config.robotNoise;
    Vector offset = gaussianVector(rng, D) * 0.2; // this recording's lighting and placement
    if (domain == SynthDomain::Robot)
        offset += m.robotOffset;

    const Segments segments = segmentsFromLabels(demoLabels);
    const double half = std::max(0.5, m.config.transitionFrames / 2.0);
    const auto classSignal = [&](int label, double phase) -> Vector {
        if (label < 0 || label >= classes)
            return Vector::Zero(k);
        Vector s = m.prototypes[std::size_t(label)] + (2.0 * phase - 1.0) * m.motion[std::size_t(label)];
        // A wrist camera sees the actions on its side clearly and the others dimmed.
        const bool dim = (view == SynthView::Left && !m.pickLike[std::size_t(label)]) ||
                         (view == SynthView::Right && m.pickLike[std::size_t(label)]);
        return dim ? Vector(s * (1.0 - m.config.viewOcclusion)) : s;
    };

    FloatMatrix out(D, frames);
    float *data = out.mutableData();
    Vector ar = gaussianVector(rng, D);
    const double rho = std::clamp(m.config.noiseCorrelation, 0.0, 0.999);
    const double innovation = std::sqrt(1.0 - rho * rho);
    const double arShare = std::sqrt(0.6), whiteShare = std::sqrt(0.4);
    std::size_t seg = 0;
    for (int t = 0; t < total && t < firstFrame + frames; ++t) {
        while (seg + 1 < segments.size() && t >= segments[seg].end)
            ++seg;
        for (int d = 0; d < D; ++d)
            ar[d] = rho * ar[d] + innovation * rng.normal();
        if (t < firstFrame)
            continue; // frames before this view started recording
        const Segment &s = segments[seg];
        const double phase = (t - s.start + 0.5) / double(s.length());
        Vector signal = classSignal(s.label, phase);
        // Soft transitions: blend linearly across the boundary nearest to t.
        if (seg > 0 && t < s.start + half) {
            const Segment &p = segments[seg - 1];
            const double a = (t - (s.start - half) + 0.5) / (2.0 * half);
            signal = a * signal + (1.0 - a) * classSignal(p.label, 1.0);
        } else if (seg + 1 < segments.size() && t >= s.end - half) {
            const double a = (t - (s.end - half) + 0.5) / (2.0 * half);
            signal = (1.0 - a) * signal + a * classSignal(segments[seg + 1].label, 0.0);
        }
        const Vector x = map * signal + offset;
        const int col = t - firstFrame;
        for (int d = 0; d < D; ++d)
            data[std::int64_t(d) * frames + col] = float(x[d] + sigma * (arShare * ar[d] + whiteShare * rng.normal()));
    }
    return out;
}

} // namespace xtas
