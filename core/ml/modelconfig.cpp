#include "ml/modelconfig.h"

namespace xtas {

QStringList ModelConfig::architectures()
{
    return {QStringLiteral("mstcnpp"), QStringLiteral("mstcn"), QStringLiteral("tcn"), QStringLiteral("asformer"),
            QStringLiteral("bilstm")};
}

ModelConfig ModelConfig::defaults(const QString &arch)
{
    ModelConfig c;
    c.arch = arch;
    if (arch == QLatin1String("mstcn")) {
        c.layersPG = c.layersR = 10;
    } else if (arch == QLatin1String("tcn")) {
        c.stages = 1;
        c.layersPG = c.layersR = 10;
    } else if (arch == QLatin1String("asformer")) {
        // ChinaYi/ASFormer main.py: 3 decoders, 10 layers, 64 maps; nn.Dropout() in every layer.
        c.layersPG = c.layersR = 10;
        c.dropout = 0.5;
        c.channelMasking = 0.3;
    } else if (arch == QLatin1String("bilstm")) {
        // Not in the paper: two layers of 256 per direction (README, Baselines).
        c.stages = 1;
        c.layersPG = c.layersR = 2;
        c.featureMaps = 256;
        c.dropout = 0.5;
    }
    return c;
}

qint64 ModelConfig::parameterCount() const
{
    const qint64 F = featureMaps, D = featureDim, C = classes;
    const auto conv = [](qint64 in, qint64 out, qint64 k) { return in * out * k + out; };
    const qint64 residual = conv(F, F, 3) + conv(F, F, 1); // dilated conv3 + conv1x1
    qint64 n = 0;
    if (arch == QLatin1String("asformer")) {
        // Per layer: the dilated conv3 feed-forward, query/key/value projections to F/2 and back
        // (r1 = r2 = 2), the conv1x1 after; instance norm has no parameters.
        const qint64 attention = conv(F, F, 3) + 3 * conv(F, F / 2, 1) + conv(F / 2, F, 1) + conv(F, F, 1);
        return conv(D, F, 1) + layersPG * attention + conv(F, C, 1) +
               qint64(stages - 1) * (conv(C, F, 1) + layersR * attention + conv(F, C, 1));
    }
    if (arch == QLatin1String("bilstm")) {
        // torch's LSTM: 4 gates, input and hidden weights, two biases, per layer and direction.
        for (int layer = 0; layer < layersPG; ++layer) {
            const qint64 in = layer == 0 ? D : 2 * F;
            n += 2 * (4 * F * (in + F) + 8 * F);
        }
        return n + 2 * F * C + C;
    }
    if (arch == QLatin1String("mstcnpp")) {
        n += conv(D, F, 1) + layersPG * (2 * conv(F, F, 3) + conv(2 * F, F, 1)) + conv(F, C, 1);
    } else {
        n += conv(D, F, 1) + layersPG * residual + conv(F, C, 1);
    }
    n += qint64(stages - 1) * (conv(C, F, 1) + layersR * residual + conv(F, C, 1));
    return n;
}

QString ModelConfig::check() const
{
    if (!architectures().contains(arch))
        return QStringLiteral("unknown architecture \"%1\" (%2)").arg(arch, architectures().join(QStringLiteral(", ")));
    if (stages < 1 || stages > 16)
        return QStringLiteral("stages must be 1-16, got %1").arg(stages);
    if ((arch == QLatin1String("tcn") || arch == QLatin1String("bilstm")) && stages != 1)
        return QStringLiteral("the %1 architecture has 1 stage, got %2").arg(arch).arg(stages);
    if (causal && (arch == QLatin1String("asformer") || arch == QLatin1String("bilstm")))
        return QStringLiteral("the %1 architecture cannot be causal (it reads later frames); use mstcnpp, mstcn or tcn").arg(arch);
    // Sliding-window attention over blocks of 2^i frames: 12 layers already attend over 4096.
    if (arch == QLatin1String("asformer") && (layersPG > 12 || layersR > 12))
        return QStringLiteral("asformer layers must be 1-12, got %1 and %2").arg(layersPG).arg(layersR);
    if (arch == QLatin1String("asformer") && featureMaps < 2)
        return QStringLiteral("asformer needs at least 2 feature maps (r1 = r2 = 2), got %1").arg(featureMaps);
    if (channelMasking < 0 || channelMasking >= 1)
        return QStringLiteral("channel masking must be in [0, 1), got %1").arg(channelMasking);
    if (layersPG < 1 || layersPG > 24 || layersR < 1 || layersR > 24)
        return QStringLiteral("layers must be 1-24, got %1 and %2").arg(layersPG).arg(layersR);
    if (featureMaps < 1 || featureMaps > 4096)
        return QStringLiteral("feature maps must be 1-4096, got %1").arg(featureMaps);
    if (dropoutMasks != QLatin1String("torch") && dropoutMasks != QLatin1String("fast"))
        return QStringLiteral("dropout masks must be torch or fast, got \"%1\"").arg(dropoutMasks);
    if (dropout < 0 || dropout >= 1)
        return QStringLiteral("dropout must be in [0, 1), got %1").arg(dropout);
    // Upper bounds far above any real model, so a damaged model.json cannot ask for 256 GB.
    if (featureDim < 1 || featureDim > 65536 || classes < 2 || classes > 4096)
        return QStringLiteral("need a feature dimension in 1-65536 and 2-4096 classes (got %1, %2)").arg(featureDim).arg(classes);
    return QString();
}

QJsonObject ModelConfig::toJson() const
{
    return {{QStringLiteral("arch"), arch},         {QStringLiteral("stages"), stages},
            {QStringLiteral("layers_pg"), layersPG}, {QStringLiteral("layers_r"), layersR},
            {QStringLiteral("feature_maps"), featureMaps}, {QStringLiteral("dropout"), dropout},
            {QStringLiteral("feature_dim"), featureDim},   {QStringLiteral("classes"), classes},
            {QStringLiteral("causal"), causal}, {QStringLiteral("channel_masking"), channelMasking},
            {QStringLiteral("dropout_masks"), dropoutMasks}};
}

Expected<ModelConfig> ModelConfig::fromJson(const QJsonObject &o, const QString &where)
{
    ModelConfig c;
    c.arch = o.value(QStringLiteral("arch")).toString();
    c.stages = o.value(QStringLiteral("stages")).toInt(-1);
    c.layersPG = o.value(QStringLiteral("layers_pg")).toInt(-1);
    c.layersR = o.value(QStringLiteral("layers_r")).toInt(-1);
    c.featureMaps = o.value(QStringLiteral("feature_maps")).toInt(-1);
    c.dropout = o.value(QStringLiteral("dropout")).toDouble(-1);
    c.featureDim = o.value(QStringLiteral("feature_dim")).toInt(-1);
    c.classes = o.value(QStringLiteral("classes")).toInt(-1);
    // Bundles written before causal models existed have no key: they are offline models.
    const QJsonValue causal = o.value(QStringLiteral("causal"));
    if (!causal.isUndefined() && !causal.isBool())
        return makeError(QStringLiteral("%1: config: \"causal\" must be true or false").arg(where));
    c.causal = causal.toBool(false);
    // Written since ASFormer exists; older bundles mask no channels.
    const QJsonValue masking = o.value(QStringLiteral("channel_masking"));
    if (!masking.isUndefined() && !masking.isDouble())
        return makeError(QStringLiteral("%1: config: \"channel_masking\" must be a number").arg(where));
    c.channelMasking = masking.toDouble(0.0);
    // Written since the fast masks exist; older bundles used torch's.
    const QJsonValue masks = o.value(QStringLiteral("dropout_masks"));
    if (!masks.isUndefined() && !masks.isString())
        return makeError(QStringLiteral("%1: config: \"dropout_masks\" must be \"torch\" or \"fast\"").arg(where));
    c.dropoutMasks = masks.toString(QStringLiteral("torch"));
    if (const QString bad = c.check(); !bad.isEmpty())
        return makeError(QStringLiteral("%1: config: %2").arg(where, bad));
    return c;
}

} // namespace xtas
