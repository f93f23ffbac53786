#pragma once
// The intention study (docs/intention.md), per seed on the robot test split:
//   1. the price of going online: the offline Human-to-Robot MS-TCN++ against the same recipe
//      with causal convolutions (hand pretraining causal too), without and with the OnlineTAS
//      post-processing; Acc / Edit / F1@{10,25,50};
//   2. intention with the causal model, calibrated (temperature on robot_val, conformal sets on
//      robot_cal) and the task model learned from robot_train: next action at 1 s (top-1,
//      class-mean top-5, two baselines, conformal sets over several levels), long-term MoC,
//      early intention, adaptive conformal inference.
// Mean +- sample std over seeds, with the commands of every run, as Markdown, CSV, JSON and two
// plots (coverage of the next-action sets against the target; lead times of early intention).
// Finished runs are reused (an `xtas experiment transfer` folder gives the offline bundles).
//
// A plan of runs (experimentplan.h, docs/cluster.md): wave 1 the hand pretraining of every seed
// (Hand-Only, causal Hand-Only), wave 2 the fine-tuning (Human-to-Robot, causal Human-to-Robot),
// each after its seed's pretraining. A run scores what it trained and writes the numbers to
// DIR/runs/<name>.json; collect only reads those files (no torch), so where it runs cannot
// change the table.

#include "common/expected.h"
#include "experiments/experimentplan.h"
#include "ml/modelconfig.h"

#include <QByteArray>
#include <QString>

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

namespace xtas {

struct IntentionOptions {
    QString dataset;
    std::vector<std::uint64_t> seeds{42, 123, 456};
    int epochs = 100;
    QString transferDir;  // reuse its bundles/human_to_robot_s* (else trained here, with hand_only_s*)
    // ModelConfig::dropoutMasks of every run trained here (fine-tuning too), part of its options.
    QString dropoutMasks = QStringLiteral("torch");
    QString outDir;
    QString commandLine;  // how the experiment was started, recorded in the reports
};

struct IntentionReport {
    QString markdown, csv;
    QByteArray json;
};

// The runs: wave 1 hand_only_s<seed> (without --transfer) and causal_hand_s<seed>, wave 2
// human_to_robot_s<seed> (without --transfer) and causal_h2r_s<seed>, each after its seed's
// pretraining run. Bundles are DIR/bundles/<name>.
ExperimentPlan intentionPlan(const IntentionOptions &options);

// Run `index`: trains (or reuses / resumes) its bundle and writes DIR/runs/<name>.json. The
// Human-to-Robot run scores its model on robot_test; the causal Human-to-Robot run calibrates its
// model (robot_val, robot_cal) and scores it online with the task model of robot_train (and the
// transfer folder's offline model with --transfer). An error when a run it needs has not finished.
Expected<void> runIntentionRun(const IntentionOptions &options, int index, const std::function<void(const QString &)> &log,
                               const std::atomic<bool> *cancel = nullptr);

// The tables and plots from DIR/runs/*.json, written to DIR/intention.{md,csv,json}, the plots
// and DIR/TASK.json. An error naming every run that is missing, unfinished, made with other
// options or whose weights have changed since.
Expected<IntentionReport> collectIntentionExperiment(const IntentionOptions &options);

// Every run in order, then collect.
Expected<IntentionReport> runIntentionExperiment(const IntentionOptions &options, const std::function<void(const QString &)> &log,
                                                 const std::atomic<bool> *cancel = nullptr);

} // namespace xtas
