#include "uncertainty/conformal.h"

#include "common/jsonnumber.h"

#include <QJsonArray>

#include <algorithm>
#include <cmath>

namespace xtas {

QString Alpha::toString() const
{
    // The shortest decimal of num/den (den is a power of ten).
    QString digits = QString::number(num).rightJustified(QString::number(den).size() - 1, QLatin1Char('0'));
    while (digits.endsWith(QLatin1Char('0')) && digits.size() > 1)
        digits.chop(1);
    return QStringLiteral("0.") + digits;
}

Expected<Alpha> Alpha::parse(const QString &text)
{
    const QString t = text.trimmed();
    const int dot = t.indexOf(QLatin1Char('.'));
    const QString whole = dot < 0 ? t : t.left(dot);
    const QString frac = dot < 0 ? QString() : t.mid(dot + 1);
    bool ok = !frac.isEmpty() && frac.size() <= 9 && (whole.isEmpty() || whole == QLatin1String("0"));
    for (QChar ch : frac)
        ok = ok && ch.isDigit();
    if (!ok)
        return makeError(QStringLiteral("alpha \"%1\": expected a decimal between 0 and 1 such as 0.07").arg(text));
    Alpha a;
    a.den = 1;
    for (int i = 0; i < frac.size(); ++i)
        a.den *= 10;
    a.num = frac.toLongLong();
    if (a.num <= 0)
        return makeError(QStringLiteral("alpha \"%1\": must be greater than 0").arg(text));
    return a;
}

std::int64_t conformalRank(std::int64_t n, const Alpha &alpha)
{
    const std::int64_t numerator = (n + 1) * (alpha.den - alpha.num); // (n+1)(1-alpha) * den
    return (numerator + alpha.den - 1) / alpha.den;
}

QString scoreKindName(ScoreKind kind)
{
    switch (kind) {
    case ScoreKind::Lac: return QStringLiteral("lac");
    case ScoreKind::Aps: return QStringLiteral("aps");
    case ScoreKind::Raps: return QStringLiteral("raps");
    }
    return QString();
}

bool parseScoreKind(const QString &text, ScoreKind *out)
{
    for (ScoreKind k : {ScoreKind::Lac, ScoreKind::Aps, ScoreKind::Raps})
        if (scoreKindName(k) == text) {
            *out = k;
            return true;
        }
    return false;
}

double conformalScore(const FloatMatrix &probs, int t, int c, const ScoreOptions &options)
{
    const double pc = probs.at(c, t);
    if (options.kind == ScoreKind::Lac)
        return 1.0 - pc;
    double above = 0;
    int rank = 1;
    for (int k = 0; k < probs.rows(); ++k)
        if (double(probs.at(k, t)) > pc) {
            above += probs.at(k, t);
            ++rank;
        }
    double s = above + pc;
    if (options.kind == ScoreKind::Raps)
        s += options.rapsLambda * std::max(0, rank - options.rapsK);
    return s;
}

double maxScore(int classes, const ScoreOptions &options)
{
    switch (options.kind) {
    case ScoreKind::Lac: return 1.0;
    case ScoreKind::Aps: return 1.0 + 1e-6; // sums of probabilities round a little above 1
    case ScoreKind::Raps: return 1.0 + 1e-6 + options.rapsLambda * std::max(0, classes - options.rapsK);
    }
    return 1.0;
}

namespace {

// The k-th smallest (1-based) of `scores`, or `fallback` when k > n.
double kthSmallest(std::vector<double> scores, std::int64_t k, double fallback)
{
    if (k > std::int64_t(scores.size()) || k < 1)
        return fallback;
    std::nth_element(scores.begin(), scores.begin() + (k - 1), scores.end());
    return scores[std::size_t(k - 1)];
}

double median(std::vector<long long> v)
{
    if (v.empty())
        return 0;
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    return v.size() % 2 ? double(v[m]) : (double(v[m - 1]) + double(v[m])) / 2.0;
}

} // namespace

ConformalThresholds calibrateConformal(const std::vector<FloatMatrix> &probs, const std::vector<FrameLabels> &labels,
                                       const Alpha &alpha, const ScoreOptions &score)
{
    ConformalThresholds out;
    out.alpha = alpha;
    out.score = score;
    const int C = probs.empty() ? 0 : probs.front().rows();
    std::vector<double> all;
    std::vector<std::vector<double>> perClass(static_cast<std::size_t>(C));
    for (std::size_t v = 0; v < probs.size(); ++v)
        for (int t = 0; t < probs[v].cols() && t < int(labels[v].size()); ++t) {
            const int y = labels[v][std::size_t(t)];
            if (y < 0 || y >= C)
                continue;
            const double s = conformalScore(probs[v], t, y, score);
            all.push_back(s);
            perClass[std::size_t(y)].push_back(s);
        }
    const double top = maxScore(C, score);
    out.calibrationFrames = qint64(all.size());
    out.qGlobal = kthSmallest(all, conformalRank(std::int64_t(all.size()), alpha), top);
    std::vector<long long> nonzero;
    for (int c = 0; c < C; ++c) {
        out.classCounts.push_back(qint64(perClass[std::size_t(c)].size()));
        if (!perClass[std::size_t(c)].empty())
            nonzero.push_back(qint64(perClass[std::size_t(c)].size()));
    }
    out.kappa = median(nonzero);
    for (int c = 0; c < C; ++c) {
        const std::int64_t n = std::int64_t(perClass[std::size_t(c)].size());
        if (n == 0) {
            out.qClassRaw.push_back(out.qGlobal);
            out.qClass.push_back(out.qGlobal);
            continue;
        }
        const double raw = kthSmallest(perClass[std::size_t(c)], conformalRank(n, alpha), top);
        const double lambda = double(n) / (double(n) + out.kappa);
        out.qClassRaw.push_back(raw);
        out.qClass.push_back(std::max(raw, lambda * raw + (1.0 - lambda) * out.qGlobal));
    }
    return out;
}

ByteMatrix predictionSets(const FloatMatrix &probs, const ConformalThresholds &thresholds, ConformalMethod method)
{
    ByteMatrix sets;
    sets.rows = probs.rows();
    sets.cols = probs.cols();
    sets.data.assign(std::size_t(sets.rows) * std::size_t(sets.cols), 0);
    const bool lac = thresholds.score.kind == ScoreKind::Lac;
    for (int c = 0; c < probs.rows(); ++c) {
        const double q = method == ConformalMethod::Global || c >= int(thresholds.qClass.size()) ? thresholds.qGlobal
                                                                                                : thresholds.qClass[std::size_t(c)];
        for (int t = 0; t < probs.cols(); ++t) {
            const bool in = lac ? double(probs.at(c, t)) >= 1.0 - q : conformalScore(probs, t, c, thresholds.score) <= q;
            sets.data[std::size_t(c) * std::size_t(sets.cols) + std::size_t(t)] = in ? 1 : 0;
        }
    }
    return sets;
}

CoverageReport evaluateCoverage(const std::vector<FloatMatrix> &probs, const std::vector<FrameLabels> &labels,
                                const ConformalThresholds &thresholds, ConformalMethod method)
{
    CoverageReport r;
    const int C = probs.empty() ? 0 : probs.front().rows();
    std::vector<long long> classFrames(std::size_t(C), 0), classCovered(std::size_t(C), 0);
    std::vector<double> videoCoverage;
    long long covered = 0, sizeSum = 0, empty = 0;
    for (std::size_t v = 0; v < probs.size(); ++v) {
        const ByteMatrix sets = predictionSets(probs[v], thresholds, method);
        long long videoFrames = 0, videoCovered = 0;
        for (int t = 0; t < sets.cols && t < int(labels[v].size()); ++t) {
            const int y = labels[v][std::size_t(t)];
            if (y < 0 || y >= C)
                continue;
            int size = 0;
            for (int c = 0; c < C; ++c)
                size += sets.at(c, t);
            const bool in = sets.at(y, t) != 0;
            sizeSum += size;
            empty += size == 0;
            covered += in;
            videoCovered += in;
            ++videoFrames;
            ++classFrames[std::size_t(y)];
            classCovered[std::size_t(y)] += in;
        }
        r.frames += videoFrames;
        if (videoFrames > 0)
            videoCoverage.push_back(double(videoCovered) / double(videoFrames));
    }
    if (r.frames > 0) {
        r.coverage = double(covered) / double(r.frames);
        r.meanSetSize = double(sizeSum) / double(r.frames);
        r.emptyRate = double(empty) / double(r.frames);
    }
    if (!videoCoverage.empty()) {
        std::sort(videoCoverage.begin(), videoCoverage.end());
        r.videoMin = videoCoverage.front();
        r.videoMax = videoCoverage.back();
        const std::size_t m = videoCoverage.size() / 2;
        r.videoMedian = videoCoverage.size() % 2 ? videoCoverage[m] : (videoCoverage[m - 1] + videoCoverage[m]) / 2.0;
    }
    for (int c = 0; c < C; ++c)
        r.classCoverage.push_back(classFrames[std::size_t(c)] > 0 ? double(classCovered[std::size_t(c)]) / double(classFrames[std::size_t(c)]) : -1.0);
    return r;
}

QJsonObject CoverageReport::toJson(bool withClasses) const
{
    QJsonObject o{{QStringLiteral("coverage"), coverage},
                  {QStringLiteral("mean_set_size"), meanSetSize},
                  {QStringLiteral("empty_rate"), emptyRate},
                  {QStringLiteral("frames"), double(frames)},
                  {QStringLiteral("per_video_coverage"),
                   QJsonObject{{QStringLiteral("min"), videoMin}, {QStringLiteral("median"), videoMedian}, {QStringLiteral("max"), videoMax}}}};
    if (withClasses) {
        QJsonArray classes;
        for (double c : classCoverage)
            classes.append(c < 0 ? QJsonValue() : QJsonValue(c));
        o.insert(QStringLiteral("per_class_coverage"), classes);
    }
    return o;
}

QJsonObject ConformalThresholds::toJson() const
{
    QJsonArray q, raw, counts;
    for (std::size_t c = 0; c < qClass.size(); ++c) {
        q.append(qClass[c]);
        raw.append(qClassRaw[c]);
        counts.append(double(classCounts[c]));
    }
    return {{QStringLiteral("alpha"), alpha.toString()},
            {QStringLiteral("score"), scoreKindName(score.kind)},
            {QStringLiteral("calibration_frames"), double(calibrationFrames)},
            {QStringLiteral("global"), QJsonObject{{QStringLiteral("q"), qGlobal}}},
            {QStringLiteral("classwise"), QJsonObject{{QStringLiteral("q"), q}, {QStringLiteral("q_raw"), raw},
                                                       {QStringLiteral("kappa"), kappa}, {QStringLiteral("counts"), counts}}}};
}

namespace {

// Absent in bundles of older versions: unknown (0), as before.
bool countOrAbsent(const QJsonValue &v, qint64 *out)
{
    if (v.isUndefined()) {
        *out = 0;
        return true;
    }
    return jsonCount(v, out);
}

} // namespace

Expected<ConformalThresholds> ConformalThresholds::fromJson(const QJsonObject &o, int classes, const QString &where)
{
    ConformalThresholds t;
    auto alpha = Alpha::parse(o.value(QStringLiteral("alpha")).toString());
    if (!alpha)
        return makeError(QStringLiteral("%1: %2").arg(where, alpha.error()));
    t.alpha = *alpha;
    if (!parseScoreKind(o.value(QStringLiteral("score")).toString(QStringLiteral("lac")), &t.score.kind))
        return makeError(QStringLiteral("%1: unknown conformal score").arg(where));
    if (!countOrAbsent(o.value(QStringLiteral("calibration_frames")), &t.calibrationFrames))
        return makeError(QStringLiteral("%1: calibration_frames is not a frame count").arg(where));
    t.qGlobal = o.value(QStringLiteral("global")).toObject().value(QStringLiteral("q")).toDouble(-1);
    const QJsonObject cw = o.value(QStringLiteral("classwise")).toObject();
    const QJsonArray q = cw.value(QStringLiteral("q")).toArray(), raw = cw.value(QStringLiteral("q_raw")).toArray(),
                     counts = cw.value(QStringLiteral("counts")).toArray();
    if (t.qGlobal < 0 || q.size() != classes)
        return makeError(QStringLiteral("%1: the conformal thresholds are missing or not for %2 classes").arg(where).arg(classes));
    for (int c = 0; c < classes; ++c) {
        t.qClass.push_back(q[c].toDouble());
        t.qClassRaw.push_back(raw[c].toDouble());
        qint64 count = 0;
        if (!countOrAbsent(counts[c], &count))
            return makeError(QStringLiteral("%1: classwise.counts[%2] is not a frame count").arg(where).arg(c));
        t.classCounts.push_back(count);
    }
    t.kappa = cw.value(QStringLiteral("kappa")).toDouble();
    return t;
}

} // namespace xtas
