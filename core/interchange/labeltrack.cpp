#include "interchange/labeltrack.h"

#include <QStringList>

#include <limits>

namespace xtas {

namespace {

// 128 bits: frame x 1000 x den overflows 64 bits for a large denominator (GCC and clang have it).
__extension__ using Wide = __int128;

// round(a / b) for a >= 0, b > 0, halves up, saturated to qint64.
qint64 roundedQuotient(Wide a, Wide b)
{
    const Wide q = (2 * a + b) / (2 * b);
    return q > Wide(std::numeric_limits<qint64>::max()) ? std::numeric_limits<qint64>::max() : qint64(q);
}

} // namespace

qint64 frameToMs(qint64 frame, const Rational &fps)
{
    if (fps.num <= 0 || fps.den <= 0 || frame <= 0)
        return 0;
    return roundedQuotient(Wide(frame) * 1000 * fps.den, fps.num);
}

qint64 msToFrame(qint64 ms, const Rational &fps)
{
    if (fps.num <= 0 || fps.den <= 0 || ms <= 0)
        return 0;
    return roundedQuotient(Wide(ms) * fps.num, Wide(1000) * fps.den);
}

LabelTrack trackFromLabels(const QString &name, const FrameLabels &labels, const Vocabulary &vocabulary)
{
    LabelTrack track{name, {}};
    for (const Segment &s : segmentsFromLabels(labels))
        if (s.label != kUnlabelled)
            track.spans.push_back({s.start, s.end, vocabulary.name(s.label), QString()});
    return track;
}

QString TrackImportReport::toText(const QString &gapLabel) const
{
    QStringList parts{QStringLiteral("%1 spans").arg(spans)};
    if (emptySkipped)
        parts.append(QStringLiteral("%1 shorter than a frame skipped").arg(emptySkipped));
    if (clippedAtEnd)
        parts.append(QStringLiteral("%1 cut at the stream's end").arg(clippedAtEnd));
    if (gaps)
        parts.append(QStringLiteral("%1 gaps (%2 frames) filled with %3").arg(gaps).arg(gapFrames).arg(gapLabel));
    else
        parts.append(QStringLiteral("no gaps"));
    return parts.join(QStringLiteral(", "));
}

Expected<AnnotationDocument> documentFromTrack(const LabelTrack &track, const QString &fileName, const QString &stream, int frames,
                                               const Vocabulary &vocabulary, const TrackImportOptions &options,
                                               TrackImportReport *report)
{
    const auto place = [&](const TrackSpan &s) {
        return s.where.isEmpty() ? fileName : QStringLiteral("%1, %2").arg(fileName, s.where);
    };
    QStringList unknown, shown;
    for (const TrackSpan &s : track.spans)
        if (!vocabulary.contains(s.label) && !unknown.contains(s.label)) {
            unknown.append(s.label);
            shown.append(s.where.isEmpty() ? QStringLiteral("\"%1\"").arg(s.label) : QStringLiteral("\"%1\" (first at %2)").arg(s.label, s.where));
        }
    if (!unknown.isEmpty())
        return makeError(QStringLiteral("%1: tier \"%2\" has labels that are not classes of the dataset: %3")
                             .arg(fileName, track.name, shown.join(QStringLiteral(", "))));
    // Nothing to import is a wrong file (another export format, a header alone), not an
    // annotation that leaves every frame unlabelled.
    bool anySpan = false;
    for (const TrackSpan &s : track.spans)
        anySpan = anySpan || s.end > s.start;
    if (!anySpan)
        return makeError(QStringLiteral("%1: tier \"%2\" holds no labelled span to import").arg(fileName, track.name));

    TrackImportReport counts;
    AnnotationDocument doc;
    doc.stream = stream;
    doc.frameCount = frames;
    const auto add = [&](int start, int end, int label, Provenance source) {
        AnnotatedSegment seg;
        seg.start = start;
        seg.end = end;
        seg.label = label;
        seg.source = source;
        seg.author = options.author;
        seg.time = options.time;
        doc.segments.push_back(seg);
    };
    const auto fillGap = [&](int start, int end) {
        if (end <= start)
            return;
        ++counts.gaps;
        counts.gapFrames += end - start;
        // Unlabelled frames are nobody's claim (as in an empty document); a gap label is the import's.
        if (options.gapLabel == kUnlabelled)
            doc.segments.push_back({start, end, kUnlabelled, Provenance::Human, QString(), QDateTime()});
        else
            add(start, end, options.gapLabel, Provenance::Import);
    };
    int covered = 0;
    const TrackSpan *previous = nullptr;
    for (const TrackSpan &s : track.spans) {
        ++counts.spans;
        if (s.end <= s.start) {
            ++counts.emptySkipped;
            continue;
        }
        if (s.start >= frames)
            return makeError(QStringLiteral("%1: the span of \"%2\" starts at frame %3, but stream %4 has %5 frames")
                                 .arg(place(s), s.label).arg(s.start).arg(stream).arg(frames));
        if (s.start < covered)
            return makeError(QStringLiteral("%1: the span of \"%2\" (frames %3-%4) overlaps the one before it (%5, ending at frame %6)")
                                 .arg(place(s), s.label).arg(s.start).arg(s.end).arg(previous ? place(*previous) : fileName)
                                 .arg(covered));
        fillGap(covered, s.start);
        int end = s.end;
        if (end > frames) {
            ++counts.clippedAtEnd;
            end = frames;
        }
        add(s.start, end, vocabulary.id(s.label), Provenance::Import);
        covered = end;
        previous = &s;
    }
    fillGap(covered, frames);
    if (report)
        *report = counts;
    return doc;
}

} // namespace xtas
