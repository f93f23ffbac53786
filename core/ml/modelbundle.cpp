#include "ml/modelbundle.h"

#include "common/atomicfile.h"
#include "common/jsonnumber.h"
#include "common/textio.h"
#include "uncertainty/conformal.h"

#include <QDir>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonParseError>
#include <QRegularExpression>

#include <cmath>

namespace xtas {

namespace {

// The calibration as `xtas calibrate` writes it: a temperature that is a positive number, and
// conformal thresholds that are scores a set can be made from. Anything else is refused here,
// naming the field, rather than read as 0 or 1 (empty sets, every class in every set).
Expected<void> checkCalibration(const QJsonObject &c, int classes, const QString &where)
{
    if (c.contains(QStringLiteral("temperature"))) {
        const QJsonValue t = c.value(QStringLiteral("temperature"));
        if (!t.isDouble() || !std::isfinite(t.toDouble()) || t.toDouble() < 0.01 || t.toDouble() > 100)
            return makeError(QStringLiteral("%1: calibration.temperature must be a number in [0.01, 100], got %2")
                                 .arg(where, excerpt(QString::fromUtf8(QJsonDocument(QJsonArray{t}).toJson(QJsonDocument::Compact)).mid(1).chopped(1))));
    }
    if (!c.contains(QStringLiteral("conformal")))
        return {};
    const QJsonValue v = c.value(QStringLiteral("conformal"));
    if (!v.isObject())
        return makeError(QStringLiteral("%1: calibration.conformal must be an object").arg(where));
    auto t = ConformalThresholds::fromJson(v.toObject(), classes, where + QStringLiteral(": calibration.conformal"));
    if (!t)
        return Error{t.error()};
    // No threshold above the largest score a class can get (LAC 1; RAPS adds its rank penalty).
    const double high = maxScore(classes, t->score) + 1e-9;
    const auto bad = [&](double q) { return !std::isfinite(q) || q < 0 || q > high; };
    if (bad(t->qGlobal))
        return makeError(QStringLiteral("%1: calibration.conformal.global.q must be in [0, %2], got %3").arg(where).arg(high).arg(t->qGlobal));
    for (int k = 0; k < classes; ++k)
        if (bad(t->qClass[std::size_t(k)]))
            return makeError(QStringLiteral("%1: calibration.conformal.classwise.q[%2] must be in [0, %3], got %4")
                                 .arg(where).arg(k).arg(high).arg(t->qClass[std::size_t(k)]));
    return {};
}

} // namespace

bool sameInit(const QString &a, const QString &b)
{
    if (a.isEmpty() || b.isEmpty())
        return a.isEmpty() == b.isEmpty();
    return QFileInfo(a).absoluteFilePath() == QFileInfo(b).absoluteFilePath();
}

QString ModelBundle::modelPath() const { return QDir(folder).filePath(QStringLiteral("model.pt")); }
QString ModelBundle::jsonPath() const { return QDir(folder).filePath(QStringLiteral("model.json")); }
QString ModelBundle::optimizerPath() const { return QDir(folder).filePath(QStringLiteral("optimizer.pt")); }

QJsonObject ModelBundle::toJson() const
{
    QJsonArray epochs;
    for (const EpochRecord &e : history) {
        QJsonObject o{{QStringLiteral("epoch"), e.epoch},
                      {QStringLiteral("train_loss"), e.trainLoss},
                      {QStringLiteral("lr"), e.learningRate},
                      {QStringLiteral("seconds"), e.seconds}};
        if (e.trainAccuracy >= 0)
            o.insert(QStringLiteral("train_acc"), e.trainAccuracy);
        if (e.validation)
            o.insert(QStringLiteral("val"), *e.validation);
        if (!e.timing.isEmpty())
            o.insert(QStringLiteral("timing"), e.timing);
        epochs.append(o);
    }
    QJsonObject root{{QStringLiteral("schema"), QStringLiteral("xtas-model")},
                     {QStringLiteral("schema_version"), kBundleSchemaVersion},
                     {QStringLiteral("arch"), config.arch},
                     {QStringLiteral("config"), config.toJson()},
                     {QStringLiteral("vocabulary"), QJsonArray::fromStringList(vocabulary)},
                     {QStringLiteral("feature_dim"), config.featureDim},
                     {QStringLiteral("parameters"), double(parameters)},
                     {QStringLiteral("recipe"), recipe.toJson()},
                     {QStringLiteral("seed"), QString::number(recipe.seed)},
                     {QStringLiteral("init"), init.isEmpty() ? QJsonValue() : QJsonValue(init)},
                     {QStringLiteral("state"), state},
                     {QStringLiteral("data"), data},
                     {QStringLiteral("history"), epochs}};
    if (!initSha256.isEmpty())
        root.insert(QStringLiteral("init_sha256"), initSha256);
    if (!calibration.isEmpty())
        root.insert(QStringLiteral("calibration"), calibration);
    if (!files.isEmpty())
        root.insert(QStringLiteral("files"), files);
    return root;
}

Expected<ModelBundle> ModelBundle::fromJson(const QJsonObject &o, const QString &folder)
{
    ModelBundle b;
    b.folder = folder;
    const QString where = b.jsonPath();
    if (o.value(QStringLiteral("schema")).toString() != QLatin1String("xtas-model"))
        return makeError(QStringLiteral("%1: not a model bundle (schema \"xtas-model\" expected)").arg(where));
    if (o.value(QStringLiteral("schema_version")).toInt() > kBundleSchemaVersion)
        return makeError(QStringLiteral("%1: schema_version %2 is newer than this program reads").arg(where).arg(o.value(QStringLiteral("schema_version")).toInt()));
    auto config = ModelConfig::fromJson(o.value(QStringLiteral("config")).toObject(), where);
    if (!config)
        return Error{config.error()};
    b.config = *config;
    for (const QJsonValue &v : o.value(QStringLiteral("vocabulary")).toArray())
        b.vocabulary.append(v.toString());
    if (b.vocabulary.size() != b.config.classes)
        return makeError(QStringLiteral("%1: the vocabulary has %2 names but the model %3 classes")
                             .arg(where).arg(b.vocabulary.size()).arg(b.config.classes));
    if (o.contains(QStringLiteral("parameters")) && !jsonCount(o.value(QStringLiteral("parameters")), &b.parameters))
        return makeError(QStringLiteral("%1: parameters is not a count").arg(where));
    const QJsonObject r = o.value(QStringLiteral("recipe")).toObject();
    b.recipe.epochs = r.value(QStringLiteral("epochs")).toInt(b.recipe.epochs);
    b.recipe.learningRate = r.value(QStringLiteral("lr")).toDouble(b.recipe.learningRate);
    b.recipe.weightDecay = r.value(QStringLiteral("weight_decay")).toDouble(b.recipe.weightDecay);
    b.recipe.warmupEpochs = r.value(QStringLiteral("warmup_epochs")).toInt(b.recipe.warmupEpochs);
    b.recipe.labelSmoothing = r.value(QStringLiteral("label_smoothing")).toDouble(b.recipe.labelSmoothing);
    b.recipe.smoothingWeight = r.value(QStringLiteral("smoothing_weight")).toDouble(b.recipe.smoothingWeight);
    b.recipe.tau = r.value(QStringLiteral("tau")).toDouble(b.recipe.tau);
    b.recipe.batchSize = r.value(QStringLiteral("batch_size")).toInt(b.recipe.batchSize);
    b.recipe.seed = o.value(QStringLiteral("seed")).toString().toULongLong();
    b.init = o.value(QStringLiteral("init")).toString();
    b.initSha256 = o.value(QStringLiteral("init_sha256")).toString();
    b.state = o.value(QStringLiteral("state")).toString(QStringLiteral("complete"));
    b.data = o.value(QStringLiteral("data")).toObject();
    if (const QJsonValue top = o.value(QStringLiteral("feature_dim")); !top.isUndefined() && top.toInt(-1) != b.config.featureDim)
        return makeError(QStringLiteral("%1: feature_dim %2 differs from config.feature_dim %3").arg(where, top.toVariant().toString()).arg(b.config.featureDim));
    b.calibration = o.value(QStringLiteral("calibration")).toObject();
    if (auto ok = checkCalibration(b.calibration, b.config.classes, where); !ok)
        return Error{ok.error()};
    static const QRegularExpression hex(QStringLiteral("^[0-9a-f]{64}$"));
    if (o.contains(QStringLiteral("init_sha256")) && !hex.match(b.initSha256).hasMatch())
        return makeError(QStringLiteral("%1: init_sha256 must be a SHA-256 in hex").arg(where));
    b.files = o.value(QStringLiteral("files")).toObject();
    for (auto it = b.files.constBegin(); it != b.files.constEnd(); ++it)
        if (!hex.match(it.value().toString()).hasMatch())
            return makeError(QStringLiteral("%1: files.%2 must be a SHA-256 in hex").arg(where, it.key()));
    for (const QJsonValue &v : o.value(QStringLiteral("history")).toArray()) {
        const QJsonObject e = v.toObject();
        EpochRecord rec;
        rec.epoch = e.value(QStringLiteral("epoch")).toInt();
        rec.trainLoss = e.value(QStringLiteral("train_loss")).toDouble();
        rec.learningRate = e.value(QStringLiteral("lr")).toDouble();
        rec.seconds = e.value(QStringLiteral("seconds")).toDouble();
        rec.trainAccuracy = e.value(QStringLiteral("train_acc")).toDouble(-1);
        if (e.contains(QStringLiteral("val")))
            rec.validation = e.value(QStringLiteral("val")).toObject();
        rec.timing = e.value(QStringLiteral("timing")).toObject();
        b.history.push_back(rec);
    }
    return b;
}

Expected<ModelBundle> ModelBundle::read(const QString &folder)
{
    const QString json = QDir(folder).filePath(QStringLiteral("model.json"));
    if (!QFileInfo(folder).isDir())
        return makeError(QStringLiteral("%1: model bundle folder not found").arg(folder));
    auto bytes = readWholeFile(json);
    if (!bytes)
        return Error{bytes.error()};
    QJsonParseError parseError;
    const QJsonDocument doc = QJsonDocument::fromJson(*bytes, &parseError);
    if (parseError.error != QJsonParseError::NoError)
        return makeError(QStringLiteral("%1: invalid JSON at byte %2: %3").arg(json).arg(parseError.offset).arg(parseError.errorString()));
    auto bundle = fromJson(doc.object(), QFileInfo(folder).absoluteFilePath());
    if (!bundle)
        return bundle;
    if (!QFileInfo::exists(bundle->modelPath()))
        return makeError(QStringLiteral("%1: the weights are missing").arg(bundle->modelPath()));
    return bundle;
}

Expected<void> ModelBundle::writeJson() const
{
    return writeFileAtomically(jsonPath(), QJsonDocument(toJson()).toJson(QJsonDocument::Indented));
}

} // namespace xtas
