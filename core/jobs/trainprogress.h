#pragma once
// The per-epoch progress protocol between `xtas train` and whoever runs it (the workbench's
// fine-tuning job), defined once for both ends. `xtas train --progress json` writes one JSON
// object per line on stderr after every epoch (JSON lines):
//   {"event":"epoch","epoch":3,"epochs":100,"loss":4.2479,"train_acc":46.72,"lr":0.000452,
//    "val":{"loss":3.1,"acc":51.5,"edit":40.2,"f1_50":30.1},"seconds":11.0,"eta":1301}
// ("val" only with --val, and only on the epochs it validates; accuracies and scores in %, seconds of that epoch, eta in seconds).
// Without --progress json the same values are written as a line for people, "epoch 3/100 loss ...".
// Other lines (the start line, warnings) are no progress and are passed over by the reader.

#include <QByteArray>
#include <QString>

#include <optional>

namespace xtas {

struct TrainEpochLine {
    int epoch = 0;
    int epochs = 0;
    double loss = 0;
    double trainAccuracy = 0;
    double learningRate = 0;
    std::optional<double> valLoss, valAccuracy, valEdit, valF1;
    double seconds = 0;
    double etaSeconds = 0;
};

// The JSON line, without its newline.
QByteArray trainProgressJson(const TrainEpochLine &e);
// The line for a terminal: "epoch 3/100 loss 4.2479 train_acc 46.72 lr 4.52e-04 [val_loss ...
// val_acc ... val_edit ... val_f1_50 ...] seconds 11.0 eta 1301".
QString trainProgressText(const TrainEpochLine &e);
// A JSON progress line, or nothing for any other line (not JSON, another event, a field missing
// or out of range: an epoch outside 1..epochs, a negative or non-finite number).
std::optional<TrainEpochLine> parseTrainProgress(const QString &line);

} // namespace xtas
