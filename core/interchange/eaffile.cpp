#include "interchange/eaffile.h"

#include "common/textio.h"

#include <QFileInfo>
#include <QHash>
#include <QXmlStreamReader>
#include <QXmlStreamWriter>

#include <algorithm>
#include <limits>
#include <map>
#include <optional>
#include <set>

namespace xtas {

namespace {

const QString kClassType = QStringLiteral("action");
const QString kNoteType = QStringLiteral("note");
const QString kVocabularyId = QStringLiteral("actions");
// TIME_VALUE is an xsd:unsignedInt: about 49 days, far beyond any recording.
constexpr qint64 kMaxTimeValue = 4294967295LL;
const QString kLanguage = QStringLiteral("und"); // ISO 639-3 "undetermined": labels are identifiers

QString mimeTypeOf(const QString &url)
{
    const QString suffix = QFileInfo(url).suffix().toLower();
    if (suffix == QLatin1String("mp4") || suffix == QLatin1String("m4v"))
        return QStringLiteral("video/mp4");
    if (suffix == QLatin1String("mpg") || suffix == QLatin1String("mpeg"))
        return QStringLiteral("video/mpeg");
    if (suffix == QLatin1String("mov"))
        return QStringLiteral("video/quicktime");
    if (suffix == QLatin1String("avi"))
        return QStringLiteral("video/x-msvideo");
    return QStringLiteral("unknown"); // what ELAN writes for a type it does not know
}

} // namespace

namespace {

// XML 1.0 has no place for control characters other than tab and line breaks; a label or a
// mistake's text with one would make the file unreadable.
QString xmlText(const QString &text)
{
    QString out;
    out.reserve(text.size());
    for (const QChar c : text)
        if (c.unicode() >= 0x20 || c == QLatin1Char('\t') || c == QLatin1Char('\n') || c == QLatin1Char('\r'))
            out.append(c);
    return out;
}

} // namespace

QByteArray writeEaf(const EafExport &eaf)
{
    // One time slot per distinct time, numbered in time order as ELAN does.
    std::set<qint64> times;
    const auto collect = [&](const std::vector<LabelTrack> &tiers) {
        for (const LabelTrack &t : tiers)
            for (const TrackSpan &s : t.spans) {
                times.insert(frameToMs(s.start, eaf.fps));
                times.insert(frameToMs(s.end, eaf.fps));
            }
    };
    collect(eaf.classTiers);
    collect(eaf.noteTiers);
    std::map<qint64, QString> slotOf;
    for (qint64 t : times)
        slotOf.emplace(t, QStringLiteral("ts%1").arg(slotOf.size() + 1));

    QByteArray out;
    QXmlStreamWriter w(&out);
    w.setAutoFormatting(true);
    w.setAutoFormattingIndent(4);
    w.writeStartDocument();
    w.writeStartElement(QStringLiteral("ANNOTATION_DOCUMENT"));
    w.writeAttribute(QStringLiteral("AUTHOR"), xmlText(eaf.author));
    w.writeAttribute(QStringLiteral("DATE"), eaf.date.toUTC().toString(Qt::ISODate));
    w.writeAttribute(QStringLiteral("FORMAT"), QStringLiteral("3.0"));
    w.writeAttribute(QStringLiteral("VERSION"), QStringLiteral("3.0"));
    w.writeNamespace(QStringLiteral("http://www.w3.org/2001/XMLSchema-instance"), QStringLiteral("xsi"));
    w.writeAttribute(QStringLiteral("http://www.w3.org/2001/XMLSchema-instance"), QStringLiteral("noNamespaceSchemaLocation"),
                     QStringLiteral("http://www.mpi.nl/tools/elan/EAFv3.0.xsd"));

    w.writeStartElement(QStringLiteral("HEADER"));
    w.writeAttribute(QStringLiteral("MEDIA_FILE"), QString());
    w.writeAttribute(QStringLiteral("TIME_UNITS"), QStringLiteral("milliseconds"));
    if (!eaf.mediaUrl.isEmpty()) {
        w.writeEmptyElement(QStringLiteral("MEDIA_DESCRIPTOR"));
        w.writeAttribute(QStringLiteral("MEDIA_URL"), xmlText(eaf.mediaUrl));
        w.writeAttribute(QStringLiteral("MIME_TYPE"), mimeTypeOf(eaf.mediaUrl));
        if (!eaf.relativeMediaUrl.isEmpty())
            w.writeAttribute(QStringLiteral("RELATIVE_MEDIA_URL"), xmlText(eaf.relativeMediaUrl));
    }
    // The fps the milliseconds were computed with, so a reader can map them back to frames.
    w.writeStartElement(QStringLiteral("PROPERTY"));
    w.writeAttribute(QStringLiteral("NAME"), QStringLiteral("xtas:fps"));
    w.writeCharacters(eaf.fps.toString());
    w.writeEndElement();
    w.writeEndElement(); // HEADER

    w.writeStartElement(QStringLiteral("TIME_ORDER"));
    for (const auto &[ms, id] : slotOf) {
        w.writeEmptyElement(QStringLiteral("TIME_SLOT"));
        w.writeAttribute(QStringLiteral("TIME_SLOT_ID"), id);
        w.writeAttribute(QStringLiteral("TIME_VALUE"), QString::number(ms));
    }
    w.writeEndElement();

    int annotationId = 0;
    const auto writeTier = [&](const LabelTrack &tier, const QString &type, bool classes) {
        w.writeStartElement(QStringLiteral("TIER"));
        w.writeAttribute(QStringLiteral("LINGUISTIC_TYPE_REF"), type);
        w.writeAttribute(QStringLiteral("TIER_ID"), xmlText(tier.name));
        for (const TrackSpan &s : tier.spans) {
            w.writeStartElement(QStringLiteral("ANNOTATION"));
            w.writeStartElement(QStringLiteral("ALIGNABLE_ANNOTATION"));
            w.writeAttribute(QStringLiteral("ANNOTATION_ID"), QStringLiteral("a%1").arg(++annotationId));
            w.writeAttribute(QStringLiteral("TIME_SLOT_REF1"), slotOf.at(frameToMs(s.start, eaf.fps)));
            w.writeAttribute(QStringLiteral("TIME_SLOT_REF2"), slotOf.at(frameToMs(s.end, eaf.fps)));
            if (classes && eaf.vocabulary.contains(s.label))
                w.writeAttribute(QStringLiteral("CVE_REF"), QStringLiteral("cve_%1").arg(eaf.vocabulary.id(s.label)));
            w.writeTextElement(QStringLiteral("ANNOTATION_VALUE"), xmlText(s.label));
            w.writeEndElement();
            w.writeEndElement();
        }
        w.writeEndElement();
    };
    for (const LabelTrack &t : eaf.classTiers)
        writeTier(t, kClassType, true);
    for (const LabelTrack &t : eaf.noteTiers)
        writeTier(t, kNoteType, false);

    w.writeEmptyElement(QStringLiteral("LINGUISTIC_TYPE"));
    w.writeAttribute(QStringLiteral("CONTROLLED_VOCABULARY_REF"), kVocabularyId);
    w.writeAttribute(QStringLiteral("GRAPHIC_REFERENCES"), QStringLiteral("false"));
    w.writeAttribute(QStringLiteral("LINGUISTIC_TYPE_ID"), kClassType);
    w.writeAttribute(QStringLiteral("TIME_ALIGNABLE"), QStringLiteral("true"));
    w.writeEmptyElement(QStringLiteral("LINGUISTIC_TYPE"));
    w.writeAttribute(QStringLiteral("GRAPHIC_REFERENCES"), QStringLiteral("false"));
    w.writeAttribute(QStringLiteral("LINGUISTIC_TYPE_ID"), kNoteType);
    w.writeAttribute(QStringLiteral("TIME_ALIGNABLE"), QStringLiteral("true"));

    w.writeEmptyElement(QStringLiteral("LANGUAGE"));
    w.writeAttribute(QStringLiteral("LANG_ID"), kLanguage);
    w.writeAttribute(QStringLiteral("LANG_LABEL"), QStringLiteral("undetermined (und)"));

    w.writeStartElement(QStringLiteral("CONTROLLED_VOCABULARY"));
    w.writeAttribute(QStringLiteral("CV_ID"), kVocabularyId);
    w.writeStartElement(QStringLiteral("DESCRIPTION"));
    w.writeAttribute(QStringLiteral("LANG_REF"), kLanguage);
    w.writeCharacters(QStringLiteral("The action classes of the dataset, in mapping.txt order"));
    w.writeEndElement();
    for (int c = 0; c < eaf.vocabulary.size(); ++c) {
        w.writeStartElement(QStringLiteral("CV_ENTRY_ML"));
        w.writeAttribute(QStringLiteral("CVE_ID"), QStringLiteral("cve_%1").arg(c));
        w.writeStartElement(QStringLiteral("CVE_VALUE"));
        w.writeAttribute(QStringLiteral("DESCRIPTION"), xmlText(eaf.vocabulary.displayName(c)));
        w.writeAttribute(QStringLiteral("LANG_REF"), kLanguage);
        w.writeCharacters(xmlText(eaf.vocabulary.name(c)));
        w.writeEndElement();
        w.writeEndElement();
    }
    w.writeEndElement(); // CONTROLLED_VOCABULARY
    w.writeEndElement(); // ANNOTATION_DOCUMENT
    w.writeEndDocument();
    return out;
}

Expected<std::vector<EafTier>> parseEaf(const QByteArray &xml, const QString &fileName)
{
    if (xml.trimmed().isEmpty())
        return makeError(QStringLiteral("%1: empty file, expected an ELAN .eaf document").arg(fileName));
    QXmlStreamReader r(xml);
    const auto at = [&]() { return QStringLiteral("%1:%2").arg(fileName).arg(r.lineNumber()); };
    QHash<QString, std::optional<qint64>> slots;
    struct Pending {
        EafAnnotation annotation;
        QString ref1, ref2;
        qint64 line = 0;
    };
    std::vector<std::pair<EafTier, std::vector<Pending>>> tiers;
    bool sawRoot = false;
    while (!r.atEnd()) {
        if (r.readNext() != QXmlStreamReader::StartElement)
            continue;
        const QStringView name = r.name();
        const QXmlStreamAttributes a = r.attributes();
        if (!sawRoot) {
            if (name != QLatin1String("ANNOTATION_DOCUMENT"))
                return makeError(QStringLiteral("%1: not an ELAN file (the root element is <%2>, expected <ANNOTATION_DOCUMENT>)")
                                     .arg(at(), name.toString()));
            sawRoot = true;
        } else if (name == QLatin1String("HEADER")) {
            const QString units = a.value(QStringLiteral("TIME_UNITS")).toString();
            if (!units.isEmpty() && units != QLatin1String("milliseconds"))
                return makeError(QStringLiteral("%1: time units \"%2\" are not supported (only milliseconds)").arg(at(), units));
        } else if (name == QLatin1String("TIME_SLOT")) {
            const QString id = a.value(QStringLiteral("TIME_SLOT_ID")).toString();
            std::optional<qint64> value;
            if (a.hasAttribute(QStringLiteral("TIME_VALUE"))) {
                bool ok = false;
                const qint64 v = a.value(QStringLiteral("TIME_VALUE")).toLongLong(&ok);
                if (!ok || v < 0 || v > kMaxTimeValue)
                    return makeError(QStringLiteral("%1: time slot %2 has the time \"%3\", expected a whole number of milliseconds")
                                         .arg(at(), id, excerpt(a.value(QStringLiteral("TIME_VALUE")).toString())));
                value = v;
            }
            slots.insert(id, value);
        } else if (name == QLatin1String("TIER")) {
            EafTier tier;
            tier.id = a.value(QStringLiteral("TIER_ID")).toString();
            tiers.push_back({tier, {}});
        } else if (name == QLatin1String("REF_ANNOTATION") && !tiers.empty()) {
            tiers.back().first.references = true;
        } else if (name == QLatin1String("ALIGNABLE_ANNOTATION") && !tiers.empty()) {
            Pending p;
            p.annotation.id = a.value(QStringLiteral("ANNOTATION_ID")).toString();
            p.ref1 = a.value(QStringLiteral("TIME_SLOT_REF1")).toString();
            p.ref2 = a.value(QStringLiteral("TIME_SLOT_REF2")).toString();
            p.line = r.lineNumber();
            while (r.readNextStartElement()) {
                if (r.name() == QLatin1String("ANNOTATION_VALUE"))
                    p.annotation.value = r.readElementText().trimmed();
                else
                    r.skipCurrentElement();
            }
            tiers.back().second.push_back(p);
        }
    }
    if (r.hasError())
        return makeError(QStringLiteral("%1: not well-formed XML: %2").arg(at(), r.errorString()));

    // Time slots may come after the tiers in hand-edited files: resolve references at the end.
    std::vector<EafTier> out;
    for (auto &[tier, pending] : tiers) {
        for (const Pending &p : pending) {
            const QString where = QStringLiteral("%1:%2: annotation %3 of tier \"%4\"").arg(fileName).arg(p.line).arg(p.annotation.id, tier.id);
            const auto time = [&](const QString &ref) -> Expected<qint64> {
                const auto it = slots.constFind(ref);
                if (it == slots.constEnd())
                    return makeError(QStringLiteral("%1 refers to time slot \"%2\", which the file does not have").arg(where, ref));
                if (!it->has_value())
                    return makeError(QStringLiteral("%1 uses time slot %2, which has no time (an unaligned slot)").arg(where, ref));
                return **it;
            };
            auto start = time(p.ref1);
            if (!start)
                return makeError(start.error());
            auto end = time(p.ref2);
            if (!end)
                return makeError(end.error());
            if (*end < *start)
                return makeError(QStringLiteral("%1 ends (%2 ms) before it starts (%3 ms)").arg(where).arg(*end).arg(*start));
            EafAnnotation ann = p.annotation;
            ann.startMs = *start;
            ann.endMs = *end;
            tier.annotations.push_back(ann);
        }
        std::stable_sort(tier.annotations.begin(), tier.annotations.end(),
                         [](const EafAnnotation &x, const EafAnnotation &y) { return x.startMs < y.startMs; });
        out.push_back(tier);
    }
    return out;
}

Expected<LabelTrack> eafTierTrack(const std::vector<EafTier> &tiers, const QString &tierId, const Rational &fps, const QString &fileName)
{
    QStringList names;
    for (const EafTier &t : tiers) {
        if (t.id != tierId) {
            names.append(QStringLiteral("\"%1\"").arg(t.id));
            continue;
        }
        if (t.references)
            return makeError(QStringLiteral("%1: tier \"%2\" holds reference annotations without times of its own; import the tier it depends on")
                                 .arg(fileName, tierId));
        LabelTrack track{tierId, {}};
        const auto frameAt = [&fps](qint64 ms) { return int(std::min<qint64>(msToFrame(ms, fps), std::numeric_limits<int>::max())); };
        for (const EafAnnotation &a : t.annotations)
            track.spans.push_back({frameAt(a.startMs), frameAt(a.endMs), a.value,
                                   QStringLiteral("annotation %1 (%2-%3 ms)").arg(a.id).arg(a.startMs).arg(a.endMs)});
        return track;
    }
    return makeError(QStringLiteral("%1: no tier \"%2\"; the file has %3").arg(fileName, tierId,
                                                                              names.isEmpty() ? QStringLiteral("no tiers") : names.join(QStringLiteral(", "))));
}

} // namespace xtas
