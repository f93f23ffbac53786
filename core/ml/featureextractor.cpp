#include "ml/featureextractor.h"

#include "common/atomicfile.h"
#include "data/datasetmanifest.h"
#include "media/videoprobe.h"
#include "ml/torchutil.h"
#include "ml/x3dops.h"

#include <torch/script.h>

#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QLockFile>
#include <QJsonDocument>

#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <thread>

namespace xtas {

namespace {

QString firstLine(const char *what) { return QString::fromUtf8(what).section(QLatin1Char('\n'), 0, 0).trimmed(); }

QString shapeText(at::IntArrayRef sizes)
{
    QStringList parts;
    for (const std::int64_t s : sizes)
        parts.append(QString::number(s));
    return QStringLiteral("(%1)").arg(parts.join(QStringLiteral(", ")));
}

// Reads "key" of `o` as an integer in [min, max] into *out when present.
Expected<void> intField(const QJsonObject &o, const QString &key, const QString &where, const QString &file, int min, int max, int *out)
{
    if (!o.contains(key))
        return {};
    const QJsonValue v = o.value(key);
    const double d = v.toDouble(-1);
    if (!v.isDouble() || d != std::floor(d) || d < min || d > max)
        return makeError(QStringLiteral("%1: %2.%3: expected an integer from %4 to %5").arg(file, where, key).arg(min).arg(max));
    *out = int(d);
    return {};
}

// "mean"/"std": a number or an array of three positive (std) / finite (mean) numbers.
Expected<void> tripleField(const QJsonObject &o, const QString &key, const QString &where, const QString &file, bool positive,
                           std::array<float, 3> *out)
{
    if (!o.contains(key))
        return {};
    const QJsonValue v = o.value(key);
    std::array<double, 3> values{};
    bool ok = true;
    if (v.isDouble()) {
        values.fill(v.toDouble());
    } else if (v.isArray() && v.toArray().size() == 3) {
        for (int c = 0; c < 3; ++c) {
            ok = ok && v.toArray().at(c).isDouble();
            values[std::size_t(c)] = v.toArray().at(c).toDouble();
        }
    } else {
        ok = false;
    }
    for (double x : values)
        ok = ok && std::isfinite(x) && (!positive || x > 0);
    if (!ok)
        return makeError(QStringLiteral("%1: %2.%3: expected a number or an array of 3 numbers (R, G, B)%4")
                             .arg(file, where, key, positive ? QStringLiteral(", all positive") : QString()));
    for (int c = 0; c < 3; ++c)
        (*out)[std::size_t(c)] = float(values[std::size_t(c)]);
    return {};
}

} // namespace

Expected<BackboneInfo> readBackboneInfo(const QString &backbonePath)
{
    BackboneInfo info;
    info.path = backbonePath;
    const QFileInfo fi(backbonePath);
    const QString jsonPath = fi.dir().filePath(fi.completeBaseName() + QStringLiteral(".json"));
    if (!QFileInfo::exists(jsonPath))
        return info;
    info.jsonPath = jsonPath;
    QFile f(jsonPath);
    if (!f.open(QIODevice::ReadOnly))
        return makeError(QStringLiteral("%1: cannot read: %2").arg(jsonPath, f.errorString()));
    QJsonParseError pe;
    const QJsonDocument doc = QJsonDocument::fromJson(f.readAll(), &pe);
    if (pe.error != QJsonParseError::NoError)
        return makeError(QStringLiteral("%1: offset %2: %3").arg(jsonPath).arg(pe.offset).arg(pe.errorString()));
    if (!doc.isObject())
        return makeError(QStringLiteral("%1: expected a JSON object").arg(jsonPath));
    const QJsonObject o = doc.object();
    info.json = o;
    if (o.contains(QStringLiteral("model")))
        info.model = o.value(QStringLiteral("model")).toString(info.model);
    const QString root = QStringLiteral("$");
    if (auto ok = intField(o, QStringLiteral("clip_length"), root, jsonPath, 1, 1024, &info.clipLength); !ok)
        return Error{ok.error()};
    if (auto ok = intField(o, QStringLiteral("output_dim"), root, jsonPath, 1, 1 << 20, &info.outputDim); !ok)
        return Error{ok.error()};
    if (o.contains(QStringLiteral("preprocessing"))) {
        if (!o.value(QStringLiteral("preprocessing")).isObject())
            return makeError(QStringLiteral("%1: $.preprocessing: expected an object").arg(jsonPath));
        const QJsonObject p = o.value(QStringLiteral("preprocessing")).toObject();
        const QString where = QStringLiteral("$.preprocessing");
        const QString color = p.value(QStringLiteral("color")).toString(QStringLiteral("rgb"));
        if (color.compare(QLatin1String("rgb"), Qt::CaseInsensitive) != 0)
            return makeError(QStringLiteral("%1: %2.color: only \"rgb\" is supported, got \"%3\"").arg(jsonPath, where, color));
        if (p.contains(QStringLiteral("scale")) && p.value(QStringLiteral("scale")).toDouble() != 255.0)
            return makeError(QStringLiteral("%1: %2.scale: only 255 (pixel values / 255) is supported").arg(jsonPath, where));
        FramePreprocess &pre = info.preprocess;
        if (auto ok = intField(p, QStringLiteral("crop"), where, jsonPath, 1, 4096, &pre.crop); !ok)
            return Error{ok.error()};
        pre.shortSide = defaultShortSide(pre.crop);
        if (auto ok = intField(p, QStringLiteral("short_side"), where, jsonPath, 1, 8192, &pre.shortSide); !ok)
            return Error{ok.error()};
        if (pre.shortSide < pre.crop)
            return makeError(QStringLiteral("%1: %2.short_side: %3 is smaller than the crop %4").arg(jsonPath, where).arg(pre.shortSide).arg(pre.crop));
        if (auto ok = tripleField(p, QStringLiteral("mean"), where, jsonPath, false, &pre.mean); !ok)
            return Error{ok.error()};
        if (auto ok = tripleField(p, QStringLiteral("std"), where, jsonPath, true, &pre.stddev); !ok)
            return Error{ok.error()};
    }
    return info;
}

struct FeatureExtractor::Impl {
    torch::jit::Module module;
    BackboneInfo info;
    ExtractOptions options;
    FramePreprocess preprocess;
    std::mutex mutex; // one extraction at a time

