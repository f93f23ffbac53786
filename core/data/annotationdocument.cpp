#include "data/annotationdocument.h"

#include "common/atomicfile.h"
#include "common/textio.h"
#include "data/labelfile.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonParseError>

namespace xtas {

QString provenanceName(Provenance p)
{
    switch (p) {
    case Provenance::Human: return QStringLiteral("human");
    case Provenance::Model: return QStringLiteral("model");
    case Provenance::Vlm: return QStringLiteral("vlm");
    case Provenance::Import: return QStringLiteral("import");
    }
    return QString();
}

bool parseProvenance(const QString &text, Provenance *out)
{
    for (Provenance p : {Provenance::Human, Provenance::Model, Provenance::Vlm, Provenance::Import})
        if (provenanceName(p) == text) {
            *out = p;
            return true;
        }
    return false;
}

QString annotationStateName(AnnotationState s)
{
    switch (s) {
    case AnnotationState::InProgress: return QStringLiteral("in progress");
    case AnnotationState::Done: return QStringLiteral("done");
    case AnnotationState::Approved: return QStringLiteral("approved");
    }
    return QString();
}

bool parseAnnotationState(const QString &text, AnnotationState *out)
{
    for (AnnotationState s : {AnnotationState::InProgress, AnnotationState::Done, AnnotationState::Approved})
        if (annotationStateName(s) == text) {
            *out = s;
            return true;
        }
    return false;
}

namespace {

// "state" absent: in progress (files written before it existed). Anything else must be one of the
// three names; the error is without the file name, which the caller puts in front.
Expected<AnnotationState> stateOf(const QJsonObject &root)
{
    const QJsonValue value = root.value(QStringLiteral("state"));
    AnnotationState state = AnnotationState::InProgress;
    if (value.isUndefined())
        return state;
    if (!value.isString() || !parseAnnotationState(value.toString(), &state))
        // The value as the file has it: "finished" in quotes, a number or true without.
        return makeError(QStringLiteral("unknown state %1 (\"in progress\", \"done\" or \"approved\")")
                             .arg(QString::fromUtf8(QJsonDocument(QJsonArray{value}).toJson(QJsonDocument::Compact)).mid(1).chopped(1)));
    return state;
}

} // namespace

bool AnnotatedSegment::operator==(const AnnotatedSegment &o) const
{
    return start == o.start && end == o.end && label == o.label && source == o.source && author == o.author &&
           time == o.time;
}

AnnotationDocument AnnotationDocument::fromLabels(const QString &stream, const FrameLabels &labels, Provenance source,
                                                  const QString &author, const QDateTime &time)
{
    AnnotationDocument doc;
    doc.stream = stream;
    doc.frameCount = int(labels.size());
    for (const Segment &s : segmentsFromLabels(labels))
        doc.segments.push_back({s.start, s.end, s.label, source, author, time.toUTC()});
    return doc;
}

AnnotationDocument AnnotationDocument::empty(const QString &stream, int frameCount)
{
    AnnotationDocument doc;
    doc.stream = stream;
    doc.frameCount = frameCount;
    if (frameCount > 0)
        doc.segments.push_back({0, frameCount, kUnlabelled, Provenance::Human, QString(), QDateTime()});
    return doc;
}

Segments AnnotationDocument::plainSegments() const
{
    Segments out;
    out.reserve(segments.size());
    for (const AnnotatedSegment &s : segments)
        out.push_back(s.segment());
    return out;
}

FrameLabels AnnotationDocument::labels() const { return labelsFromSegments(plainSegments(), frameCount); }

int AnnotationDocument::unlabelledFrames() const
{
    int n = 0;
    for (const AnnotatedSegment &s : segments)
        if (s.label == kUnlabelled)
            n += s.end - s.start;
    return n;
}

QString AnnotationDocument::checkConsistency() const { return checkTiling(plainSegments(), frameCount); }

QByteArray AnnotationDocument::toJson(const Vocabulary &vocabulary) const
{
    QJsonArray segs;
    for (const AnnotatedSegment &s : segments) {
        QJsonObject o{{QStringLiteral("start"), s.start},
                      {QStringLiteral("end"), s.end},
                      {QStringLiteral("label"), s.label == kUnlabelled ? QJsonValue() : QJsonValue(vocabulary.name(s.label))},
                      {QStringLiteral("source"), provenanceName(s.source)}};
        if (!s.author.isEmpty())
            o.insert(QStringLiteral("author"), s.author);
        if (s.time.isValid())
            o.insert(QStringLiteral("time"), s.time.toUTC().toString(Qt::ISODateWithMs));
        segs.append(o);
    }
    QJsonObject root{{QStringLiteral("schema"), QStringLiteral("xtas-annotation")},
                     {QStringLiteral("schema_version"), kAnnotationSchemaVersion},
                     {QStringLiteral("stream"), stream},
                     {QStringLiteral("frames"), frameCount},
                     {QStringLiteral("segments"), segs}};
    if (!mistakes.empty()) {
        QJsonArray list;
        for (const AnnotatedMistake &m : mistakes) {
            QJsonObject o{{QStringLiteral("type"), m.type}, {QStringLiteral("start"), m.start}, {QStringLiteral("end"), m.end}};
            if (!m.step.isEmpty())
                o.insert(QStringLiteral("step"), m.step);
            if (!m.reason.isEmpty())
                o.insert(QStringLiteral("reason"), m.reason);
            if (!m.author.isEmpty())
                o.insert(QStringLiteral("author"), m.author);
            if (m.time.isValid())
                o.insert(QStringLiteral("time"), m.time.toUTC().toString(Qt::ISODateWithMs));
            list.append(o);
        }
        root.insert(QStringLiteral("mistakes"), list);
    }
    // Left out while in progress and unset, so such a file reads as it did before "state" existed.
    if (state != AnnotationState::InProgress || !stateAuthor.isEmpty() || stateTime.isValid()) {
        root.insert(QStringLiteral("state"), annotationStateName(state));
        if (!stateAuthor.isEmpty())
            root.insert(QStringLiteral("state_author"), stateAuthor);
        if (stateTime.isValid())
            root.insert(QStringLiteral("state_time"), stateTime.toUTC().toString(Qt::ISODateWithMs));
    }
    return QJsonDocument(root).toJson(QJsonDocument::Indented);
}

Expected<AnnotationDocument> AnnotationDocument::fromJson(const QByteArray &json, const QString &fileName,
                                                          const Vocabulary &vocabulary)
{
    QJsonParseError parseError;
    const QJsonDocument doc = QJsonDocument::fromJson(json, &parseError);
    if (parseError.error != QJsonParseError::NoError)
        return makeError(QStringLiteral("%1: invalid JSON at byte %2: %3")
                             .arg(fileName).arg(parseError.offset).arg(parseError.errorString()));
    const QJsonObject root = doc.object();
    if (root.value(QStringLiteral("schema")).toString() != QLatin1String("xtas-annotation"))
        return makeError(QStringLiteral("%1: not an xtas annotation file (schema \"xtas-annotation\" expected)").arg(fileName));
    if (root.value(QStringLiteral("schema_version")).toInt() > kAnnotationSchemaVersion)
        return makeError(QStringLiteral("%1: schema_version %2 is newer than this program reads")
                             .arg(fileName).arg(root.value(QStringLiteral("schema_version")).toInt()));
    AnnotationDocument out;
    out.stream = root.value(QStringLiteral("stream")).toString();
    out.frameCount = root.value(QStringLiteral("frames")).toInt(-1);
    if (out.frameCount < 0)
        return makeError(QStringLiteral("%1: \"frames\" is missing or negative").arg(fileName));
    // A bound before anything is allocated per frame (a 200-byte file claimed 2^31 - 1 frames).
    constexpr int kMaxFrames = 50'000'000; // 463 hours at 30 fps
    if (out.frameCount > kMaxFrames)
        return makeError(QStringLiteral("%1: \"frames\" is %2, more than a stream can have (%3)").arg(fileName).arg(out.frameCount).arg(kMaxFrames));
    const QJsonArray segs = root.value(QStringLiteral("segments")).toArray();
    for (int i = 0; i < segs.size(); ++i) {
        const QJsonObject o = segs[i].toObject();
        AnnotatedSegment s;
        s.start = o.value(QStringLiteral("start")).toInt(-1);
        s.end = o.value(QStringLiteral("end")).toInt(-1);
        const QJsonValue label = o.value(QStringLiteral("label"));
        if (!label.isNull() && !label.isUndefined()) {
            s.label = vocabulary.id(label.toString());
            if (s.label < 0)
                return makeError(QStringLiteral("%1: segments[%2]: unknown label \"%3\"").arg(fileName).arg(i).arg(label.toString()));
        }
        if (!parseProvenance(o.value(QStringLiteral("source")).toString(QStringLiteral("human")), &s.source))
            return makeError(QStringLiteral("%1: segments[%2]: unknown source \"%3\" (human, model, vlm or import)")
                                 .arg(fileName).arg(i).arg(o.value(QStringLiteral("source")).toString()));
        s.author = o.value(QStringLiteral("author")).toString();
        if (o.contains(QStringLiteral("time"))) {
            s.time = QDateTime::fromString(o.value(QStringLiteral("time")).toString(), Qt::ISODateWithMs);
            if (!s.time.isValid())
                return makeError(QStringLiteral("%1: segments[%2]: the time is not an ISO 8601 date").arg(fileName).arg(i));
        }
        out.segments.push_back(std::move(s));
    }
    if (const QString bad = out.checkConsistency(); !bad.isEmpty())
        return makeError(QStringLiteral("%1: the segments do not tile the stream: %2").arg(fileName, bad));
    const QJsonArray mistakes = root.value(QStringLiteral("mistakes")).toArray();
    for (int i = 0; i < mistakes.size(); ++i) {
        const QJsonObject o = mistakes[i].toObject();
        AnnotatedMistake m;
        m.type = o.value(QStringLiteral("type")).toString();
        m.step = o.value(QStringLiteral("step")).toString();
        m.start = o.value(QStringLiteral("start")).toInt(-1);
        m.end = o.value(QStringLiteral("end")).toInt(-1);
        m.reason = o.value(QStringLiteral("reason")).toString();
        m.author = o.value(QStringLiteral("author")).toString();
        if (m.type.isEmpty() || m.start < 0 || m.end <= m.start || m.end > out.frameCount)
            return makeError(QStringLiteral("%1: mistakes[%2]: needs a type and 0 <= start < end <= %3").arg(fileName).arg(i).arg(out.frameCount));
        if (o.contains(QStringLiteral("time"))) {
            m.time = QDateTime::fromString(o.value(QStringLiteral("time")).toString(), Qt::ISODateWithMs);
            if (!m.time.isValid())
                return makeError(QStringLiteral("%1: mistakes[%2]: the time is not an ISO 8601 date").arg(fileName).arg(i));
        }
        out.mistakes.push_back(std::move(m));
    }
    Expected<AnnotationState> state = stateOf(root);
    if (!state)
        return makeError(QStringLiteral("%1: %2").arg(fileName, state.error()));
    out.state = *state;
    out.stateAuthor = root.value(QStringLiteral("state_author")).toString();
    if (root.contains(QStringLiteral("state_time"))) {
        out.stateTime = QDateTime::fromString(root.value(QStringLiteral("state_time")).toString(), Qt::ISODateWithMs);
        if (!out.stateTime.isValid())
            return makeError(QStringLiteral("%1: \"state_time\" is not an ISO 8601 date").arg(fileName));
    }
    return out;
}

Expected<void> AnnotationDocument::save(const QString &path, const Vocabulary &vocabulary) const
{
    if (const QString bad = checkConsistency(); !bad.isEmpty())
        return makeError(QStringLiteral("%1: not saved, the annotation is inconsistent: %2").arg(path, bad));
    return writeFileAtomically(path, toJson(vocabulary));
}

Expected<AnnotationDocument> AnnotationDocument::load(const QString &path, const Vocabulary &vocabulary)
{
    auto bytes = readWholeFile(path);
    if (!bytes)
        return Error{bytes.error()};
    return fromJson(*bytes, path, vocabulary);
}

std::optional<AnnotationState> AnnotationDocument::readState(const QString &path)
{
    const auto bytes = readWholeFile(path);
    if (!bytes)
        return std::nullopt;
    QJsonParseError parseError;
    const QJsonDocument doc = QJsonDocument::fromJson(*bytes, &parseError);
    if (parseError.error != QJsonParseError::NoError || !doc.isObject())
        return std::nullopt;
    const QJsonObject root = doc.object();
    if (root.value(QStringLiteral("schema")).toString() != QLatin1String("xtas-annotation")
        || root.value(QStringLiteral("schema_version")).toInt() > kAnnotationSchemaVersion)
        return std::nullopt;
    const Expected<AnnotationState> state = stateOf(root);
    if (!state)
        return std::nullopt;
    return *state;
}

Expected<void> AnnotationDocument::exportGroundTruth(const QString &path, const Vocabulary &vocabulary) const
{
    for (const AnnotatedSegment &s : segments)
        if (s.label == kUnlabelled)
            return makeError(QStringLiteral("%1: not exported: frames %2-%3 of %4 are unlabelled")
                                 .arg(path).arg(s.start).arg(s.end - 1).arg(stream));
    return writeLabelFile(path, labels(), vocabulary);
}

Expected<AnnotationDocument> AnnotationDocument::importGroundTruth(const QString &path, const QString &stream,
                                                                  const Vocabulary &vocabulary, const QString &author)
{
    auto labels = readLabelFile(path, vocabulary);
    if (!labels)
        return Error{labels.error()};
    return fromLabels(stream, *labels, Provenance::Import, author, QDateTime::currentDateTimeUtc());
}

} // namespace xtas
