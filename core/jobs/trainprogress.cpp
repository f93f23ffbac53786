#include "jobs/trainprogress.h"

#include <QJsonDocument>
#include <QJsonObject>

#include <cmath>

namespace xtas {

QByteArray trainProgressJson(const TrainEpochLine &e)
{
    QJsonObject o{{QStringLiteral("event"), QStringLiteral("epoch")},
                  {QStringLiteral("epoch"), e.epoch},
                  {QStringLiteral("epochs"), e.epochs},
                  {QStringLiteral("loss"), e.loss},
                  {QStringLiteral("train_acc"), e.trainAccuracy},
                  {QStringLiteral("lr"), e.learningRate},
                  {QStringLiteral("seconds"), e.seconds},
                  {QStringLiteral("eta"), e.etaSeconds}};
    if (e.valLoss || e.valAccuracy || e.valEdit || e.valF1)
        o.insert(QStringLiteral("val"), QJsonObject{{QStringLiteral("loss"), e.valLoss.value_or(0.0)},
                                                    {QStringLiteral("acc"), e.valAccuracy.value_or(0.0)},
                                                    {QStringLiteral("edit"), e.valEdit.value_or(0.0)},
                                                    {QStringLiteral("f1_50"), e.valF1.value_or(0.0)}});
    return QJsonDocument(o).toJson(QJsonDocument::Compact);
}

QString trainProgressText(const TrainEpochLine &e)
{
    QString line = QStringLiteral("epoch %1/%2 loss %3 train_acc %4 lr %5")
                       .arg(e.epoch).arg(e.epochs).arg(e.loss, 0, 'f', 4).arg(e.trainAccuracy, 0, 'f', 2).arg(e.learningRate, 0, 'e', 2);
    if (e.valLoss)
        line += QStringLiteral(" val_loss %1 val_acc %2 val_edit %3 val_f1_50 %4")
                    .arg(*e.valLoss, 0, 'f', 4).arg(e.valAccuracy.value_or(0.0), 0, 'f', 2)
                    .arg(e.valEdit.value_or(0.0), 0, 'f', 2).arg(e.valF1.value_or(0.0), 0, 'f', 2);
    return line + QStringLiteral(" seconds %1 eta %2").arg(e.seconds, 0, 'f', 1).arg(e.etaSeconds, 0, 'f', 0);
}

std::optional<TrainEpochLine> parseTrainProgress(const QString &line)
{
    if (!line.startsWith(QLatin1Char('{')))
        return std::nullopt;
    QJsonParseError error;
    const QJsonDocument doc = QJsonDocument::fromJson(line.toUtf8(), &error);
    if (error.error != QJsonParseError::NoError || !doc.isObject())
        return std::nullopt;
    const QJsonObject o = doc.object();
    if (o.value(QStringLiteral("event")).toString() != QLatin1String("epoch"))
        return std::nullopt;
    bool bad = false;
    const auto number = [&bad](const QJsonObject &from, const char *key) {
        const QJsonValue v = from.value(QLatin1String(key));
        if (!v.isDouble() || !std::isfinite(v.toDouble()) || v.toDouble() < 0)
            bad = true;
        return v.toDouble();
    };
    const auto count = [&](const char *key) {
        const double v = number(o, key);
        if (v != std::floor(v) || v > 1e9)
            bad = true;
        return int(std::min(v, 1e9));
    };
    TrainEpochLine e;
    e.epoch = count("epoch");
    e.epochs = count("epochs");
    e.loss = number(o, "loss");
    e.trainAccuracy = number(o, "train_acc");
    e.learningRate = number(o, "lr");
    e.seconds = number(o, "seconds");
    e.etaSeconds = number(o, "eta");
    if (o.contains(QStringLiteral("val"))) {
        const QJsonObject v = o.value(QStringLiteral("val")).toObject();
        e.valLoss = number(v, "loss");
        e.valAccuracy = number(v, "acc");
        e.valEdit = number(v, "edit");
        e.valF1 = number(v, "f1_50");
    }
    if (bad || e.epoch < 1 || e.epoch > e.epochs)
        return std::nullopt;
    return e;
}

} // namespace xtas
