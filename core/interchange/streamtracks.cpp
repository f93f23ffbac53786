#include "interchange/streamtracks.h"

#include "review/streamoverlay.h"
#include "common/textio.h"
#include "interchange/eaffile.h"
#include "data/annotationdocument.h"
#include "intent/mistake.h"

#include <QDir>
#include <QFileInfo>
#include <QUrl>

#include <algorithm>

namespace xtas {

std::optional<TrackFormat> trackFormatNamed(const QString &name)
{
    if (name == QLatin1String("eaf"))
        return TrackFormat::Eaf;
    if (name == QLatin1String("csv"))
        return TrackFormat::Csv;
    if (name == QLatin1String("labelstudio"))
        return TrackFormat::LabelStudio;
    return std::nullopt;
}

std::optional<TrackFormat> trackFormatOfFile(const QString &path)
{
    const QString suffix = QFileInfo(path).suffix().toLower();
    if (suffix == QLatin1String("eaf"))
        return TrackFormat::Eaf;
    if (suffix == QLatin1String("csv"))
        return TrackFormat::Csv;
    if (suffix == QLatin1String("json"))
        return TrackFormat::LabelStudio;
    return std::nullopt;
}

QByteArray formatStreamTracks(const Dataset &dataset, StreamRef ref, const StreamTracks &tracks, TrackFormat format,
                              const QString &outPath, const TrackFileOptions &options)
{
    const StreamInfo &info = dataset.stream(ref);
    const QString video = info.video.isEmpty() ? QString() : dataset.absolutePath(info.video);
    if (format == TrackFormat::Eaf) {
        EafExport eaf;
        eaf.author = options.author;
        eaf.date = options.date;
        if (!video.isEmpty()) {
            eaf.mediaUrl = QUrl::fromLocalFile(video).toString();
            // ELAN's form: "./x.mp4" beside the .eaf, "../videos/x.mp4" elsewhere.
            const QString relative = QDir(QFileInfo(outPath).absolutePath()).relativeFilePath(video);
            eaf.relativeMediaUrl = relative.startsWith(QLatin1String("..")) ? relative : QStringLiteral("./") + relative;
        }
        eaf.fps = info.fps;
        eaf.vocabulary = dataset.vocabulary;
        eaf.classTiers = tracks.classTiers;
        eaf.noteTiers = tracks.noteTiers;
        return writeEaf(eaf);
    }
    const LabelTrack track = !tracks.classTiers.empty() ? tracks.classTiers.front()
                             : !tracks.noteTiers.empty() ? tracks.noteTiers.front() : LabelTrack();
    if (format == TrackFormat::Csv)
        return writeTrackCsv(track);
    return writeLabelStudioTasks(track, video.isEmpty() ? info.name : QUrl::fromLocalFile(video).toString());
}

Expected<LabelTrack> readTrackFile(const QString &path, TrackFormat format, const Rational &fps, const TrackReadOptions &options)
{
    auto bytes = readWholeFile(path);
    if (!bytes)
        return makeError(bytes.error());
    Expected<LabelTrack> track = makeError(QString());
    if (format == TrackFormat::Eaf) {
        auto tiers = parseEaf(*bytes, path);
        if (!tiers)
            return makeError(tiers.error());
        track = eafTierTrack(*tiers, options.tier, fps, path);
    } else if (format == TrackFormat::Csv) {
        track = parseTrackCsv(*bytes, path);
    } else {
        track = parseLabelStudio(*bytes, path, options.choice);
    }
    if (track && track->name.isEmpty())
        track->name = QFileInfo(path).fileName();
    return track;
}

Expected<QStringList> eafTierNames(const QString &path)
{
    auto bytes = readWholeFile(path);
    if (!bytes)
        return makeError(bytes.error());
    auto tiers = parseEaf(*bytes, path);
    if (!tiers)
        return makeError(tiers.error());
    QStringList names;
    for (const EafTier &t : *tiers)
        if (!t.references)
            names.append(t.id);
    return names;
}

QStringList exportTrackKinds()
{
    return {QStringLiteral("gt"), QStringLiteral("pred"), QStringLiteral("vlm"), QStringLiteral("mistakes")};
}

namespace {

Expected<FrameLabels> groundTruthLabels(const Dataset &dataset, StreamRef ref)
{
    const QString doc = dataset.annotationPath(ref);
    if (QFileInfo::exists(doc)) {
        auto loaded = AnnotationDocument::load(doc, dataset.vocabulary);
        if (!loaded)
            return makeError(loaded.error());
        return loaded->labels();
    }
    if (dataset.stream(ref).labels.isEmpty())
        return makeError(QStringLiteral("%1: stream %2 has no ground truth (no annotation document, no label file)")
                             .arg(dataset.root, dataset.stream(ref).name));
    return dataset.loadLabels(ref);
}

QString mistakeText(const Mistake &m)
{
    return m.step.isEmpty() ? m.type : QStringLiteral("%1: %2").arg(m.type, m.step);
}

} // namespace

LabelTrack suggestionTrack(const std::vector<VlmSuggestionView> &suggestions, const Vocabulary &vocabulary)
{
    LabelTrack track{QStringLiteral("VLM suggestions"), {}};
    for (const VlmSuggestionView &s : suggestions) {
        QString text = s.suggested >= 0 ? vocabulary.name(s.suggested) : QStringLiteral("(no answer)");
        if (s.accepted)
            text += QStringLiteral(" (accepted)");
        track.spans.push_back({s.segment.start, s.segment.end, text, QString()});
    }
    std::sort(track.spans.begin(), track.spans.end(), [](const TrackSpan &a, const TrackSpan &b) { return a.start < b.start; });
    return track;
}

LabelTrack mistakeTrack(const QString &name, const std::vector<Mistake> &mistakes, int frameOffset, int frames)
{
    LabelTrack track{name, {}};
    for (const Mistake &m : mistakes) {
        const int start = std::clamp(m.start - frameOffset, 0, frames), end = std::clamp(m.end - frameOffset, 0, frames);
        if (end > start)
            track.spans.push_back({start, end, mistakeText(m), QString()});
    }
    std::sort(track.spans.begin(), track.spans.end(), [](const TrackSpan &a, const TrackSpan &b) { return a.start < b.start; });
    return track;
}

Expected<int> streamFrameCount(const Dataset &dataset, StreamRef ref)
{
    const StreamInfo &info = dataset.stream(ref);
    if (info.frames >= 0)
        return info.frames;
    const QString doc = dataset.annotationPath(ref);
    if (QFileInfo::exists(doc) || !info.labels.isEmpty()) {
        auto labels = groundTruthLabels(dataset, ref);
        if (!labels)
            return makeError(labels.error());
        return int(labels->size());
    }
    return makeError(QStringLiteral("%1: stream %2 declares no frame count and has no labels to count them from").arg(dataset.root, info.name));
}

Expected<StreamTracks> collectStreamTracks(const Dataset &dataset, StreamRef ref, const QStringList &kinds, const QString &predDir)
{
    const StreamInfo &info = dataset.stream(ref);
    const QStringList known = exportTrackKinds();
    for (const QString &k : kinds)
        if (!known.contains(k))
            return makeError(QStringLiteral("unknown track \"%1\"; the tracks are %2").arg(k, known.join(QLatin1Char(','))));
    const bool needsPred = kinds.contains(QStringLiteral("pred")) || kinds.contains(QStringLiteral("vlm"));
    if (needsPred && predDir.isEmpty())
        return makeError(QStringLiteral("the pred and vlm tracks need a prediction folder"));

    StreamTracks out;
    std::optional<StreamOverlay> overlay;
    if (needsPred) {
        auto frames = streamFrameCount(dataset, ref);
        if (!frames)
            return makeError(frames.error());
        auto loaded = loadStreamOverlay(predDir, info.name, dataset.vocabulary, *frames);
        if (!loaded)
            return makeError(loaded.error());
        if (!loaded->has_value())
            return makeError(QStringLiteral("%1: no predictions of stream %2").arg(QDir(predDir).filePath(info.name + QStringLiteral(".txt")), info.name));
        overlay = std::move(**loaded);
    }
    for (const QString &kind : known) {
        if (!kinds.contains(kind))
            continue;
        if (kind == QLatin1String("gt")) {
            auto labels = groundTruthLabels(dataset, ref);
            if (!labels)
                return makeError(labels.error());
            out.classTiers.push_back(trackFromLabels(QStringLiteral("ground truth"), *labels, dataset.vocabulary));
        } else if (kind == QLatin1String("pred")) {
            out.classTiers.push_back(trackFromLabels(QStringLiteral("prediction"), overlay->prediction, dataset.vocabulary));
        } else if (kind == QLatin1String("vlm")) {
            const QString file = QDir(predDir).filePath(QStringLiteral("suggestions.json"));
            if (!QFileInfo::exists(file))
                return makeError(QStringLiteral("%1: no VLM suggestions (run xtas vlm)").arg(file));
            auto suggestions = loadVlmSuggestions(file, dataset.vocabulary);
            if (!suggestions)
                return makeError(suggestions.error());
            const LabelTrack track = suggestionTrack(suggestions->value(info.name), dataset.vocabulary);
            out.noteTiers.push_back(track);
        } else if (kind == QLatin1String("mistakes")) {
            auto mistakes = truthMistakes(dataset, ref.demo);
            if (!mistakes)
                return makeError(mistakes.error());
            auto frames = streamFrameCount(dataset, ref);
            if (!frames)
                return makeError(frames.error());
            out.noteTiers.push_back(mistakeTrack(QStringLiteral("mistakes"), *mistakes, info.frameOffset, *frames));
            const QString detected = predDir.isEmpty() ? QString() : QDir(predDir).filePath(info.name + QStringLiteral(".mistakes.json"));
            if (!detected.isEmpty() && QFileInfo::exists(detected)) {
                auto found = readMistakesFile(detected);
                if (!found)
                    return makeError(found.error());
                out.noteTiers.push_back(mistakeTrack(QStringLiteral("mistakes detected"), *found, 0, *frames));
            }
        }
    }
    return out;
}

Expected<TrackImportReport> importStreamTrack(const Dataset &dataset, StreamRef ref, const TrackImportRequest &request)
{
    const StreamInfo &info = dataset.stream(ref);
    const QString path = dataset.annotationPath(ref);
    std::vector<AnnotatedMistake> kept;
    if (QFileInfo::exists(path)) {
        if (!request.replace)
            return makeError(QStringLiteral("%1: stream %2 already has an annotation document; replace it explicitly").arg(path, info.name));
        auto earlier = AnnotationDocument::load(path, dataset.vocabulary);
        if (!earlier)
            return makeError(earlier.error());
        kept = earlier->mistakes;
    }
    auto frames = streamFrameCount(dataset, ref);
    if (!frames)
        return makeError(frames.error());
    TrackImportReport report;
    auto doc = documentFromTrack(request.track, request.fileName, info.name, *frames, dataset.vocabulary, request.options, &report);
    if (!doc)
        return makeError(doc.error());
    doc->mistakes = kept;
    if (auto saved = doc->save(path, dataset.vocabulary); !saved)
        return makeError(saved.error());
    return report;
}

} // namespace xtas
