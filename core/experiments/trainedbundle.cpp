#include "experiments/trainedbundle.h"

#include "common/counted.h"
#include "ml/segmenter.h"
#include "ml/splitinference.h"

#include <QDir>
#include <QFileInfo>

namespace xtas {

namespace {

// What makes two models from scratch the same network (the vocabulary gives the classes).
bool sameArchitecture(const ModelConfig &a, const ModelConfig &b)
{
    return a.arch == b.arch && a.causal == b.causal && a.stages == b.stages && a.layersPG == b.layersPG && a.layersR == b.layersR &&
           a.featureMaps == b.featureMaps && a.dropout == b.dropout && a.channelMasking == b.channelMasking && a.featureDim == b.featureDim;
}

// Empty unless a fine-tuned bundle's source holds other weights now than those it started from.
// Nothing to compare is no problem: trained from scratch, a checksum never recorded, or a source
// no longer where it was (an experiment folder moved or copied elsewhere keeps its old paths).
QString sourceProblem(const ModelBundle &b)
{
    if (b.init.isEmpty() || b.initSha256.isEmpty())
        return QString();
    auto source = ModelBundle::read(b.init);
    if (!source || source->sha256(QStringLiteral("model.pt")) == b.initSha256)
        return QString();
    return QStringLiteral("fine-tuned from %1, which has been trained again since").arg(b.init);
}

} // namespace

Expected<void> ensureTrained(const TrainingSet &train, const TrainingSet *validation, const Vocabulary &vocabulary, TrainOptions options,
                             const QString &what, const std::function<void(const QString &)> &log, const std::atomic<bool> *cancel)
{
    const QString bundle = options.outDir;
    auto existing = ModelBundle::read(bundle);
    // The same run: epochs, seed, architecture (causal included) and the bundle it started from,
    // with the weights it had then (a source trained again makes its fine-tuning stale).
    ModelConfig wanted = options.config;
    if (options.causal)
        wanted.causal = *options.causal;
    const bool sameStart = existing && sameInit(existing->init, options.initBundle) && sourceProblem(*existing).isEmpty();
    // How the masks are drawn changes the run (not the network): what trainModel will use.
    QString masks = options.dropoutMasks.value_or(wanted.dropoutMasks);
    if (!options.dropoutMasks && !options.initBundle.isEmpty())
        if (auto source = ModelBundle::read(options.initBundle))
            masks = source->config.dropoutMasks;
    const bool same = sameStart && existing->recipe.epochs == options.recipe.epochs && existing->recipe.seed == options.recipe.seed &&
                      existing->config.causal == wanted.causal && existing->config.arch == wanted.arch &&
                      existing->config.dropoutMasks == masks &&
                      (!options.initBundle.isEmpty() || sameArchitecture(existing->config, wanted));
    if (same && existing->state == QLatin1String("complete")) {
        log(QStringLiteral("%1: reusing the finished %2").arg(what, bundle));
        return {};
    }
    options.resume = same && existing->state != QLatin1String("complete");
    if (!options.resume && QFileInfo::exists(bundle))
        QDir(bundle).removeRecursively(); // a run of something else
    log(QStringLiteral("%1: training -> %2").arg(what, bundle));
    const auto progress = [&](const TrainProgress &p) {
        if (!p.record)
            return;
        QString line = QStringLiteral("  epoch %1/%2 loss %3").arg(p.epoch).arg(p.epochs).arg(p.record->trainLoss, 0, 'f', 4);
        if (p.record->validation)
            line += QStringLiteral(" val_acc %1 val_edit %2").arg(p.record->validation->value(QStringLiteral("acc")).toDouble(), 0, 'f', 2)
                        .arg(p.record->validation->value(QStringLiteral("edit")).toDouble(), 0, 'f', 2);
        log(line + QStringLiteral(" (%1 s)").arg(p.record->seconds, 0, 'f', 1));
    };
    auto trained = trainModel(train, validation, vocabulary, options, progress, cancel);
    if (!trained)
        return Error{trained.error()};
    return {};
}

Expected<SegmentationScores> scoreBundle(const QString &bundle, const Dataset &ds, const QString &split, const std::atomic<bool> *cancel)
{
    auto model = Segmenter::load(bundle);
    if (!model)
        return Error{model.error()};
    auto logits = splitLogits(*model, ds, split, true, cancel);
    if (!logits)
        return Error{logits.error()};
    return scoreLogits(*logits, ds.vocabulary);
}

QString bundleState(const QString &folder)
{
    auto b = ModelBundle::read(folder);
    return b ? QStringLiteral("bundle %1 after %2 of %3").arg(b->state).arg(b->history.size()).arg(counted(b->recipe.epochs, QStringLiteral("epoch")))
             : QStringLiteral("no bundle");
}

QString weightsProblem(const QString &folder, const std::optional<QString> &sha)
{
    auto b = ModelBundle::read(folder);
    if (!b || b->state != QLatin1String("complete") || (sha && b->sha256(QStringLiteral("model.pt")) != *sha))
        return bundleState(folder);
    if (const QString source = sourceProblem(*b); !source.isEmpty())
        return QStringLiteral("bundle complete, but %1").arg(source);
    return QString();
}

const QJsonObject &runKeyDefaults()
{
    static const QJsonObject defaults{{QStringLiteral("dropout_masks"), QStringLiteral("torch")}};
    return defaults;
}

RunRecord finishedRunRecord(const QString &path, const QJsonObject &key, const QString &bundle, const QJsonObject &defaults)
{
    RunRecord record = readRunRecord(path, key, defaults);
    if (!record.problem.isEmpty()) {
        if (record.absent)
            record.problem += QStringLiteral("; ") + bundleState(bundle);
        return record;
    }
    if (const QString problem = weightsProblem(bundle, record.json.value(QStringLiteral("model_sha256")).toString()); !problem.isEmpty())
        record.problem = QStringLiteral("%1 does not describe the weights in %2 now; %3").arg(path, bundle, problem);
    return record;
}

} // namespace xtas
