#include "data/dataset.h"

#include "data/annotationdocument.h"
#include "data/datasetmanifest.h"
#include "data/finitecheck.h"
#include "data/labelfile.h"

#include <QDir>
#include <QFileInfo>

#include <algorithm>
#include <numeric>

namespace xtas {

QString domainName(Domain domain) { return domain == Domain::Hand ? QStringLiteral("hand") : QStringLiteral("robot"); }

bool parseDomain(const QString &text, Domain *out)
{
    if (text == QLatin1String("hand"))
        *out = Domain::Hand;
    else if (text == QLatin1String("robot"))
        *out = Domain::Robot;
    else
        return false;
    return true;
}

QString Rational::toString() const { return QStringLiteral("%1/%2").arg(num).arg(den); }

bool Rational::parse(const QString &text, Rational *out)
{
    const QStringList parts = text.trimmed().split(QLatin1Char('/'));
    if (parts.isEmpty() || parts.size() > 2)
        return false;
    bool okNum = false, okDen = true;
    const qint64 num = parts[0].toLongLong(&okNum);
    const qint64 den = parts.size() == 2 ? parts[1].toLongLong(&okDen) : 1;
    if (!okNum || !okDen || num <= 0 || den <= 0)
        return false;
    const qint64 g = std::gcd(num, den);
    *out = {num / g, den / g};
    return true;
}

Expected<Dataset> Dataset::open(const QString &folder)
{
    const QFileInfo info(folder);
    if (!info.exists())
        return makeError(QStringLiteral("%1: no such folder").arg(folder));
    const QString dir = info.isDir() ? info.absoluteFilePath() : info.absolutePath();
    Expected<Dataset> ds = QFileInfo::exists(QDir(dir).filePath(kManifestFileName))
                               ? readManifest(QDir(dir).filePath(kManifestFileName))
                               : readMsTcnFolder(dir);
    if (!ds)
        return ds;
    const QStringList leaks = ds->splitLeaks();
    if (!leaks.isEmpty())
        return makeError(leaks.join(QLatin1Char('\n')));
    return ds;
}

QString Dataset::absolutePath(const QString &relative) const
{
    if (relative.isEmpty())
        return QString();
    return QDir::cleanPath(QDir(root).absoluteFilePath(relative));
}

int Dataset::streamCount() const
{
    int n = 0;
    for (const auto &d : demonstrations)
        n += int(d.streams.size());
    return n;
}

StreamRef Dataset::find(const QString &streamName) const
{
    for (int d = 0; d < int(demonstrations.size()); ++d)
        for (int s = 0; s < int(demonstrations[d].streams.size()); ++s)
            if (demonstrations[d].streams[s].name == streamName)
                return {d, s};
    return {};
}

std::vector<StreamRef> Dataset::allStreams() const
{
    std::vector<StreamRef> out;
    for (int d = 0; d < int(demonstrations.size()); ++d)
        for (int s = 0; s < int(demonstrations[d].streams.size()); ++s)
            out.push_back({d, s});
    return out;
}

std::vector<StreamRef> Dataset::streamsInSplit(const QString &split) const
{
    std::vector<StreamRef> out;
    for (const StreamRef &r : allStreams())
        if (stream(r).splits.contains(split))
            out.push_back(r);
    return out;
}

QStringList Dataset::splitNames() const
{
    QStringList out;
    for (const StreamRef &r : allStreams())
        for (const QString &s : stream(r).splits)
            if (!out.contains(s))
                out.append(s);
    out.sort();
    return out;
}

QStringList Dataset::splitLeaks() const
{
    QStringList out;
    for (const Demonstration &d : demonstrations) {
        if (d.streams.size() < 2)
            continue;
        QStringList first = d.streams.front().splits;
        first.sort();
        for (std::size_t s = 1; s < d.streams.size(); ++s) {
            QStringList other = d.streams[s].splits;
            other.sort();
            if (other != first) {
                out.append(QStringLiteral("demonstration %1: its views are in different splits (%2: %3; %4: %5); "
                                          "both views of a demonstration must go to the same split")
                               .arg(d.id, d.streams.front().name,
                                    first.isEmpty() ? QStringLiteral("none") : first.join(QLatin1Char(',')),
                                    d.streams[s].name,
                                    other.isEmpty() ? QStringLiteral("none") : other.join(QLatin1Char(','))));
                break;
            }
        }
    }
    return out;
}

QString Dataset::annotationPath(StreamRef ref) const
{
    return QDir(root).filePath(QStringLiteral("annotations/%1.json").arg(stream(ref).name));
}

AnnotationStatus Dataset::annotationStatus(StreamRef ref) const
{
    if (const QString path = annotationPath(ref); QFileInfo::exists(path)) {
        switch (AnnotationDocument::readState(path).value_or(AnnotationState::InProgress)) {
        case AnnotationState::Done: return AnnotationStatus::Done;
        case AnnotationState::Approved: return AnnotationStatus::Approved;
        case AnnotationState::InProgress: break;
        }
        return AnnotationStatus::Draft;
    }
    const StreamInfo &s = stream(ref);
    if (!s.labels.isEmpty() && QFileInfo::exists(absolutePath(s.labels)))
        return AnnotationStatus::GroundTruth;
    return AnnotationStatus::None;
}

Expected<FrameLabels> Dataset::loadLabels(StreamRef ref) const
{
    const StreamInfo &s = stream(ref);
    if (s.labels.isEmpty())
        return makeError(QStringLiteral("stream %1 has no label file").arg(s.name));
    // dataset.json's paths were checked when it was read; this also covers MS-TCN folders.
    if (const QString why = whyOutsideFolder(root, s.labels); !why.isEmpty())
        return makeError(QStringLiteral("%1: %2").arg(absolutePath(s.labels), why));
    return readLabelFile(absolutePath(s.labels), vocabulary);
}

Expected<FloatMatrix> Dataset::loadFeatures(StreamRef ref) const
{
    const StreamInfo &s = stream(ref);
    if (s.features.isEmpty())
        return makeError(QStringLiteral("stream %1 has no feature file").arg(s.name));
    const QString path = absolutePath(s.features);
    if (const QString why = whyOutsideFolder(root, s.features); !why.isEmpty())
        return makeError(QStringLiteral("%1: %2").arg(path, why));
    return readFiniteMatrix(path, QStringLiteral("features"), QStringLiteral("channel"));
}

} // namespace xtas
