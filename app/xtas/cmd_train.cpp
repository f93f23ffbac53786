#include "cliutil.h"
#include "ml/device.h"
#include "commands.h"

#include "common/counted.h"
#include "data/dataset.h"
#include "jobs/trainprogress.h"
#include "ml/trainer.h"

#include <QElapsedTimer>

namespace xtas::cli {

int runTrain(const QStringList &args)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Trains a segmentation model with the paper's recipe (class-weighted cross-entropy with label smoothing 0.1\n"
        "+ 0.15 x truncated MSE, AdamW lr 5e-4 wd 5e-4, 5 warm-up epochs + cosine, 100 epochs) and writes a model\n"
        "bundle (model.pt + model.json) after every epoch. Ctrl-C stops after saving; --resume continues.\n"
        "--domain robot --split train reads the split robot_train."));
    parser.addHelpOption();
    const QList<QCommandLineOption> options{
        {QStringLiteral("data"), QStringLiteral("Dataset folder."), QStringLiteral("DS")},
        {QStringLiteral("domain"), QStringLiteral("hand or robot (prefix of the split names)."), QStringLiteral("D")},
        {QStringLiteral("split"), QStringLiteral("Training split (default train)."), QStringLiteral("S")},
        {QStringLiteral("val"), QStringLiteral("Validation split, evaluated every epoch (or every --validate-every)."), QStringLiteral("S")},
        {QStringLiteral("validate-every"), QStringLiteral("Evaluate --val after every Nth epoch and after the last (1). The weights\n"
                                                         "are the same whatever N: only the validation records thin out."), QStringLiteral("N")},
        {QStringLiteral("init"), QStringLiteral("Fine-tune every parameter from this bundle."), QStringLiteral("BUNDLE")},
        {QStringLiteral("arch"), QStringLiteral("mstcnpp (default), mstcn, tcn, or the baselines asformer and bilstm\n"
                                                "(bilstm: --layers LSTM layers, --maps hidden units per direction)."), QStringLiteral("A")},
        {QStringLiteral("causal"), QStringLiteral("Causal model for online use: dilated convolutions padded on the left only, so frame t\n"
                                                  "depends on frames 0..t (with --init: fine-tune the source's weights causally).")},
        {QStringLiteral("stages"), QStringLiteral("Stages (4; tcn, bilstm: 1; asformer: the encoder + 3 decoders)."), QStringLiteral("N")},
        {QStringLiteral("layers"), QStringLiteral("Layers of every stage (14; mstcn/tcn/asformer: 10; bilstm: 2)."), QStringLiteral("N")},
        {QStringLiteral("layers-pg"), QStringLiteral("Layers of the first stage."), QStringLiteral("N")},
        {QStringLiteral("layers-r"), QStringLiteral("Layers of the refinement stages."), QStringLiteral("N")},
        {QStringLiteral("maps"), QStringLiteral("Feature maps (64; bilstm: 256)."), QStringLiteral("N")},
        {QStringLiteral("dropout"), QStringLiteral("Dropout (0.6; asformer, bilstm: 0.5)."), QStringLiteral("P")},
        {QStringLiteral("dropout-masks"), QStringLiteral("How dropout masks are drawn in training: torch (default) or fast (16-bit draws,\n"
                                                        "several times cheaper on CPU; README, Benchmarks)."), QStringLiteral("KIND")},
        {QStringLiteral("epochs"), QStringLiteral("Epochs (100)."), QStringLiteral("N")},
        {QStringLiteral("lr"), QStringLiteral("Peak learning rate (5e-4)."), QStringLiteral("X")},
        {QStringLiteral("batch"), QStringLiteral("Videos per step, padded with masks (1)."), QStringLiteral("N")},
        {QStringLiteral("seed"), QStringLiteral("Seed (42)."), QStringLiteral("N")},
        {QStringLiteral("threads"), QStringLiteral("Torch threads (all cores)."), QStringLiteral("N")},
        {QStringLiteral("out"), QStringLiteral("Bundle folder to write."), QStringLiteral("BUNDLE")},
        {QStringLiteral("resume"), QStringLiteral("Continue the interrupted run in --out.")},
        {QStringLiteral("progress"), QStringLiteral("Per-epoch lines on stderr: text (default) or json (one JSON object per line,\n"
                                                    "for programs; the fields are in docs/architecture.md)."), QStringLiteral("FORMAT")},
        deviceOption(),
    };
    parser.addOptions(options);
    if (auto code = parseArguments(parser, args, QStringLiteral("train")))
        return *code;
    if (auto code = requireOptions(parser, QStringLiteral("train"), {QStringLiteral("data"), QStringLiteral("out")}))
        return *code;
    if (auto code = applyDevice(parser, QStringLiteral("train")))
        return *code;

    const QString progressFormat = parser.value(QStringLiteral("progress")).isEmpty() ? QStringLiteral("text") : parser.value(QStringLiteral("progress"));
    if (progressFormat != QLatin1String("text") && progressFormat != QLatin1String("json"))
        return usageError(parser, QStringLiteral("train"), QStringLiteral("--progress: expected text or json"));
    const QString arch = parser.value(QStringLiteral("arch")).isEmpty() ? QStringLiteral("mstcnpp") : parser.value(QStringLiteral("arch"));
    if (!ModelConfig::architectures().contains(arch))
        return usageError(parser, QStringLiteral("train"), QStringLiteral("--arch: expected one of %1").arg(ModelConfig::architectures().join(QStringLiteral(", "))));
    TrainOptions train;
    train.config = ModelConfig::defaults(arch);
    int layers = -1, threads = 0, seed = 42;
    if (!intOption(parser, QStringLiteral("stages"), 1, 16, &train.config.stages) ||
        !intOption(parser, QStringLiteral("layers"), 1, 24, &layers) ||
        !intOption(parser, QStringLiteral("maps"), 1, 4096, &train.config.featureMaps) ||
        !doubleOption(parser, QStringLiteral("dropout"), 0, 0.99, &train.config.dropout) ||
        !intOption(parser, QStringLiteral("epochs"), 1, 100000, &train.recipe.epochs) ||
        !doubleOption(parser, QStringLiteral("lr"), 1e-8, 1, &train.recipe.learningRate) ||
        !intOption(parser, QStringLiteral("batch"), 1, 1024, &train.recipe.batchSize) ||
        !intOption(parser, QStringLiteral("seed"), 0, 2147483647, &seed) ||
        !intOption(parser, QStringLiteral("threads"), 1, 1024, &threads) ||
        !intOption(parser, QStringLiteral("validate-every"), 1, 100000, &train.validateEvery))
        return 2;
    if (parser.isSet(QStringLiteral("validate-every")) && parser.value(QStringLiteral("val")).isEmpty())
        return usageError(parser, QStringLiteral("train"), QStringLiteral("--validate-every: needs --val (the split to validate on)"));
    if (layers > 0)
        train.config.layersPG = train.config.layersR = layers;
    if (!intOption(parser, QStringLiteral("layers-pg"), 1, 24, &train.config.layersPG) ||
        !intOption(parser, QStringLiteral("layers-r"), 1, 24, &train.config.layersR))
        return 2;
    train.recipe.seed = std::uint64_t(seed);
    train.recipe.warmupEpochs = std::min(train.recipe.warmupEpochs, train.recipe.epochs);
    train.outDir = parser.value(QStringLiteral("out"));
    train.initBundle = parser.value(QStringLiteral("init"));
    train.resume = parser.isSet(QStringLiteral("resume"));
    if (parser.isSet(QStringLiteral("causal")))
        train.causal = true;
    if (parser.isSet(QStringLiteral("dropout-masks"))) {
        const QString masks = parser.value(QStringLiteral("dropout-masks"));
        if (masks != QLatin1String("torch") && masks != QLatin1String("fast"))
            return usageError(parser, QStringLiteral("train"), QStringLiteral("--dropout-masks: expected torch or fast"));
        train.dropoutMasks = masks;
    }

    auto ds = Dataset::open(parser.value(QStringLiteral("data")));
    if (!ds) {
        err() << "xtas train: " << ds.error() << "\n";
        return 1;
    }
    const QString domain = parser.value(QStringLiteral("domain"));
    if (!domain.isEmpty() && domain != QLatin1String("hand") && domain != QLatin1String("robot"))
        return usageError(parser, QStringLiteral("train"), QStringLiteral("--domain: expected hand or robot"));
    const QString trainSplit = splitName(*ds, domain, parser.value(QStringLiteral("split")).isEmpty() ? QStringLiteral("train") : parser.value(QStringLiteral("split")));
    train.config.featureDim = -1;
    auto trainSet = loadTrainingSet(*ds, trainSplit);
    if (!trainSet) {
        err() << "xtas train: " << trainSet.error() << "\n";
        return 1;
    }
    train.config.featureDim = trainSet->featureDim();
    std::optional<TrainingSet> valSet;
    if (parser.isSet(QStringLiteral("val"))) {
        auto v = loadTrainingSet(*ds, splitName(*ds, domain, parser.value(QStringLiteral("val"))), trainSet->featureDim());
        if (!v) {
            err() << "xtas train: " << v.error() << "\n";
            return 1;
        }
        valSet = std::move(*v);
    }
    train.data = {{QStringLiteral("dataset"), ds->root}, {QStringLiteral("domain"), domain},
                  {QStringLiteral("split"), trainSplit}, {QStringLiteral("streams"), trainSet->names.size()},
                  {QStringLiteral("frames"), double(trainSet->frames())}};
    if (valSet)
        train.data.insert(QStringLiteral("val_split"), splitName(*ds, domain, parser.value(QStringLiteral("val"))));

    const int usedThreads = setTorchThreads(threads);
    installInterruptHandler();
    err() << QStringLiteral("xtas train: %1 on %2 (%3, %4 frames), %5, seed %6, %7 on %9 -> %8\n")
                 .arg((train.initBundle.isEmpty() ? arch : QStringLiteral("fine-tuning %1").arg(train.initBundle)) +
                          (train.causal ? QStringLiteral(" (causal)") : QString()), trainSplit)
                 .arg(counted(trainSet->names.size(), QStringLiteral("stream"))).arg(trainSet->frames())
                 .arg(counted(train.recipe.epochs, QStringLiteral("epoch"))).arg(seed).arg(counted(usedThreads, QStringLiteral("thread")))
                 .arg(train.outDir).arg(computeDevice());
    err().flush();
    QElapsedTimer timer;
    timer.start();
    int firstEpoch = -1;
    const auto progress = [&](const TrainProgress &p) {
        if (!p.record)
            return;
        if (firstEpoch < 0)
            firstEpoch = p.epoch - 1;
        const double perEpoch = timer.elapsed() / 1000.0 / double(p.epoch - firstEpoch);
        TrainEpochLine e;
        e.epoch = p.epoch;
        e.epochs = p.epochs;
        e.loss = p.record->trainLoss;
        e.trainAccuracy = p.record->trainAccuracy;
        e.learningRate = p.record->learningRate;
        e.seconds = p.record->seconds;
        e.etaSeconds = perEpoch * (p.epochs - p.epoch);
        if (p.record->validation) {
            const QJsonObject &v = *p.record->validation;
            e.valLoss = v.value(QStringLiteral("loss")).toDouble();
            e.valAccuracy = v.value(QStringLiteral("acc")).toDouble();
            e.valEdit = v.value(QStringLiteral("edit")).toDouble();
            e.valF1 = v.value(QStringLiteral("f1_50")).toDouble();
        }
        const QString line = progressFormat == QLatin1String("json") ? QString::fromUtf8(trainProgressJson(e)) : trainProgressText(e);
        err() << line << "\n";
        err().flush();
    };
    auto bundle = trainModel(*trainSet, valSet ? &*valSet : nullptr, ds->vocabulary, train, progress, &interruptFlag());
    if (!bundle) {
        err() << "xtas train: " << bundle.error() << "\n";
        err().flush();
        return interruptFlag().load() ? 130 : 1;
    }
    out() << QStringLiteral("%1: %2 parameters, final train loss %3\n")
                 .arg(bundle->folder).arg(bundle->parameters).arg(bundle->history.back().trainLoss, 0, 'f', 4);
    out().flush();
    return 0;
}

} // namespace xtas::cli