    // (n, D) float features of a (n, 3, L, H, W) batch; 5-D outputs are averaged over (T, H, W).
    Expected<torch::Tensor> run(const torch::Tensor &input)
    {
        torch::Tensor y;
        try {
            const torch::jit::IValue out = module.forward({input.to(ml::device())});
            if (!out.isTensor())
                return makeError(QStringLiteral("%1: the backbone returns a %2, expected a tensor")
                                     .arg(info.path, QString::fromStdString(out.tagKind())));
            y = out.toTensor();
            if (y.dim() == 5)
                y = y.mean({2, 3, 4});
        } catch (const std::exception &e) {
            return makeError(QStringLiteral("%1: the backbone fails on a %2 batch of clips: %3").arg(info.path, shapeText(input.sizes()), firstLine(e.what())));
        }
        if (y.dim() != 2 || y.size(0) != input.size(0) || y.size(1) != info.outputDim)
            return makeError(QStringLiteral("%1: the backbone returns %2 for a %3 batch of clips; expected (%4, %5), or (%4, %5, t, h, w) "
                                            "which is averaged (%5: %6)")
                                 .arg(info.path, shapeText(y.sizes()), shapeText(input.sizes()))
                                 .arg(input.size(0)).arg(info.outputDim)
                                 .arg(info.jsonPath.isEmpty() ? QStringLiteral("X3D-M's s5 width; no %1 beside it")
                                                                    .arg(QFileInfo(info.path).completeBaseName() + QStringLiteral(".json"))
                                                              : QStringLiteral("output_dim in %1").arg(info.jsonPath)));
        return y.to(torch::kCPU).to(torch::kFloat).contiguous();
    }
};

FeatureExtractor::FeatureExtractor() : m_impl(std::make_unique<Impl>()) {}
FeatureExtractor::FeatureExtractor(FeatureExtractor &&) noexcept = default;
FeatureExtractor &FeatureExtractor::operator=(FeatureExtractor &&) noexcept = default;
FeatureExtractor::~FeatureExtractor() = default;

const BackboneInfo &FeatureExtractor::backbone() const { return m_impl->info; }
const ExtractOptions &FeatureExtractor::options() const { return m_impl->options; }
FramePreprocess FeatureExtractor::preprocess() const { return m_impl->preprocess; }
int FeatureExtractor::outputDim() const { return m_impl->info.outputDim; }

ClipSampling FeatureExtractor::sampling() const
{
    ClipSampling s;
    s.clipLength = m_impl->info.clipLength;
    s.stride = m_impl->options.stride;
    s.every = m_impl->options.every;
    s.clipEnd = m_impl->options.clipEnd;
    return s;
}

QJsonObject FeatureExtractor::describe(int frames) const
{
    const ClipSampling s = sampling();
    return {{QStringLiteral("schema"), QStringLiteral("xtas-features")},
            {QStringLiteral("schema_version"), 1},
            {QStringLiteral("backbone"), m_impl->info.path},
            {QStringLiteral("model"), m_impl->info.model},
            {QStringLiteral("dim"), m_impl->info.outputDim},
            {QStringLiteral("clip_length"), s.clipLength},
            {QStringLiteral("stride"), s.stride},
            {QStringLiteral("every"), s.every},
            {QStringLiteral("placement"), s.placementName()},
            {QStringLiteral("crop"), m_impl->preprocess.crop},
            {QStringLiteral("short_side"), m_impl->preprocess.shortSide},
            {QStringLiteral("frames"), frames}};
}

std::vector<StreamRef> shardStreams(const Dataset &dataset, std::vector<StreamRef> refs, int index, int count)
{
    std::stable_sort(refs.begin(), refs.end(), [&](const StreamRef &a, const StreamRef &b) { return dataset.stream(a).name < dataset.stream(b).name; });
    std::vector<StreamRef> mine;
    for (std::size_t k = 0; k < refs.size(); ++k)
        if (count > 0 && int(k % std::size_t(count)) == index)
            mine.push_back(refs[k]);
    return mine;
}

QString featureInfoPath(const QString &npyPath)
{
    const QFileInfo fi(npyPath);
    return fi.dir().filePath(fi.completeBaseName() + QStringLiteral(".json"));
}

Expected<FeatureExtractor> FeatureExtractor::open(const QString &backbonePath, const ExtractOptions &options)
{
    if (!QFileInfo(backbonePath).isFile())
        return makeError(QStringLiteral("%1: backbone not found (export it once with tools/export_x3d.py: README, "
                                        "\"Features from your own videos\")").arg(backbonePath));
    auto info = readBackboneInfo(backbonePath);
    if (!info)
        return Error{info.error()};
    FeatureExtractor fx;
    Impl &d = *fx.m_impl;
    d.info = std::move(*info);
    d.options = options;
    if (options.stride < 1 || options.batch < 1 || options.every < 1)
        return makeError(QStringLiteral("%1: stride, batch and every must be at least 1 (got %2, %3, %4)")
                             .arg(backbonePath).arg(options.stride).arg(options.batch).arg(options.every));
    d.preprocess = d.info.preprocess;
    if (options.crop > 0 && options.crop != d.preprocess.crop) {
        d.preprocess.crop = options.crop;
        d.preprocess.shortSide = defaultShortSide(options.crop);
    }
    if (options.shortSide > 0)
        d.preprocess.shortSide = options.shortSide;
    if (d.preprocess.shortSide < d.preprocess.crop)
        return makeError(QStringLiteral("%1: the short side %2 is smaller than the crop %3").arg(backbonePath).arg(d.preprocess.shortSide).arg(d.preprocess.crop));
    d.options.crop = d.preprocess.crop;
    d.options.shortSide = d.preprocess.shortSide;
    ml::keepFreedMemory();
    ml::registerX3dOps(); // the ops a frames-in-batch export calls
    try {
        d.module = torch::jit::load(backbonePath.toStdString(), ml::device());
        d.module.eval();
    } catch (const std::exception &e) {
        return makeError(QStringLiteral("%1: not a TorchScript module (export it with tools/export_x3d.py): %2").arg(backbonePath, firstLine(e.what())));
    }
    // One all-zero clip: a wrong export fails here, before any video is decoded.
    torch::InferenceMode guard;
    const torch::Tensor probe = torch::zeros({1, 3, d.info.clipLength, d.preprocess.crop, d.preprocess.crop});
    if (auto y = d.run(probe); !y)
        return Error{y.error()};
    return fx;
}

void FeatureExtractor::interpolateColumns(FloatMatrix &features, const std::vector<int> &computed)
{
    const int D = features.rows();
    float *m = features.mutableData();
    for (std::size_t i = 0; i + 1 < computed.size(); ++i) {
        const int a = computed[i], b = computed[i + 1];
        for (int t = a + 1; t < b; ++t) {
            const float w = float(t - a) / float(b - a);
            for (int r = 0; r < D; ++r) {
                float *row = m + std::int64_t(r) * features.cols();
                row[t] = (1.0f - w) * row[a] + w * row[b];
            }
        }
    }
}

namespace {

// A batch of clips assembled by the decode thread: (n, 3, L, H, W) floats and their centres.
struct ClipBatch {
    std::vector<float> data;
    std::vector<int> centres;
};

// The hand-over between the decode thread and the inference thread: at most one finished batch
// waits while the inference thread runs another and the decoder fills a third.
struct BatchQueue {
    std::mutex mutex;
    std::condition_variable changed;
    std::deque<ClipBatch> batches;
    // Buffers the inference thread is done with, reused by the decoder: a fresh 77 MB buffer
    // per batch (8 clips at 224) costs as much in page faults as decoding its frames.
    std::vector<std::vector<float>> spare;
    bool finished = false;   // the decoder pushed its last batch
    bool stop = false;       // the consumer gave up (error or cancel)
    QString error;           // the decoder's error, if any
    double waitSeconds = 0;  // decoder time spent waiting for room
    double busySeconds = 0;  // decoder time spent working, as of its last push

