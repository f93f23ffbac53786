#include "intent/mistakerun.h"

#include "review/streamoverlay.h"
#include "common/atomicfile.h"

#include <QDir>
#include <QFileInfo>
#include <QJsonDocument>

#include <cmath>
#include <map>

namespace xtas {

namespace {

// Conformal set membership (C x T) as the detector reads it (T x C).
std::vector<std::uint8_t> frameMajor(const ByteMatrix &sets)
{
    std::vector<std::uint8_t> out(std::size_t(sets.rows) * std::size_t(sets.cols), 0);
    for (int c = 0; c < sets.rows; ++c)
        for (int t = 0; t < sets.cols; ++t)
            out[std::size_t(t) * std::size_t(sets.rows) + std::size_t(c)] = sets.at(c, t);
    return out;
}

struct StreamInput {
    StreamRef ref;
    FrameLabels labels;
    std::vector<float> confidence, probabilities; // frame-major
    std::vector<std::uint8_t> sets;               // frame-major
};

void takeOverlay(const StreamOverlay &o, StreamInput &in)
{
    in.labels = o.prediction;
    in.confidence = o.confidence;
    in.probabilities = o.probabilities;
    if (o.sets)
        in.sets = frameMajor(*o.sets);
}

Expected<StreamInput> loadInput(const Dataset &ds, StreamRef ref, const QString &predDir, const QHash<QString, StreamOverlay> *overlays)
{
    StreamInput in;
    in.ref = ref;
    const StreamInfo &info = ds.stream(ref);
    if (overlays) {
        const auto it = overlays->constFind(info.name);
        if (it == overlays->constEnd())
            return makeError(QStringLiteral("no prediction of stream %1").arg(info.name));
        takeOverlay(*it, in);
        return in;
    }
    if (predDir.isEmpty()) {
        auto labels = ds.loadLabels(ref);
        if (!labels)
            return Error{labels.error()};
        in.labels = *labels;
        return in;
    }
    const QString txt = QDir(predDir).filePath(info.name + QStringLiteral(".txt"));
    if (!QFileInfo::exists(txt) && !QFileInfo::exists(QDir(predDir).filePath(info.name + QStringLiteral(".logits.npy"))))
        return makeError(QStringLiteral("%1: the prediction folder has no %2 (stream %3 of the split)").arg(predDir, QFileInfo(txt).fileName(), info.name));
    auto overlay = loadStreamOverlay(predDir, info.name, ds.vocabulary, info.frames);
    if (!overlay)
        return Error{overlay.error()};
    takeOverlay(**overlay, in);
    return in;
}

std::vector<Mistake> detect(const Dataset &ds, const TaskModel &task, const StreamInput &in, const MistakeOptions &o, bool online)
{
    if (!online)
        return detectMistakes(task, ds.vocabulary, in.labels, o, in.confidence, in.probabilities, in.sets);
    MistakeMonitor monitor(task, ds.vocabulary, o);
    const std::size_t C = std::size_t(ds.vocabulary.size());
    for (std::size_t t = 0; t < in.labels.size(); ++t) {
        FrameEvidence e;
        e.label = in.labels[t];
        e.confidence = in.confidence.empty() ? 1.0f : in.confidence[t];
        e.probabilities = in.probabilities.empty() ? nullptr : in.probabilities.data() + t * C;
        e.set = in.sets.empty() ? nullptr : in.sets.data() + t * C;
        (void)monitor.push(e);
    }
    monitor.finish();
    return monitor.detections();
}

} // namespace

Expected<MistakeRun> runMistakeDetection(const Dataset &dataset, const TaskModel &task, const QString &split, const MistakeRunOptions &options)
{
    const std::vector<StreamRef> refs = dataset.streamsInSplit(split);
    if (refs.empty())
        return makeError(QStringLiteral("%1: the split \"%2\" has no streams (splits: %3)")
                             .arg(dataset.root, split, dataset.splitNames().join(QStringLiteral(", "))));
    // Everything is read before anything runs, so a missing stream fails the whole run at once.
    std::vector<StreamInput> inputs;
    for (const StreamRef &ref : refs) {
        auto in = loadInput(dataset, ref, options.predictions, options.overlays);
        if (!in)
            return Error{in.error()};
        inputs.push_back(std::move(*in));
    }
    MistakeRun run;
    const bool truth = hasMistakeTruth(dataset);
    std::map<int, DemonstrationMistakes> demos;
    std::map<int, std::vector<std::vector<Mistake>>> views;
    double fpsSeen = 0;
    for (const StreamInput &in : inputs) {
        const StreamInfo &info = dataset.stream(in.ref);
        const double fps = info.fps.value() > 0 ? info.fps.value() : 30.0;
        fpsSeen = fps;
        MistakeOptions o = options.detector;
        const bool predicted = !options.predictions.isEmpty() || options.overlays;
        const double confirm = options.confirmSeconds >= 0 ? options.confirmSeconds : (predicted ? 0.5 : 0.0);
        o.minFrames = confirmationFrames(fps, confirm);
        StreamMistakes sm;
        sm.stream = info.name;
        sm.demo = in.ref.demo;
        sm.frameOffset = info.frameOffset;
        if (options.baseline == QLatin1String("every")) {
            sm.mistakes = flagWholeDemonstration(int(in.labels.size()), QStringLiteral("any"));
        } else if (options.baseline == QLatin1String("repeats")) {
            sm.mistakes = flagRepeatedLabels(in.labels, dataset.vocabulary);
        } else {
            sm.mistakes = detect(dataset, task, in, o, options.online);
        }
        std::vector<Mistake> demoFrames = sm.mistakes;
        for (Mistake &m : demoFrames) {
            m.start += info.frameOffset;
            m.end += info.frameOffset;
            m.detectedAt += info.frameOffset;
        }
        views[in.ref.demo].push_back(demoFrames);
        DemonstrationMistakes &d = demos[in.ref.demo];
        if (d.demonstration.isEmpty()) {
            d.demonstration = dataset.demonstrations[std::size_t(in.ref.demo)].id;
            d.toleranceFrames = int(std::lround(options.toleranceSeconds * fps));
            if (truth) {
                auto t = truthMistakes(dataset, in.ref.demo);
                if (!t)
                    return Error{t.error()};
                d.truth = *t;
            }
        }
        run.streams.push_back(std::move(sm));
    }
    for (auto &[demo, d] : demos) {
        d.detected = mergeViews(views[demo]);
        run.demonstrations.push_back(d);
    }
    if (truth) {
        MistakeEvaluation e = evaluateMistakes(run.demonstrations, int(std::lround(options.toleranceSeconds * fpsSeen)));
        if (options.baseline == QLatin1String("every")) {
            // A flag over the whole demonstration says nothing about the type: per type, it
            // counts as one flag of every type the truth of the split holds.
            QStringList types;
            for (const DemonstrationMistakes &d : run.demonstrations)
                for (const Mistake &m : d.truth)
                    if (!types.contains(m.type))
                        types << m.type;
            std::vector<DemonstrationMistakes> typed = run.demonstrations;
            for (DemonstrationMistakes &d : typed) {
                std::vector<Mistake> flags;
                for (const QString &type : types)
                    for (Mistake m : d.detected) {
                        m.type = type;
                        flags.push_back(m);
                    }
                d.detected = flags;
            }
            e.perType = evaluateMistakes(typed, e.toleranceFrames).perType;
        }
        run.evaluation = e;
    }
    run.settings = options.detector.toJson();
    const bool predicted = !options.predictions.isEmpty() || options.overlays;
    run.settings.insert(QStringLiteral("labels"), !predicted ? QStringLiteral("ground truth") : options.overlays ? QStringLiteral("predictions") : options.predictions);
    run.settings.insert(QStringLiteral("online"), options.online);
    run.settings.insert(QStringLiteral("confirm_seconds"), options.confirmSeconds >= 0 ? options.confirmSeconds : (predicted ? 0.5 : 0.0));
    run.settings.insert(QStringLiteral("tolerance_seconds"), options.toleranceSeconds);
    if (!options.baseline.isEmpty())
        run.settings.insert(QStringLiteral("baseline"), options.baseline);
    run.settings.remove(QStringLiteral("min_frames")); // per stream, from the confirmation time and its fps
    return run;
}

std::vector<Mistake> detectMistakesInOverlay(const TaskModel &task, const Vocabulary &vocabulary, const StreamOverlay &overlay, double fps)
{
    MistakeOptions o;
    o.minFrames = confirmationFrames(fps);
    o.robustness = overlay.sets ? MistakeRobustness::Sets : MistakeRobustness::Labels;
    return detectMistakes(task, vocabulary, overlay.prediction, o, overlay.confidence, overlay.probabilities,
                          overlay.sets ? frameMajor(*overlay.sets) : std::vector<std::uint8_t>{});
}

Expected<void> writeMistakeRun(const MistakeRun &run, const QString &outDir)
{
    const QDir out(outDir);
    if (!QDir().mkpath(out.path()))
        return makeError(QStringLiteral("%1: cannot create the folder").arg(outDir));
    const QJsonObject extra{{QStringLiteral("detector"), run.settings}};
    for (const StreamMistakes &s : run.streams)
        if (auto ok = writeMistakesFile(out.filePath(s.stream + QStringLiteral(".mistakes.json")), QStringLiteral("stream"), s.stream, s.mistakes, extra); !ok)
            return ok;
    if (run.evaluation) {
        QJsonObject e = run.evaluation->toJson();
        e.insert(QStringLiteral("detector"), run.settings);
        e.insert(QStringLiteral("demonstrations"), int(run.demonstrations.size()));
        if (auto ok = writeFileAtomically(out.filePath(QStringLiteral("evaluation.json")), QJsonDocument(e).toJson(QJsonDocument::Indented)); !ok)
            return ok;
    }
    return {};
}

} // namespace xtas
