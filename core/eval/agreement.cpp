#include "eval/agreement.h"

#include "common/textio.h"
#include "data/annotationdocument.h"
#include "data/labelfile.h"

#include <QDir>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QSet>

#include <map>

namespace xtas {

QJsonObject AgreementScores::toJson(const Vocabulary &vocabulary) const
{
    QJsonObject classes;
    for (const ClassAgreement &c : perClass)
        classes.insert(vocabulary.name(c.label), QJsonObject{{QStringLiteral("frames_a"), c.framesA},
                                                            {QStringLiteral("frames_b"), c.framesB},
                                                            {QStringLiteral("both"), c.both},
                                                            {QStringLiteral("dice"), c.dice()}});
    return QJsonObject{{QStringLiteral("acc"), accuracy},
                       {QStringLiteral("kappa"), kappa ? QJsonValue(*kappa) : QJsonValue()},
                       {QStringLiteral("edit"), edit},
                       {QStringLiteral("f1_10"), f1[0]},
                       {QStringLiteral("f1_25"), f1[1]},
                       {QStringLiteral("f1_50"), f1[2]},
                       {QStringLiteral("frames"), frames},
                       {QStringLiteral("per_class"), classes}};
}

AgreementCounter::AgreementCounter(int classes, std::vector<bool> background)
    : m_classes(classes), m_countA(size_t(classes)), m_countB(size_t(classes)), m_both(size_t(classes)),
      m_segments(std::move(background))
{
}

Expected<void> AgreementCounter::add(const FrameLabels &a, const FrameLabels &b, const QString &name)
{
    if (a.size() != b.size())
        return makeError(QStringLiteral("%1: a has %2 frames and b %3; agreement needs the same frames").arg(name).arg(a.size()).arg(b.size()));
    for (size_t t = 0; t < a.size(); ++t) {
        if (a[t] < 0 || a[t] >= m_classes || b[t] < 0 || b[t] >= m_classes)
            return makeError(QStringLiteral("%1: frame %2 has no class").arg(name).arg(t));
        ++m_countA[size_t(a[t])];
        ++m_countB[size_t(b[t])];
        if (a[t] == b[t]) {
            ++m_equal;
            ++m_both[size_t(a[t])];
        }
    }
    m_frames += qint64(a.size());
    ++m_streams;
    return m_segments.add(b, a, name);
}

AgreementScores AgreementCounter::scores() const
{
    AgreementScores s;
    s.frames = m_frames;
    s.streams = m_streams;
    if (m_frames > 0) {
        const double n = double(m_frames);
        const double observed = double(m_equal) / n;
        double chance = 0;
        for (int c = 0; c < m_classes; ++c)
            chance += (double(m_countA[size_t(c)]) / n) * (double(m_countB[size_t(c)]) / n);
        s.accuracy = 100.0 * observed;
        // Cohen's kappa is 0/0 when both used one and the same class throughout.
        if (chance < 1.0)
            s.kappa = (observed - chance) / (1.0 - chance);
    }
    const SegmentationScores seg = m_segments.scores();
    s.edit = seg.edit;
    s.f1 = seg.f1;
    for (int c = 0; c < m_classes; ++c)
        s.perClass.push_back({c, m_countA[size_t(c)], m_countB[size_t(c)], m_both[size_t(c)]});
    return s;
}

namespace {

bool isAnnotationDocument(const QString &path)
{
    auto bytes = readWholeFile(path);
    return bytes && QJsonDocument::fromJson(*bytes).object().value(QStringLiteral("schema")).toString() == QLatin1String("xtas-annotation");
}

} // namespace

Expected<std::map<QString, QString>> agreementLabelFiles(const QString &dir)
{
    if (!QFileInfo(dir).isDir())
        return makeError(QStringLiteral("%1: folder not found").arg(dir));
    std::map<QString, std::pair<int, QString>> best; // name -> (rank, path)
    for (const QFileInfo &f : QDir(dir).entryInfoList(QDir::Files, QDir::Name)) {
        const QString name = f.fileName();
        std::pair<int, QString> candidate{-1, QString()}; // (rank, stream)
        if (!name.contains(QLatin1Char('.')))
            candidate = {0, name};
        else if (name.endsWith(QLatin1String(".txt")))
            candidate = {1, name.chopped(4)};
        else if (name.endsWith(QLatin1String(".json")) && isAnnotationDocument(f.filePath()))
            candidate = {2, name.chopped(5)};
        const auto &[rank, stream] = candidate;
        if (rank >= 0 && (!best.count(stream) || best[stream].first < rank))
            best[stream] = {rank, f.filePath()};
    }
    std::map<QString, QString> files;
    for (const auto &[stream, entry] : best)
        files[stream] = entry.second;
    return files;
}

namespace {

Expected<QSet<QString>> namesIn(const QString &path)
{
    if (!path.endsWith(QLatin1String(".json")))
        return readLabelNames(path);
    auto bytes = readWholeFile(path);
    if (!bytes)
        return makeError(bytes.error());
    QSet<QString> names;
    for (const QJsonValue &s : QJsonDocument::fromJson(*bytes).object().value(QStringLiteral("segments")).toArray())
        if (s.toObject().value(QStringLiteral("label")).isString())
            names.insert(s.toObject().value(QStringLiteral("label")).toString());
    return names;
}

} // namespace

Expected<FrameLabels> readAgreementLabels(const QString &path, const Vocabulary &vocabulary)
{
    if (!path.endsWith(QLatin1String(".json")))
        return readLabelFile(path, vocabulary);
    auto doc = AnnotationDocument::load(path, vocabulary);
    if (!doc)
        return makeError(doc.error());
    if (const int unlabelled = doc->unlabelledFrames(); unlabelled > 0)
        return makeError(QStringLiteral("%1: %2 frames are unlabelled; agreement needs every frame labelled").arg(path).arg(unlabelled));
    return doc->labels();
}

Expected<Agreement> measureAgreement(const AgreementOptions &options)
{
    auto filesA = agreementLabelFiles(options.dirA);
    if (!filesA)
        return makeError(filesA.error());
    auto filesB = agreementLabelFiles(options.dirB);
    if (!filesB)
        return makeError(filesB.error());
    Agreement out;
    QStringList common, onlyA, onlyB;
    for (const auto &[name, path] : *filesA)
        (filesB->count(name) ? common : onlyA).append(name);
    for (const auto &[name, path] : *filesB)
        if (!filesA->count(name))
            onlyB.append(name);
    if (common.isEmpty())
        return makeError(QStringLiteral("%1 and %2 have no stream in common").arg(options.dirA, options.dirB));
    if (!onlyA.isEmpty())
        out.notes << QStringLiteral("%1 streams only in a, not compared: %2").arg(onlyA.size()).arg(onlyA.join(QStringLiteral(", ")));
    if (!onlyB.isEmpty())
        out.notes << QStringLiteral("%1 streams only in b, not compared: %2").arg(onlyB.size()).arg(onlyB.join(QStringLiteral(", ")));

    if (!options.mappingFile.isEmpty()) {
        out.mapping = options.mappingFile;
    } else {
        for (const QString &dir : {options.dirA, options.dirB}) {
            const QString beside = QDir::cleanPath(QDir(dir).filePath(QStringLiteral("../mapping.txt")));
            if (out.mapping.isEmpty() && QFileInfo::exists(beside))
                out.mapping = beside;
        }
    }
    if (!out.mapping.isEmpty()) {
        auto read = Vocabulary::readMapping(out.mapping);
        if (!read)
            return makeError(read.error());
        out.vocabulary = *read;
    } else {
        QSet<QString> seen;
        for (const QString &name : common)
            for (const QString &path : {filesA->at(name), filesB->at(name)}) {
                auto names = namesIn(path);
                if (!names)
                    return makeError(names.error());
                seen.unite(*names);
            }
        QStringList classes(seen.begin(), seen.end());
        classes.sort();
        out.vocabulary = Vocabulary(classes);
    }
    std::vector<bool> background(size_t(out.vocabulary.size()), false);
    for (const QString &b : options.background) {
        if (out.vocabulary.id(b) < 0)
            out.notes << QStringLiteral("the background label \"%1\" is not a class: it matches nothing").arg(b);
        else
            background[size_t(out.vocabulary.id(b))] = true;
    }
    AgreementCounter total(out.vocabulary.size(), background);
    for (const QString &name : common) {
        auto a = readAgreementLabels(filesA->at(name), out.vocabulary);
        if (!a)
            return makeError(a.error());
        auto b = readAgreementLabels(filesB->at(name), out.vocabulary);
        if (!b)
            return makeError(b.error());
        const QString pair = QStringLiteral("%1 vs %2").arg(filesA->at(name), filesB->at(name));
        if (auto added = total.add(*a, *b, pair); !added)
            return makeError(added.error());
        AgreementCounter one(out.vocabulary.size(), background);
        (void)one.add(*a, *b, pair);
        out.streams.push_back({name, one.scores()});
    }
    out.total = total.scores();
    return out;
}

} // namespace xtas
