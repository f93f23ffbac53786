#pragma once
// The mistakes study (docs/results/mistakes.md): on the robot test split (task model from
// robot_train, predictions of the Human-to-Robot bundles) and on the hand validation split (task
// model from hand_train, predictions of the Hand-Only bundles) of an `xtas experiment transfer`
// folder: the detector on the ground truth, on each seed's predictions with labels only, with the
// conformal sets and weighed by probability, beside two baselines (flag every demonstration;
// flag repeated labels only). Per type and overall precision / recall / F1, mean delay, and per
// demonstration; mean +- sample std over seeds.

#include "common/expected.h"

#include <QString>

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

namespace xtas {

struct MistakesExperimentOptions {
    QString dataset;
    QString transferDir;
    QString detectorDataset;  // optional: a mistake-rich dataset, the detector alone on its ground truth
    std::vector<std::uint64_t> seeds{42, 123, 456};
    QString outDir;
    QString commandLine;
    int threads = 0;
    // Set (Ctrl-C): the study stops between steps and inside predictions, writing no report.
    const std::atomic<bool> *cancel = nullptr;
};

Expected<QString> runMistakesExperiment(const MistakesExperimentOptions &options, const std::function<void(const QString &)> &log);

} // namespace xtas
