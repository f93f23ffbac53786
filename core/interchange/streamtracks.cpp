#include "interchange/streamtracks.h"

#include "annotation/streamoverlay.h"
#include "data/annotationdocument.h"
#include "intent/mistake.h"

#include <QDir>
#include <QFileInfo>

#include <algorithm>

namespace xtas {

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
            LabelTrack track{QStringLiteral("VLM suggestions"), {}};
            for (const VlmSuggestionView &s : suggestions->value(info.name)) {
                QString text = s.suggested >= 0 ? dataset.vocabulary.name(s.suggested) : QStringLiteral("(no answer)");
                if (s.accepted)
                    text += QStringLiteral(" (accepted)");
                track.spans.push_back({s.segment.start, s.segment.end, text, QString()});
            }
            std::sort(track.spans.begin(), track.spans.end(), [](const TrackSpan &a, const TrackSpan &b) { return a.start < b.start; });
            out.noteTiers.push_back(track);
        } else if (kind == QLatin1String("mistakes")) {
            LabelTrack truth{QStringLiteral("mistakes"), {}};
            auto mistakes = truthMistakes(dataset, ref.demo);
            if (!mistakes)
                return makeError(mistakes.error());
            for (const Mistake &m : *mistakes)
                truth.spans.push_back({m.start - info.frameOffset, m.end - info.frameOffset, mistakeText(m), QString()});
            out.noteTiers.push_back(truth);
            const QString detected = predDir.isEmpty() ? QString() : QDir(predDir).filePath(info.name + QStringLiteral(".mistakes.json"));
            if (!detected.isEmpty() && QFileInfo::exists(detected)) {
                auto found = readMistakesFile(detected);
                if (!found)
                    return makeError(found.error());
                LabelTrack track{QStringLiteral("mistakes detected"), {}};
                for (const Mistake &m : *found)
                    track.spans.push_back({m.start, m.end, mistakeText(m), QString()});
                out.noteTiers.push_back(track);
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
