#pragma once
// OverlayPredictor: a model bundle with its stored calibration, run on one stream at a time to
// give the workbench's overlay (prediction, calibrated confidence, conformal sets, flags).
// Plain C++ API (torch stays in segmenter.cpp); call it from a worker thread.

#include "review/streamoverlay.h"
#include "data/dataset.h"
#include "ml/segmenter.h"
#include "uncertainty/conformal.h"

#include <atomic>
#include <functional>
#include <optional>
#include <vector>

namespace xtas {

class OverlayPredictor {
public:
    // Errors: the bundle cannot be loaded, its classes are not the dataset's, its calibration is
    // unreadable (each names the bundle's files).
    static Expected<OverlayPredictor> load(const QString &bundleFolder, const Vocabulary &datasetVocabulary);

    Expected<StreamOverlay> predict(const Dataset &dataset, StreamRef ref, const FlagOptions &flags = {}) const;
    const ModelBundle &bundle() const { return m_segmenter.bundle(); }
    bool isCalibrated() const { return m_thresholds.has_value(); }
    double temperature() const { return m_temperature; }

private:
    explicit OverlayPredictor(Segmenter segmenter) : m_segmenter(std::move(segmenter)) {}
    Segmenter m_segmenter;
    double m_temperature = 1.0;
    std::optional<ConformalThresholds> m_thresholds;
};

// The overlays of `streams` (by name) with the bundle at `bundleFolder`, for a background job:
// stops between streams once `cancel` is true (returning those done), reports each stream before
// it starts. `threads` <= 0 leaves one core to the caller's GUI thread.
Expected<std::vector<StreamOverlay>> predictOverlays(const Dataset &dataset, const QString &bundleFolder, const QStringList &streams,
                                                     int threads, const std::atomic<bool> *cancel,
                                                     const std::function<void(int index, int total, const QString &stream)> &progress);

} // namespace xtas