    // False when the consumer stopped. `elapsed`: seconds since the decoder started.
    bool push(ClipBatch batch, double elapsed)
    {
        std::unique_lock<std::mutex> lock(mutex);
        busySeconds = elapsed - waitSeconds;
        QElapsedTimer wait;
        wait.start();
        changed.wait(lock, [&] { return stop || batches.empty(); });
        waitSeconds += wait.nsecsElapsed() * 1e-9;
        if (stop)
            return false;
        batches.push_back(std::move(batch));
        changed.notify_all();
        return true;
    }
};

} // namespace

Expected<FloatMatrix> FeatureExtractor::extract(const QString &video, int frames, const std::function<void(const ExtractProgress &)> &progress,
                                                const std::atomic<bool> *cancel, ExtractStats *stats,
                                                const std::function<void(int frame, const float *feature)> &onFeature) const
{
    Impl &d = *m_impl;
    std::lock_guard<std::mutex> serial(d.mutex);
    QElapsedTimer wall;
    wall.start();
    const auto cancelled = [&] { return cancel && cancel->load(); };
    auto decoder = std::make_unique<SequentialVideoDecoder>();
    if (auto ok = decoder->open(video); !ok)
        return Error{ok.error()};
    const ClipSampling sampling = this->sampling();
    const FramePreprocess pre = d.preprocess;
    const int L = sampling.clipLength, H = pre.crop, W = pre.crop, D = d.info.outputDim;
    const std::size_t plane = std::size_t(H) * std::size_t(W);
    const std::size_t clipFloats = 3 * std::size_t(L) * plane;
    const int batchSize = d.options.batch;
    const int total = frames >= 0 ? frames : decoder->frameCountHint();

    BatchQueue queue;
    double decodeSeconds = 0; // written by the decode thread, read after join
    int decoded = 0;

    // The decode thread: one pass over the video, clips into batches, batches into the queue.
    std::thread decodeThread([&, decoder = std::move(decoder)]() mutable {
        QElapsedTimer busy;
        busy.start();
        ClipAssembler assembler(sampling, pre.floatsPerFrame());
        ClipBatch current;
        bool open = true;
        const auto flush = [&] {
            if (current.centres.empty() || !open)
                return;
            open = queue.push(std::move(current), busy.nsecsElapsed() * 1e-9);
            current = ClipBatch();
        };
        const ClipAssembler::Sink sink = [&](int centre, const std::vector<const float *> &clip) {
            if (current.centres.empty() && current.data.empty()) {
                {
                    std::lock_guard<std::mutex> lock(queue.mutex);
                    if (!queue.spare.empty()) {
                        current.data = std::move(queue.spare.back());
                        queue.spare.pop_back();
                    }
                }
                current.data.resize(clipFloats * std::size_t(batchSize));
            }
            float *dst = current.data.data() + clipFloats * current.centres.size();
            for (int c = 0; c < 3; ++c)
                for (int i = 0; i < L; ++i)
                    std::memcpy(dst + (std::size_t(c) * std::size_t(L) + std::size_t(i)) * plane, clip[std::size_t(i)] + std::size_t(c) * plane,
                                plane * sizeof(float));
            current.centres.push_back(centre);
            if (int(current.centres.size()) == batchSize)
                flush();
        };
        QString error;
        while (open && !cancelled()) {
            if (frames >= 0 && assembler.framesCommitted() == frames) {
                // The labels end here; a longer video disagrees with them (validate's check).
                std::vector<float> scratch(pre.floatsPerFrame());
                if (decoder->next(pre, scratch.data()))
                    error = QStringLiteral("%1: the video has more than %2 frames, but %2 are expected").arg(video).arg(frames);
                break;
            }
            if (!decoder->next(pre, assembler.nextFrame()))
                break;
            assembler.commit(sink);
        }
        const int n = assembler.framesCommitted();
        if (error.isEmpty() && open && !cancelled()) {
            if (n == 0)
                error = QStringLiteral("%1: the video holds no decodable frame").arg(video);
            else if (frames >= 0 && n < frames)
                error = QStringLiteral("%1: the video ends after %2 frames, but %3 are expected (%4 short)").arg(video).arg(n).arg(frames).arg(frames - n);
        }
        if (error.isEmpty() && open && !cancelled()) {
            assembler.finish(sink);
            flush();
        }
        decoded = n;
        std::lock_guard<std::mutex> lock(queue.mutex);
        decodeSeconds = busy.nsecsElapsed() * 1e-9 - queue.waitSeconds;
        queue.busySeconds = decodeSeconds;
        queue.error = error;
        queue.finished = true;
        queue.changed.notify_all();
    });
    // Every way out stops and joins the decoder first.
    struct Joiner {
        BatchQueue &queue;
        std::thread &thread;
        ~Joiner()
        {
            {
                std::lock_guard<std::mutex> lock(queue.mutex);
                queue.stop = true;
                queue.changed.notify_all();
            }
            if (thread.joinable())
                thread.join();
        }
    } joiner{queue, decodeThread};

    torch::InferenceMode guard;
    std::vector<int> centres;
    std::vector<float> columns; // D floats per computed centre, in centre order
    ExtractProgress p;
    p.total = total;
    double inferenceSeconds = 0;
    bool fullBatchSeen = false;
    while (true) {
        ClipBatch batch;
        {
            std::unique_lock<std::mutex> lock(queue.mutex);
            // Wake up now and then to notice a cancel while the decoder is slow.
            while (queue.batches.empty() && !queue.finished && !cancelled())
                queue.changed.wait_for(lock, std::chrono::milliseconds(100));
            if (cancelled() || !queue.error.isEmpty())
                break;
            if (queue.batches.empty())
                break; // finished
            batch = std::move(queue.batches.front());
            queue.batches.pop_front();
            queue.changed.notify_all();
        }
        const std::int64_t n = std::int64_t(batch.centres.size());
        // TorchScript's profiling executor re-optimises its graph for every new input shape, which
        // for X3D costs a few forward passes: the last, partial batch is run at the full batch
        // size once that shape is known (the buffer always holds a full batch; extra rows are
        // ignored).
        const std::int64_t rows = fullBatchSeen ? std::int64_t(batchSize) : n;
        fullBatchSeen = fullBatchSeen || n == batchSize;
        QElapsedTimer t;
        t.start();
        const torch::Tensor input = torch::from_blob(batch.data.data(), {rows, 3, L, H, W}, torch::kFloat);
        auto y = d.run(input);
        inferenceSeconds += t.nsecsElapsed() * 1e-9;
        if (!y)
            return makeError(QStringLiteral("%1 (while extracting %2, frame %3)").arg(y.error(), video).arg(batch.centres.front()));
        const float *yd = y->data_ptr<float>();
        if (onFeature)
            for (std::int64_t i = 0; i < n; ++i)
                onFeature(batch.centres[std::size_t(i)], yd + i * D);
        columns.insert(columns.end(), yd, yd + n * D);
        centres.insert(centres.end(), batch.centres.begin(), batch.centres.end());
        {
            std::lock_guard<std::mutex> lock(queue.mutex);
            queue.spare.push_back(std::move(batch.data));
        }
        p.clips = int(centres.size());
        p.frames = centres.back() + 1;
        p.inferenceSeconds = inferenceSeconds;
        {
            std::lock_guard<std::mutex> lock(queue.mutex);
            p.decodeSeconds = queue.busySeconds;
        }
        if (progress)
            progress(p);
    }
    const bool wasCancelled = cancelled();
    {
        std::lock_guard<std::mutex> lock(queue.mutex);
        queue.stop = true;
        queue.changed.notify_all();
    }
    decodeThread.join();
    if (wasCancelled || cancelled())
        return makeError(QStringLiteral("%1: interrupted at frame %2").arg(video).arg(centres.empty() ? 0 : centres.back() + 1));
    if (!queue.error.isEmpty())
        return makeError(queue.error);
    const int T = decoded;
    const std::vector<int> expected = computedCentres(T, sampling.every);
    if (centres != expected)
        return makeError(QStringLiteral("%1: internal error: %2 clips computed for %3 frames, %4 expected").arg(video).arg(centres.size()).arg(T).arg(expected.size()));
    FloatMatrix out(D, T);
    float *m = out.mutableData();
    for (std::size_t i = 0; i < centres.size(); ++i)
        for (int r = 0; r < D; ++r)
            m[std::int64_t(r) * T + centres[i]] = columns[i * std::size_t(D) + std::size_t(r)];
    interpolateColumns(out, centres);
    if (progress) {
        p.frames = T;
        p.total = T;
        p.decodeSeconds = decodeSeconds;
        progress(p);
    }
    if (stats) {
        stats->frames = T;
        stats->clips = int(centres.size());
        stats->decodeSeconds = decodeSeconds;
        stats->inferenceSeconds = inferenceSeconds;
        stats->seconds = wall.nsecsElapsed() * 1e-9;
    }
    return out;
}

Expected<DatasetExtractResult> extractDatasetFeatures(Dataset &dataset, const FeatureExtractor &extractor, const DatasetExtractOptions &options,
                                                      const std::function<void(const DatasetExtractProgress &)> &progress,
                                                      const std::atomic<bool> *cancel)
{
    std::vector<StreamRef> refs = options.split.isEmpty() ? dataset.allStreams() : dataset.streamsInSplit(options.split);
    if (!options.split.isEmpty() && refs.empty())
        return makeError(QStringLiteral("%1: no stream is in the split \"%2\" (splits: %3)")
                             .arg(dataset.root, options.split, dataset.splitNames().join(QStringLiteral(", "))));
    const bool sharded = options.shardCount > 1;
    if (options.shardCount < 1 || options.shardIndex < 0 || options.shardIndex >= options.shardCount)
        return makeError(QStringLiteral("shard %1/%2: expected 0 <= i < n").arg(options.shardIndex).arg(options.shardCount));
    if (sharded)
        refs = shardStreams(dataset, refs, options.shardIndex, options.shardCount);
    DatasetExtractResult result;
    struct Job {
        StreamRef ref;
        QString features; // relative
        int frames = -1;
        QString framesSource;
        qint64 estimate = 0;
    };
    std::vector<Job> jobs;
    for (const StreamRef &ref : refs) {
        const StreamInfo &s = dataset.stream(ref);
        Job job{ref, s.features.isEmpty() ? QStringLiteral("features/%1.npy").arg(s.name) : s.features, -1, QString(), 0};
        if (QFileInfo::exists(dataset.absolutePath(job.features)) && !options.overwrite) {
            result.present.append(s.name);
            continue;
        }
        if (s.video.isEmpty()) {
            result.noVideo.append(s.name);
            continue;
        }
        if (!s.labels.isEmpty()) {
            auto labels = dataset.loadLabels(ref);
            if (!labels)
                return Error{labels.error()};
            job.frames = int(labels->size());
            job.framesSource = QStringLiteral("the frame count of %1").arg(dataset.absolutePath(s.labels));
        } else if (s.frames >= 0) {
            job.frames = s.frames;
            job.framesSource = QStringLiteral("the frames that %1 declares for stream %2").arg(QDir(dataset.root).filePath(kManifestFileName), s.name);
        }
        if (job.frames >= 0) {
            job.estimate = job.frames;
        } else if (auto info = probeVideo(dataset.absolutePath(s.video)); info) {
            job.estimate = info->frames;
        } else {
            return Error{info.error()};
        }
        jobs.push_back(job);
    }
    DatasetExtractProgress dp;
    dp.streams = int(jobs.size());
    for (const Job &job : jobs)
        dp.framesTotal += job.estimate;
    qint64 finished = 0;
    for (std::size_t j = 0; j < jobs.size(); ++j) {
        const Job &job = jobs[j];
        StreamInfo &s = dataset.demonstrations[std::size_t(job.ref.demo)].streams[std::size_t(job.ref.stream)];
        dp.stream = s.name;
        dp.streamIndex = int(j);
        const auto report = [&](const ExtractProgress &p) {
            dp.video = p;
            dp.framesDone = finished + p.frames;
            if (progress)
                progress(dp);
        };
        ExtractStats stats;
        auto features = extractor.extract(dataset.absolutePath(s.video), job.frames, report, cancel, &stats);
        if (!features) {
            const bool countError = job.frames >= 0 && !(cancel && cancel->load()) &&
                                    (features.error().contains(QLatin1String("are expected")));
            return makeError(countError ? QStringLiteral("%1 (%2)").arg(features.error(), job.framesSource) : features.error());
        }
        if (auto ok = writeNpy(dataset.absolutePath(job.features), *features); !ok)
            return Error{ok.error()};
        const QJsonObject info = extractor.describe(features->cols());
        if (auto ok = writeFileAtomically(featureInfoPath(dataset.absolutePath(job.features)), QJsonDocument(info).toJson(QJsonDocument::Indented)); !ok)
            return Error{ok.error()};
        finished += features->cols();
        dp.framesTotal += features->cols() - job.estimate;
        s.features = job.features;
        s.featureClip = {{QStringLiteral("placement"), info.value(QStringLiteral("placement"))},
                         {QStringLiteral("clip_length"), info.value(QStringLiteral("clip_length"))},
                         {QStringLiteral("stride"), info.value(QStringLiteral("stride"))},
                         {QStringLiteral("every"), info.value(QStringLiteral("every"))},
                         {QStringLiteral("backbone"), info.value(QStringLiteral("backbone"))}};
        if (dataset.source == Dataset::Source::Manifest) {
            // Other extractions (shards of an array, or a second xtas extract on another split)
            // may write the same dataset.json at the same time: under a lock, read what they
            // wrote and change only this stream.
            QLockFile lock(QDir(dataset.root).filePath(kManifestFileName) + QStringLiteral(".lock"));
            lock.setStaleLockTime(60000);
            if (!lock.tryLock(120000))
                return makeError(QStringLiteral("%1: cannot lock it to record the features of %2 (another shard holds %1.lock)")
                                     .arg(QDir(dataset.root).filePath(kManifestFileName), s.name));
            auto fresh = Dataset::open(dataset.root);
            if (!fresh)
                return Error{fresh.error()};
            const StreamRef here = fresh->find(s.name);
            if (here.demo < 0)
                return makeError(QStringLiteral("%1: the stream %2 is no longer in it").arg(QDir(dataset.root).filePath(kManifestFileName), s.name));
            StreamInfo &f = fresh->demonstrations[std::size_t(here.demo)].streams[std::size_t(here.stream)];
            f.features = s.features;
            f.featureClip = s.featureClip;
            if (auto ok = writeManifest(*fresh); !ok)
                return Error{ok.error()};
        }
        result.written.append(s.name);
        result.stats.frames += stats.frames;
        result.stats.clips += stats.clips;
        result.stats.decodeSeconds += stats.decodeSeconds;
        result.stats.inferenceSeconds += stats.inferenceSeconds;
        result.stats.seconds += stats.seconds;
    }
    return result;
}

} // namespace xtas
