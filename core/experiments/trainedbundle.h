#pragma once
// The experiments' run cache: a bundle of the same run (epochs, seed, architecture, causal, the
// bundle it started from) that finished is reused, an interrupted one resumed, anything else
// trained afresh (replaced), so rerunning an experiment in the same folder only does what is missing.
// And what the experiments share around it: scoring a bundle on a split, a bundle's state for
// messages, and a run record checked against the weights it describes (what --collect takes).

#include "common/expected.h"
#include "data/dataset.h"
#include "eval/metrics.h"
#include "experiments/experimentplan.h"
#include "ml/trainer.h"

#include <atomic>
#include <functional>
#include <optional>

namespace xtas {

// `options.outDir` is the bundle. `log` receives "reusing ..." / "training ..." and every epoch.
// A fine-tuning run is the same run only while its source holds the weights it started from.
// A run from scratch is the same run only with the same architecture (stages, layers, maps,
// dropout, channel masking, feature dimension) too; a fine-tuning run takes its source's. Either
// way it must have drawn its dropout masks the same way (options.dropoutMasks, else the config's,
// or the source bundle's when fine-tuning).
Expected<void> ensureTrained(const TrainingSet &train, const TrainingSet *validation, const Vocabulary &vocabulary, TrainOptions options,
                             const QString &what, const std::function<void(const QString &)> &log, const std::atomic<bool> *cancel);

// The MS-TCN metrics of the bundle's argmax predictions on `split` (its labels, the vocabulary's
// background). `cancel` is looked at between streams.
Expected<SegmentationScores> scoreBundle(const QString &bundle, const Dataset &ds, const QString &split, const std::atomic<bool> *cancel = nullptr);

// "bundle complete after 2 of 2 epochs", "bundle interrupted after 1 of 100 epochs", "no bundle".
QString bundleState(const QString &folder);

// Empty when `folder` holds finished weights (with this SHA-256 of model.pt, when given) and, when
// fine-tuned, its source still holds the weights it started from; else what is wrong.
QString weightsProblem(const QString &folder, const std::optional<QString> &sha = std::nullopt);

// What a run record written before a key field existed counts as, for every experiment:
// dropout_masks "torch" (what every run drew before --dropout-masks).
const QJsonObject &runKeyDefaults();

// readRunRecord(path, key, defaults), and the finished weights in `bundle` must be the ones the record names
// (model_sha256). `problem`, for "<run> (run <i>: <problem>)": no file (with the bundle's state),
// not JSON, other options, or "<path> does not describe the weights in <bundle> now; <state>".
RunRecord finishedRunRecord(const QString &path, const QJsonObject &key, const QString &bundle, const QJsonObject &defaults = runKeyDefaults());

} // namespace xtas
