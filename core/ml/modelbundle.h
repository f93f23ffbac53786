#pragma once
// ModelBundle: a trained model as a folder: model.pt (the weights, written by core/ml) and
// model.json (everything else, plain JSON): architecture and config, vocabulary, feature
// dimension, parameter count, recipe, seed, the bundle it was initialised from, per-epoch
// history, and the training state (so an interrupted run can resume). Later stages add the
// temperature and conformal thresholds under "calibration".

#include "common/expected.h"
#include "ml/modelconfig.h"
#include "ml/trainrecipe.h"

#include <QJsonArray>
#include <QJsonObject>
#include <QString>
#include <QStringList>

#include <optional>
#include <vector>

namespace xtas {

struct EpochRecord {
    int epoch = 0; // 1-based
    double trainLoss = 0;
    double learningRate = 0;
    double seconds = 0;
    double trainAccuracy = -1;     // frame accuracy on the training batches (dropout on), x100
    std::optional<QJsonObject> validation; // acc, edit, f1_10, f1_25, f1_50, loss
    // Where the epoch's time went, in seconds: data (batches), forward (with the loss), backward,
    // optimizer, metrics (training accuracy), validation, checkpoint (weights and optimizer state
    // written after the epoch; not part of `seconds`). Empty in bundles written before it existed.
    QJsonObject timing;
};

inline constexpr int kBundleSchemaVersion = 1;

// Whether two `init` values name the same start: both none (random initialisation), or the same
// folder however it is written (relative or absolute).
bool sameInit(const QString &a, const QString &b);

struct ModelBundle {
    QString folder;
    ModelConfig config;
    QStringList vocabulary;  // class names, id order
    qint64 parameters = 0;
    TrainRecipe recipe;
    QString init;            // source bundle folder, empty for random initialisation
    QString initSha256;      // SHA-256 (hex) of the source's model.pt when fine-tuning started; empty if unknown
    QString state = QStringLiteral("complete"); // "training", "interrupted" or "complete"
    QJsonObject data;        // what it was trained on: dataset, domain, split, streams, frames
    QJsonObject calibration; // temperature, conformal thresholds (uncertainty stage)
    QJsonObject files;       // SHA-256 (hex) of "model.pt" and, while resumable, "optimizer.pt"
    std::vector<EpochRecord> history;

    QString modelPath() const;   // folder/model.pt
    QString jsonPath() const;    // folder/model.json
    QString optimizerPath() const; // folder/optimizer.pt (only while resumable)
    // The recorded SHA-256 of "model.pt" / "optimizer.pt"; empty for bundles written before
    // checksums were recorded (they load unchecked).
    QString sha256(const QString &file) const { return files.value(file).toString(); }

    QJsonObject toJson() const;
    static Expected<ModelBundle> fromJson(const QJsonObject &o, const QString &folder);
    // Reads model.json and checks its fields (ranges and types of the configuration and the
    // calibration, naming the field); checks that model.pt exists. Errors name the file.
    static Expected<ModelBundle> read(const QString &folder);
    Expected<void> writeJson() const;
};

} // namespace xtas
