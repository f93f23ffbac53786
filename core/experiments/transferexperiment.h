#pragma once
// The paper's human-to-robot transfer experiment (Table 2): per seed, Hand-Only (train on the hand
// training split, test zero-shot on the robot test split), Robot-Only (train from scratch on the
// robot training split) and Human-to-Robot (fine-tune the Hand-Only model on the robot training
// split with the same recipe). Mean +- sample std over seeds, written as Markdown, CSV and JSON
// with the commands that reproduce every run. Finished runs are reused when rerun in the same
// folder, interrupted ones resumed.

#include "common/expected.h"
#include "eval/metrics.h"
#include "experiments/experimentplan.h"
#include "ml/modelconfig.h"

#include <QString>
#include <QStringList>

#include <atomic>
#include <functional>
#include <vector>

namespace xtas {

struct TransferOptions {
    QString dataset;
    std::vector<std::uint64_t> seeds{42, 123, 456};
    int epochs = 100;
    int batchSize = 1;
    // Validation (robot_val, hand_val) after every Nth epoch and the last: a progress signal only,
    // the weights and the tables are the same whatever N; every 10 instead of every epoch saves
    // about 12% of the study's run time (README, Benchmarks).
    int validateEvery = 10;
    // Its arch and dropoutMasks (also used when fine-tuning) are part of every run's options: a
    // run recorded with other masks is trained again, and collect refuses it.
    ModelConfig config = ModelConfig::defaults(QStringLiteral("mstcnpp"));
    QString outDir;
    QString commandLine; // how the experiment was started, recorded in the reports
    // Adds the "+ VLM" row: the Human-to-Robot predictions corrected by this VLM endpoint (or
    // "simulate:accuracy=0.6") under the edit-safe rule, confidence from a temperature fitted on
    // robot_val. Empty: no such row.
    QString vlmEndpoint;
    QString vlmModel;
};

struct TransferRow {
    QString method;                          // "Hand-Only", "Robot-Only", "Human-to-Robot"
    std::vector<SegmentationScores> perSeed;
    std::vector<QString> bundles;
    std::vector<QString> commands;
};

struct TransferReport {
    std::vector<TransferRow> rows;
    QString markdown, csv;
    QByteArray json;
};

// The runs (experimentplan.h): wave 1 Hand-Only and Robot-Only of every seed, wave 2 Human-to-Robot of
// every seed, each after its seed's Hand-Only run. Bundles are DIR/bundles/<name>.
ExperimentPlan transferPlan(const TransferOptions &options);

// Run `index` of the plan: trains (or reuses / resumes) its bundle, scores it on robot_test (and
// with the VLM for Human-to-Robot when asked) and writes DIR/runs/<name>.json. An error when the
// run it needs has not finished.
Expected<void> runTransferRun(const TransferOptions &options, int index, const std::function<void(const QString &)> &log,
                              const std::atomic<bool> *cancel = nullptr);

// The tables from DIR/runs/*.json, written to DIR/transfer.{md,csv,json}. An error listing every
// run that is missing, unfinished or was made with other options.
Expected<TransferReport> collectTransferExperiment(const TransferOptions &options);

// Every run in order, then collect. `log` receives progress lines (runs starting and ending,
// every training epoch).
Expected<TransferReport> runTransferExperiment(const TransferOptions &options, const std::function<void(const QString &)> &log,
                                               const std::atomic<bool> *cancel = nullptr);

} // namespace xtas
