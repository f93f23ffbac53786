#pragma once
// The paper's Table 1, the choice of architecture on hand validation data: every row trained on
// hand_train (hand_val scored after every epoch, as `xtas train --val val` does) and scored on
// hand_val (Edit, F1@{10,25,50}, Acc), mean +- sample std over seeds, with the parameter count of
// every architecture and the commands of every run, written to DIR/table.{md,json}.
//
// A plan of runs (experimentplan.h, docs/cluster.md): one run per (row, seed), all in wave 1,
// row by row in table order and seed by seed within a row. Run i trains (or reuses / resumes)
// DIR/bundles/<row>_s<seed>, scores it and writes DIR/runs/<row>_s<seed>.json (options, commands,
// parameter count, scores, SHA-256 of the weights); a run whose record is there with the same
// options and still describes its bundle's weights is skipped. Collect only reads those files.

#include "common/expected.h"
#include "eval/metrics.h"
#include "experiments/experimentplan.h"
#include "ml/modelconfig.h"

#include <QByteArray>
#include <QString>
#include <QStringList>

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <vector>

namespace xtas {

struct ArchitectureRow {
    QString id;          // "mstcnpp12": DIR/bundles/<id>_s<seed>
    QString name;        // "MS-TCN++ (12 layers)", for the table
    ModelConfig config;  // ModelConfig::defaults(arch) with the row's changes; the data give features and classes
};

// The rows of Table 1 in table order: bilstm, tcn, asformer, mstcnpp10, mstcnpp12, mstcnpp14.
const std::vector<ArchitectureRow> &architectureRows();
QStringList architectureRowIds();

// What is wrong with a --archs selection (ids not among the rows, ids given twice, none at all),
// each named; empty when it is fine.
QString checkArchitectureSelection(const QStringList &ids);

// The selected rows whose architecture is not among `available` (this build's
// ModelConfig::architectures()), named with what the build has; empty when every one is there.
QString unavailableArchitectures(const QStringList &ids, const QStringList &available = ModelConfig::architectures());

struct ArchitectureOptions {
    QString dataset;
    std::vector<std::uint64_t> seeds{42, 123, 456};
    int epochs = 100;
    QStringList rows = architectureRowIds(); // the selection; the plan takes them in table order
    // Rows trained on only the first N of `seeds` (--row-seeds bilstm=1,asformer=1,tcn=2 is the
    // paper's own count of runs); a row not named here takes all of them.
    std::map<QString, int> rowSeeds;
    // ModelConfig::dropoutMasks of the rows with TCN layers (tcn, mstcnpp*; bilstm and asformer
    // have none), part of their runs' options.
    QString dropoutMasks = QStringLiteral("torch");
    QString outDir;
    QString commandLine; // how the experiment was started, recorded in the reports
};

struct ArchitectureResult {
    ArchitectureRow row;
    qint64 parameters = 0;                   // ModelConfig::parameterCount() for the data's features and classes
    std::vector<std::uint64_t> seeds;        // architectureRowSeeds() of the row
    std::vector<SegmentationScores> perSeed; // in the order of `seeds`
    std::vector<QStringList> commands;       // per seed: the xtas train and xtas eval command
    std::vector<QString> bundles;
};

struct ArchitectureReport {
    std::vector<ArchitectureResult> rows;    // in table order
    QString markdown;
    QByteArray json;
};

// What is wrong with options.rowSeeds (a row that is not among the rows, a count below 1 or above
// the number of seeds), each named; empty when it is fine.
QString checkRowSeeds(const ArchitectureOptions &options);

// The seeds a row is trained on: the first options.rowSeeds[id] of options.seeds, or all of them.
std::vector<std::uint64_t> architectureRowSeeds(const ArchitectureOptions &options, const QString &rowId);

// The selected rows in table order, with options.dropoutMasks in the configs of the rows with TCN layers.
std::vector<ArchitectureRow> selectedArchitectureRows(const ArchitectureOptions &options);

// One run per selected row and each of its seeds, all in wave 1.
ExperimentPlan architecturePlan(const ArchitectureOptions &options);

// Run `index`: trains its bundle on hand_train with hand_val as validation, scores it on hand_val
// and writes DIR/runs/<name>.json; skipped when that record is current. An error for a selection
// checkArchitectureSelection or unavailableArchitectures refuses.
Expected<void> runArchitectureRun(const ArchitectureOptions &options, int index, const std::function<void(const QString &)> &log,
                                  const std::atomic<bool> *cancel = nullptr);

// The table from DIR/runs/*.json, written to DIR/table.{md,json}. An error naming every run that
// is missing, unfinished, made with other options or whose weights have changed since.
Expected<ArchitectureReport> collectArchitectureExperiment(const ArchitectureOptions &options);

// Every run in order, then collect.
Expected<ArchitectureReport> runArchitectureExperiment(const ArchitectureOptions &options, const std::function<void(const QString &)> &log,
                                                       const std::atomic<bool> *cancel = nullptr);

} // namespace xtas
