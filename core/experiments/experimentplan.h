#pragma once
// An experiment as a plan of runs, so that it runs the same way on one machine and on a Slurm
// cluster (docs/cluster.md):
//   plan    the ordered runs, each a folder of its own, with the runs it needs first;
//   run i   one run by index (`xtas experiment ... --run-index i`), writing only its own folder
//           and DIR/runs/<name>.json;
//   collect the tables from the run files, naming every run that is missing or unfinished.
// A local experiment runs every index in order and then collects, so a local and a cluster run
// with the same seeds and threads give the same table by construction.
//
// On a cluster the runs become one job array per wave (the runs whose dependencies are all in
// earlier waves): DIR/submit.sbatch for the first wave, DIR/submit_2.sbatch ... for the next, each
// submitted with --dependency=afterok:<the previous array's job id> (sbatch --parsable), never a
// sleep. A plan lists its runs wave by wave, so a wave is a contiguous index range and the array
// task id is the run index.

#include "common/expected.h"

#include <QJsonObject>
#include <QString>
#include <QStringList>

#include <functional>
#include <vector>

namespace xtas {

struct PlannedRun {
    QString name;           // e.g. "hand_only_s42": DIR/bundles/<name>, DIR/runs/<name>.json
    QString what;           // "Hand-Only, seed 42", for messages
    std::vector<int> after; // indices of the runs that must have finished first
};

struct ExperimentPlan {
    QString experiment;     // "transfer", "intention"
    std::vector<PlannedRun> runs;

    // Per run, 0 when it needs nothing, else 1 + the largest wave of what it needs.
    std::vector<int> waves() const;
    // Empty when every dependency points to an earlier wave and the waves are contiguous in index
    // order, else what is wrong.
    QString check() const;
    // DIR/plan.json content: the runs, their folders and dependencies.
    QByteArray toJson() const;
};

struct SlurmOptions {
    QString dir;               // the experiment folder (absolute)
    QString program;           // absolute path of the xtas that writes the scripts
    QStringList arguments;     // "experiment" "transfer" ... "--out" DIR "--threads" N (no --slurm options)
    int threads = 1;           // --cpus-per-task
    QStringList sbatchOptions; // more #SBATCH lines, e.g. "--partition=gpu", "--time=02:00:00"
};

struct SlurmArray {
    QString script;            // DIR/submit.sbatch, DIR/submit_2.sbatch, ...
    int first = 0, last = 0;   // run indices = array task ids
};

struct SlurmScripts {
    std::vector<SlurmArray> arrays;
    QString wrapper;           // DIR/submit.sh: submits every array with its dependency
    QStringList commands;      // the sbatch commands, for --no-submit to print
};

// A run's record (DIR/runs/<name>.json) as collect reads it: the object, or why it does not
// count (no file, not JSON, made with other options than `key`), for collect's message. A key
// field the record lacks counts as its value in `defaults` (records written before the option
// existed, e.g. dropout_masks "torch").
struct RunRecord {
    QJsonObject json;
    QString problem; // empty when the record counts
    bool absent = false; // no file at all: the caller adds what it knows of the run's bundle
};
RunRecord readRunRecord(const QString &path, const QJsonObject &key, const QJsonObject &defaults = {});

// Single-quoted for bash.
QString shellQuote(const QString &s);

// Writes DIR/submit.sbatch (+ DIR/submit_K.sbatch per later wave), DIR/submit.sh, DIR/plan.json
// and creates DIR/logs.
Expected<SlurmScripts> writeSlurmScripts(const ExperimentPlan &plan, const SlurmOptions &options);

// Submits the arrays in order with `sbatch --parsable` (the `sbatch` on PATH), each later one with
// --dependency=afterok:<previous id> --kill-on-invalid-dep=yes. Returns the job ids. Errors
// quote sbatch's own message.
Expected<QStringList> submitSlurmScripts(const SlurmScripts &scripts, const std::function<void(const QString &)> &log);

} // namespace xtas
