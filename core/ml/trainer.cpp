#include "ml/segmentationloss.h"
#include "ml/segmentationnet.h"
#include "ml/torchutil.h"

#include "ml/trainer.h"

#include "common/random.h"

#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QLockFile>

#include <cmath>
#include <thread>

namespace xtas {

int setTorchThreads(int n)
{
    const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
    torch::set_num_threads(n > 0 ? n : cores);
    return torch::get_num_threads();
}

namespace {

// Inverse class frequency over the training frames, normalised to mean 1 over the classes that
// occur; classes absent from training get 1.
torch::Tensor classWeights(const TrainingSet &train, int classes)
{
    std::vector<double> count(std::size_t(classes), 0.0);
    for (const FrameLabels &l : train.labels)
        for (int y : l)
            if (y >= 0 && y < classes)
                count[std::size_t(y)] += 1;
    std::vector<float> w(std::size_t(classes), 1.0f);
    double sum = 0;
    int present = 0;
    for (int c = 0; c < classes; ++c)
        if (count[std::size_t(c)] > 0) {
            sum += 1.0 / count[std::size_t(c)];
            ++present;
        }
    for (int c = 0; c < classes; ++c)
        if (count[std::size_t(c)] > 0)
            w[std::size_t(c)] = float((1.0 / count[std::size_t(c)]) / (sum / present));
    return torch::tensor(w);
}

struct Batch {
    torch::Tensor features; // (B, D, T)
    torch::Tensor targets;  // (B, T), -100 padded
    torch::Tensor mask;     // (B, 1, T)
};

Batch makeBatch(const TrainingSet &set, const std::vector<int> &indices)
{
    std::int64_t T = 0;
    for (int i : indices)
        T = std::max<std::int64_t>(T, set.features[std::size_t(i)].cols());
    const std::int64_t B = std::int64_t(indices.size()), D = set.featureDim();
    Batch b{torch::zeros({B, D, T}), torch::full({B, T}, -100, torch::kLong), torch::zeros({B, 1, T})};
    for (std::int64_t k = 0; k < B; ++k) {
        const FloatMatrix &f = set.features[std::size_t(indices[std::size_t(k)])];
        const FrameLabels &y = set.labels[std::size_t(indices[std::size_t(k)])];
        const std::int64_t t = f.cols();
        b.features[k].slice(1, 0, t).copy_(ml::toTensor(f).squeeze(0));
        std::vector<std::int64_t> y64(y.begin(), y.end());
        b.targets[k].slice(0, 0, t).copy_(torch::tensor(y64, torch::kLong));
        b.mask[k].slice(1, 0, t).fill_(1.0f);
    }
    // Assembled on the CPU (the same bytes whatever the device), then moved in one copy each.
    const torch::Device device = ml::device();
    if (device != torch::Device(torch::kCPU))
        b = Batch{b.features.to(device), b.targets.to(device), b.mask.to(device)};
    return b;
}

QJsonObject evaluate(ml::SegmentationNet &net, const TrainingSet &set, const Vocabulary &vocab, const torch::Tensor &weights,
                     const ml::LossOptions &lossOptions)
{
    torch::NoGradGuard noGrad;
    net->eval();
    MetricAccumulator metrics(vocab.backgroundMask());
    double loss = 0;
    for (int i = 0; i < int(set.names.size()); ++i) {
        const Batch b = makeBatch(set, {i});
        const std::vector<torch::Tensor> out = net->forward(b.features, b.mask);
        loss += ml::segmentationLoss(out, b.targets, b.mask, weights, lossOptions).item<double>();
        const torch::Tensor pred = out.back().argmax(1).squeeze(0).to(torch::kCPU).contiguous();
        FrameLabels labels(pred.data_ptr<std::int64_t>(), pred.data_ptr<std::int64_t>() + pred.numel());
        (void)metrics.add(labels, set.labels[std::size_t(i)]);
    }
    net->train();
    const SegmentationScores s = metrics.scores();
    return {{QStringLiteral("loss"), loss / std::max<qsizetype>(1, set.names.size())},
            {QStringLiteral("acc"), s.accuracy},
            {QStringLiteral("edit"), s.edit},
            {QStringLiteral("f1_10"), s.f1[0]},
            {QStringLiteral("f1_25"), s.f1[1]},
            {QStringLiteral("f1_50"), s.f1[2]}};
}

Expected<void> checkData(const TrainingSet &set, const ModelConfig &config, const QString &what)
{
    if (set.empty())
        return makeError(QStringLiteral("the %1 set is empty").arg(what));
    if (set.featureDim() != config.featureDim)
        return makeError(QStringLiteral("%1: the %2 features have dimension %3, the model expects %4")
                             .arg(set.names.front(), what).arg(set.featureDim()).arg(config.featureDim));
    for (int i = 0; i < int(set.names.size()); ++i)
        for (int y : set.labels[std::size_t(i)])
            if (y < 0 || y >= config.classes)
                return makeError(QStringLiteral("%1: a label outside the model's %2 classes").arg(set.names[i]).arg(config.classes));
    return {};
}

void setLearningRate(torch::optim::AdamW &optimizer, double lr)
{
    for (auto &group : optimizer.param_groups())
        static_cast<torch::optim::AdamWOptions &>(group.options()).lr(lr);
}

} // namespace

Expected<ModelBundle> trainModel(const TrainingSet &train, const TrainingSet *validation, const Vocabulary &vocabulary,
                                 const TrainOptions &options, const std::function<void(const TrainProgress &)> &progress,
                                 const std::atomic<bool> *cancel)
{
    ml::keepFreedMemory();
    ModelBundle bundle;
    bundle.folder = QFileInfo(options.outDir).absoluteFilePath();
    // One writer per bundle folder: two runs into it would interleave their epochs' files. The lock
    // goes with the process (a killed run's lock is stale and taken over).
    if (!QDir().mkpath(bundle.folder))
        return makeError(QStringLiteral("%1: cannot create the bundle folder").arg(bundle.folder));
    QLockFile lock(QDir(bundle.folder).filePath(QStringLiteral(".xtas-train.lock")));
    lock.setStaleLockTime(0);
    if (!lock.tryLock(0)) {
        qint64 pid = 0;
        QString host, app;
        lock.getLockInfo(&pid, &host, &app);
        return makeError(QStringLiteral("%1: another training (process %2 on %3) is writing this bundle; wait for it, or choose another --out")
                             .arg(bundle.folder).arg(pid).arg(host));
    }
    bundle.recipe = options.recipe;
    bundle.data = options.data;
    bundle.vocabulary = vocabulary.names();
    bundle.config = options.config;

    std::optional<ModelBundle> source;
    if (!options.initBundle.isEmpty()) {
        auto init = ModelBundle::read(options.initBundle);
        if (!init)
            return Error{init.error()};
        if (init->vocabulary != vocabulary.names())
            return makeError(QStringLiteral("%1: the bundle's vocabulary differs from the dataset's (%2 vs %3 classes, or another order)")
                                 .arg(init->jsonPath()).arg(init->vocabulary.size()).arg(vocabulary.size()));
        bundle.config = init->config;
        bundle.init = init->folder;
        bundle.initSha256 = init->sha256(QStringLiteral("model.pt"));
        source = *init;
    }
    if (options.causal)
        bundle.config.causal = *options.causal;
    if (options.dropoutMasks)
        bundle.config.dropoutMasks = *options.dropoutMasks;
    if (const QString bad = bundle.config.check(); !bad.isEmpty())
        return makeError(QStringLiteral("%1: %2").arg(bundle.folder, bad));
    bundle.config.classes = vocabulary.size();
    // The OnlineTAS post-processing of causal predictions scales with the longest training video.
    int longest = 0;
    for (const FloatMatrix &f : train.features)
        longest = std::max(longest, f.cols());
    bundle.data.insert(QStringLiteral("longest_stream_frames"), longest);
    if (const QString bad = bundle.config.check(); !bad.isEmpty())
        return makeError(QStringLiteral("model configuration: %1").arg(bad));
    if (auto ok = checkData(train, bundle.config, QStringLiteral("training")); !ok)
        return Error{ok.error()};
    if (validation)
        if (auto ok = checkData(*validation, bundle.config, QStringLiteral("validation")); !ok)
            return Error{ok.error()};

    // Initialise: the seed fixes the weights; a source bundle replaces them.
    torch::manual_seed(deriveSeed(options.recipe.seed, 0));
    ml::SegmentationNet net(bundle.config);
    if (source)
        if (auto ok = ml::loadWeights(*net, source->modelPath(), source->sha256(QStringLiteral("model.pt"))); !ok)
            return Error{ok.error()};
    bundle.parameters = ml::trainableParameters(*net);
    net->to(ml::device()); // before the optimizer holds the parameters
    torch::optim::AdamW optimizer(net->parameters(),
                                  torch::optim::AdamWOptions(options.recipe.learningRate).weight_decay(options.recipe.weightDecay));

    int startEpoch = 0;
    if (options.resume) {
        auto previous = ModelBundle::read(bundle.folder);
        if (!previous)
            return makeError(QStringLiteral("cannot resume: %1").arg(previous.error()));
        if (previous->state == QLatin1String("complete"))
            return makeError(QStringLiteral("%1: the training already completed; nothing to resume").arg(previous->jsonPath()));
        if (previous->config.toJson() != bundle.config.toJson() || previous->recipe.seed != options.recipe.seed ||
            previous->recipe.epochs != options.recipe.epochs)
            return makeError(QStringLiteral("%1: the interrupted run used another configuration, seed or epoch count").arg(previous->jsonPath()));
        if (!sameInit(previous->init, bundle.init))
            return makeError(QStringLiteral("%1: the interrupted run started from %2, not from %3")
                                 .arg(previous->jsonPath(), previous->init.isEmpty() ? QStringLiteral("random weights") : previous->init,
                                      bundle.init.isEmpty() ? QStringLiteral("random weights") : bundle.init));
        // The checksums in model.json tell whether the weights and the optimizer state on disk are
        // the epoch it describes (a kill between writing them leaves them apart).
        if (auto ok = ml::loadWeights(*net, previous->modelPath(), previous->sha256(QStringLiteral("model.pt"))); !ok)
            return makeError(QStringLiteral("cannot resume: %1; start again into another --out").arg(ok.error()));
        if (auto ok = ml::loadOptimizer(optimizer, previous->optimizerPath(), previous->sha256(QStringLiteral("optimizer.pt"))); !ok)
            return makeError(QStringLiteral("cannot resume: %1; start again into another --out").arg(ok.error()));
        bundle.files = previous->files;
        bundle.history = previous->history;
        bundle.initSha256 = previous->initSha256; // what its first epoch started from
        startEpoch = int(previous->history.size());
    } else if (QFileInfo::exists(bundle.jsonPath())) {
        return makeError(QStringLiteral("%1: a model bundle is already there; choose another --out, or --resume an interrupted run")
                             .arg(bundle.folder));
    }

    const torch::Tensor weights = classWeights(train, bundle.config.classes).to(ml::device());
    const ml::LossOptions lossOptions{options.recipe.labelSmoothing, options.recipe.smoothingWeight, options.recipe.tau};
    const int videos = int(train.names.size());
    const int batchSize = std::max(1, options.recipe.batchSize);
    const int steps = (videos + batchSize - 1) / batchSize;
    net->train();
    for (int epoch = startEpoch; epoch < options.recipe.epochs; ++epoch) {
        QElapsedTimer timer;
        timer.start();
        // Per-epoch seeds make a resumed run identical to an uninterrupted one.
        torch::manual_seed(deriveSeed(options.recipe.seed, 1000 + std::uint64_t(epoch)));
        Rng shuffle(deriveSeed(options.recipe.seed, 2000 + std::uint64_t(epoch)));
        const std::vector<int> order = shuffledIndices(videos, shuffle);
        const double lr = options.recipe.learningRateAt(epoch);
        setLearningRate(optimizer, lr);
        double lossSum = 0;
        qint64 correct = 0, frames = 0;
        // Where the time goes (CPU kernels are synchronous, so a phase's clock is its cost).
        double tData = 0, tForward = 0, tBackward = 0, tOptimizer = 0, tMetrics = 0;
        QElapsedTimer phase;
        const auto lap = [&phase](double &sum) { sum += phase.nsecsElapsed() / 1e9; phase.restart(); };
        for (int step = 0; step < steps; ++step) {
            if (cancel && cancel->load()) {
                // Before the first epoch has finished there are no weights: a model.json alone
                // would be a bundle that neither loads nor resumes.
                if (bundle.history.empty())
                    return makeError(QStringLiteral("interrupted during epoch %1, before any epoch had finished: nothing was saved").arg(epoch + 1));
                bundle.state = QStringLiteral("interrupted");
                if (auto ok = bundle.writeJson(); !ok)
                    return Error{ok.error()};
                return makeError(QStringLiteral("interrupted during epoch %1; %2 holds epoch %3 (resume with --resume)")
                                     .arg(epoch + 1).arg(bundle.folder).arg(epoch));
            }
            const std::vector<int> indices(order.begin() + step * batchSize,
                                           order.begin() + std::min(videos, (step + 1) * batchSize));
            phase.start();
            const Batch b = makeBatch(train, indices);
            lap(tData);
            optimizer.zero_grad();
            lap(tOptimizer);
            const std::vector<torch::Tensor> out = net->forward(b.features, b.mask);
            const torch::Tensor loss = ml::segmentationLoss(out, b.targets, b.mask, weights, lossOptions);
            const double value = loss.item<double>();
            lap(tForward);
            if (!std::isfinite(value)) {
                // One such step turns every weight into NaN: stop before it, keep what was saved.
                QStringList names;
                for (int i : indices)
                    names << train.names[std::size_t(i)];
                return makeError(QStringLiteral("epoch %1, step %2 (%3): the loss is not finite (%4), training stopped; %5. Features with huge "
                                                "values, or a learning rate too high, do this")
                                     .arg(epoch + 1).arg(step + 1).arg(names.join(QStringLiteral(", "))).arg(value)
                                     .arg(bundle.history.empty() ? QStringLiteral("no epoch had finished, nothing was saved")
                                                                 : QStringLiteral("%1 holds epoch %2, the last good one").arg(bundle.folder).arg(bundle.history.size())));
            }
            loss.backward();
            lap(tBackward);
            optimizer.step();
            lap(tOptimizer);
            lossSum += value * double(indices.size());
            {
                torch::NoGradGuard noGrad;
                const torch::Tensor valid = b.targets.ne(-100);
                correct += (out.back().argmax(1).eq(b.targets) & valid).sum().item<std::int64_t>();
                frames += valid.sum().item<std::int64_t>();
            }
            lap(tMetrics);
            if (progress)
                progress({epoch, options.recipe.epochs, step + 1, steps, nullptr});
        }
        EpochRecord record;
        record.epoch = epoch + 1;
        record.trainLoss = lossSum / videos;
        record.learningRate = lr;
        record.trainAccuracy = 100.0 * double(correct) / double(std::max<qint64>(1, frames));
        phase.start();
        const bool last = epoch + 1 == options.recipe.epochs;
        if (validation && (last || (epoch + 1) % std::max(1, options.validateEvery) == 0))
            record.validation = evaluate(net, *validation, vocabulary, weights, lossOptions);
        record.timing = QJsonObject{{QStringLiteral("data"), tData},       {QStringLiteral("forward"), tForward},
                                    {QStringLiteral("backward"), tBackward}, {QStringLiteral("optimizer"), tOptimizer},
                                    {QStringLiteral("metrics"), tMetrics},   {QStringLiteral("validation"), phase.nsecsElapsed() / 1e9}};
        record.seconds = timer.elapsed() / 1000.0;
        bundle.history.push_back(record);
        bundle.state = last ? QStringLiteral("complete") : QStringLiteral("training");
        // Weights, then optimizer, then model.json: model.json only ever describes files on disk.
        phase.start();
        auto weightsHash = ml::saveModule(*net, bundle.modelPath());
        if (!weightsHash)
            return Error{weightsHash.error()};
        bundle.files.insert(QStringLiteral("model.pt"), *weightsHash);
        bundle.files.remove(QStringLiteral("optimizer.pt"));
        if (!last) {
            auto optimizerHash = ml::saveOptimizer(optimizer, bundle.optimizerPath());
            if (!optimizerHash)
                return Error{optimizerHash.error()};
            bundle.files.insert(QStringLiteral("optimizer.pt"), *optimizerHash);
        }
        bundle.history.back().timing.insert(QStringLiteral("checkpoint"), phase.nsecsElapsed() / 1e9);
        if (auto ok = bundle.writeJson(); !ok)
            return Error{ok.error()};
        if (last)
            QFile::remove(bundle.optimizerPath());
        if (progress)
            progress({epoch + 1, options.recipe.epochs, steps, steps, &bundle.history.back()});
    }
    return bundle;
}

} // namespace xtas
