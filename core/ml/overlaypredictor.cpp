#include "ml/overlaypredictor.h"

#include "ml/trainer.h"
#include "uncertainty/calibratedframes.h"

#include <QThread>

namespace xtas {

Expected<OverlayPredictor> OverlayPredictor::load(const QString &bundleFolder, const Vocabulary &datasetVocabulary)
{
    Expected<Segmenter> segmenter = Segmenter::load(bundleFolder);
    if (!segmenter)
        return makeError(segmenter.error());
    if (const QString mismatch = segmenter->vocabularyMismatch(datasetVocabulary.names()); !mismatch.isEmpty())
        return makeError(mismatch);
    OverlayPredictor out(std::move(*segmenter));
    const QJsonObject calibration = out.bundle().calibration;
    out.m_temperature = calibration.value(QStringLiteral("temperature")).toDouble(1.0);
    if (calibration.contains(QStringLiteral("conformal"))) {
        auto t = ConformalThresholds::fromJson(calibration.value(QStringLiteral("conformal")).toObject(), datasetVocabulary.size(),
                                               out.bundle().jsonPath());
        if (!t)
            return makeError(t.error());
        out.m_thresholds = *t;
    }
    return out;
}

Expected<StreamOverlay> OverlayPredictor::predict(const Dataset &dataset, StreamRef ref, const FlagOptions &flags) const
{
    const StreamInfo &info = dataset.stream(ref);
    if (info.features.isEmpty())
        return makeError(QStringLiteral("%1: stream %2 has no features (extract them first)").arg(dataset.root, info.name));
    Expected<FloatMatrix> features = dataset.loadFeatures(ref);
    if (!features)
        return makeError(features.error());
    Expected<FloatMatrix> logits = m_segmenter.logits(*features, dataset.absolutePath(info.features));
    if (!logits)
        return makeError(logits.error());
    const CalibratedFrames frames = calibrateFrames(*logits, m_temperature, m_thresholds);
    StreamOverlay out;
    out.stream = info.name;
    out.prediction = Segmenter::argmax(*logits);
    out.confidence = frames.confidence;
    out.setSize = frames.setSize;
    out.sets = frames.sets;
    out.setProbabilities(frames.probabilities);
    out.flags = flagSegments(out.prediction, out.confidence, flags);
    return out;
}

Expected<std::vector<StreamOverlay>> predictOverlays(const Dataset &dataset, const QString &bundleFolder, const QStringList &streams,
                                                     int threads, const std::atomic<bool> *cancel,
                                                     const std::function<void(int index, int total, const QString &stream)> &progress)
{
    setTorchThreads(threads > 0 ? threads : std::max(1, QThread::idealThreadCount() - 1));
    Expected<OverlayPredictor> predictor = OverlayPredictor::load(bundleFolder, dataset.vocabulary);
    if (!predictor)
        return makeError(predictor.error());
    std::vector<StreamOverlay> out;
    for (int i = 0; i < streams.size(); ++i) {
        if (cancel && cancel->load())
            break;
        const StreamRef ref = dataset.find(streams[i]);
        if (!ref.isValid())
            return makeError(QStringLiteral("%1: no stream named %2").arg(dataset.root, streams[i]));
        if (progress)
            progress(i, int(streams.size()), streams[i]);
        Expected<StreamOverlay> overlay = predictor->predict(dataset, ref);
        if (!overlay)
            return makeError(overlay.error());
        out.push_back(std::move(*overlay));
    }
    return out;
}

} // namespace xtas
