#pragma once
// ModelConfig: the architecture of a segmentation model as plain values (no torch), so bundles,
// the CLI and the GUI can describe and validate models without the torch headers.
//   mstcnpp: MS-TCN++ (dual-dilated prediction-generation stage + refinement stages)
//   mstcn:   MS-TCN (v1): every stage a single-stage TCN of dilated residual layers
//   tcn:     one single-stage TCN
//   asformer: ASFormer as released (an encoder and stages-1 decoders of sliding-window attention
//            layers; docs/method.md, Baselines). layersPG: encoder layers, layersR: layers of each
//            decoder, dropout: the layers' dropout, channelMasking: the input channels dropped.
//   bilstm:  a bidirectional LSTM with a linear classifier per frame. layersPG: LSTM layers,
//            featureMaps: hidden units per direction, dropout: between layers and before the
//            classifier.
// `causal` pads every dilated convolution on the left only, so the output at frame t depends on
// frames 0..t and nothing later (online use: docs/intention.md); the 1x1 layers are unchanged and
// the parameter count is the same.

#include "common/expected.h"

#include <QJsonObject>
#include <QString>
#include <QStringList>

namespace xtas {

struct ModelConfig {
    QString arch = QStringLiteral("mstcnpp");
    int stages = 4;        // prediction generation + refinement stages
    int layersPG = 14;     // layers of the first stage
    int layersR = 14;      // layers of every refinement stage
    int featureMaps = 64;
    double dropout = 0.6;
    double channelMasking = 0.0; // asformer: whole input feature channels dropped in training
    int featureDim = 192;
    int classes = 22;
    bool causal = false;
    // How training draws the TCN layers' dropout masks: "torch" (torch's bernoulli_, a serial
    // generator: about 30% of an MS-TCN++ epoch on CPU) or "fast" (16-bit uniform draws taken four
    // at a time from 64-bit ones, the rate rounded to 1/65536). Inference is the same either way.
    QString dropoutMasks = QStringLiteral("torch");

    static QStringList architectures();
    // The paper's configuration of an architecture (mstcn: 4 stages of 10 layers; tcn: 1 stage;
    // asformer: the release's; bilstm: 2 layers of 256 per direction).
    static ModelConfig defaults(const QString &arch);

    // Trainable parameters, computed from the shapes (equals the torch model's count).
    qint64 parameterCount() const;
    // Empty when valid, else what is wrong.
    QString check() const;

    QJsonObject toJson() const;
    static Expected<ModelConfig> fromJson(const QJsonObject &o, const QString &where);
};

} // namespace xtas
