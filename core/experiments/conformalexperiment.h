#pragma once
// The paper's conformal study (its coverage and set-size figure): for both training regimes of the
// transfer experiment (Robot-Only and Human-to-Robot bundles of one seed), the temperature fitted
// on robot_val, thresholds on robot_cal, coverage and set size on robot_test for every target
// level and both methods; Markdown, CSV, JSON and the two plots.

#include "common/expected.h"
#include "uncertainty/conformal.h"

#include <QString>

#include <cstdint>

namespace xtas {

struct ConformalExperimentOptions {
    QString dataset;
    QString transferDir;      // the output folder of `xtas experiment transfer`
    std::uint64_t seed = 42;
    ScoreOptions score;
    QString outDir;
    QString commandLine;
};

// Returns the Markdown report; errors name the missing bundle or file.
Expected<QString> runConformalExperiment(const ConformalExperimentOptions &options);

} // namespace xtas
