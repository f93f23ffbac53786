#pragma once
// A conformal study: thresholds from a calibration prediction set at one or more target levels,
// both methods evaluated on a test set, reported as the JSON of `xtas conformal`, as CSV, and as
// the paper's two plots (coverage against target with the diagonal; mean set size against target).

#include "common/expected.h"
#include "uncertainty/conformal.h"
#include "uncertainty/temperaturescaling.h"

#include <QJsonObject>
#include <QString>

#include <vector>

namespace xtas {

inline const std::vector<int> kPaperTargetPercents{80, 85, 90, 93, 95, 97, 99};

struct ConformalStudyOptions {
    double temperature = 1.0;
    std::vector<Alpha> levels;
    ScoreOptions score;
    bool global = true;
    bool classwise = true;
};

struct ConformalLevelResult {
    ConformalThresholds thresholds;
    CoverageReport global, classwise;
};

std::vector<ConformalLevelResult> runConformalStudy(const LabelledLogits &calibration, const LabelledLogits &test,
                                                    const ConformalStudyOptions &options);

// {"alpha", "temperature", "global": {...}, "classwise": {"q", "kappa", ...}} for one level.
QJsonObject conformalLevelJson(const ConformalLevelResult &r, const ConformalStudyOptions &options);
QString conformalCsv(const std::vector<ConformalLevelResult> &results, const ConformalStudyOptions &options, const QString &label = QString());

// One curve per (label, method) of coverage or mean set size against the target level.
struct StudyCurves {
    QString label; // e.g. "Robot-Only"
    std::vector<ConformalLevelResult> results;
};
// Writes coverage.png/.svg and set_size.png/.svg into `folder`.
Expected<void> writeConformalPlots(const std::vector<StudyCurves> &curves, const ConformalStudyOptions &options,
                                   int classes, const QString &folder, const QString &title);

} // namespace xtas
