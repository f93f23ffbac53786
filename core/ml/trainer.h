#pragma once
// Training a segmentation model (plain API; the torch code is in trainer.cpp): the recipe of
// docs/method.md, Loss and training, deterministic for a seed and thread count, a checkpoint after every epoch
// (model.pt, optimizer.pt, model.json with the history), clean interruption and resumption.

#include "common/expected.h"
#include "data/vocabulary.h"
#include "eval/metrics.h"
#include "ml/modelbundle.h"
#include "ml/trainingset.h"

#include <atomic>
#include <functional>
#include <optional>

namespace xtas {

struct TrainOptions {
    ModelConfig config;        // ignored when initialising from a bundle (its config is used)
    std::optional<bool> causal; // overrides config.causal, also of an initialising bundle
    std::optional<QString> dropoutMasks; // overrides config.dropoutMasks, also of an initialising bundle
    TrainRecipe recipe;
    QString outDir;            // the bundle folder to write
    QString initBundle;        // fine-tune every parameter from this bundle
    bool resume = false;       // continue an interrupted run in outDir
    // Validation after every Nth epoch and after the last (N >= 1). The weights do not depend on
    // it (the model is the last epoch's and validation draws nothing); epochs without it have no
    // validation record.
    int validateEvery = 1;
    QJsonObject data;          // recorded in model.json
};

struct TrainProgress {
    int epoch = 0;             // 1-based, the epoch just finished (0 while inside the first)
    int epochs = 0;
    int step = 0;              // batches done in the current epoch
    int steps = 0;
    const EpochRecord *record = nullptr; // set when an epoch finished
};

// Sets torch's intra-op threads (torch defaults to 1 here); n <= 0 means all cores. Returns the count.
int setTorchThreads(int n);

// Trains, writing the bundle to options.outDir after every epoch. `validation` may be null.
// On cancel the last finished epoch stays as a valid, resumable bundle (state "interrupted") and
// the error says how to resume.
Expected<ModelBundle> trainModel(const TrainingSet &train, const TrainingSet *validation, const Vocabulary &vocabulary,
                                 const TrainOptions &options, const std::function<void(const TrainProgress &)> &progress = {},
                                 const std::atomic<bool> *cancel = nullptr);

} // namespace xtas
