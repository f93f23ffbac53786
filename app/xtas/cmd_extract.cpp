#include "cliutil.h"
#include "commands.h"

#include "data/dataset.h"
#include "ml/featureextractor.h"
#include "ml/trainer.h"

#include "common/atomicfile.h"

#include <QElapsedTimer>
#include <QJsonDocument>
#include <QFileInfo>

namespace xtas::cli {

namespace {

// "eta" of the whole job from the frame rate so far.
QString etaText(double elapsed, qint64 done, qint64 total)
{
    if (done <= 0 || total <= done)
        return QStringLiteral("0");
    return QString::number(elapsed / double(done) * double(total - done), 'f', 0);
}

} // namespace

int runExtract(const QStringList &args)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Computes per-frame features with a frozen TorchScript backbone (X3D-M up to s5 + global average pooling,\n"
        "exported once with tools/export_x3d.py; the JSON beside the .pt gives clip length, output size and\n"
        "preprocessing). For every frame t, the clip of 16 frames centred on t with the given temporal stride\n"
        "(edges repeat the first/last frame), RGB / 255, mean 0.45, std 0.225, short side then centre crop.\n"
        "Writes (D, T) float32 .npy. --video FILE --out FILE.npy for one video; --data DS [--split S] fills the\n"
        "missing features of a dataset (T = the labels' frame count) and updates dataset.json after each stream.\n"
        "--every k computes every k-th frame (and the last) and interpolates linearly between: k times faster,\n"
        "features smoothed over k frames. --clip-end ends each clip at its frame (causal features). Beside every .npy\n"
        "a .json records how it was made (backbone, clip length, stride, every, placement); dataset.json records it\n"
        "per stream as \"feature_clip\". Ctrl-C stops cleanly (exit 130) without a partial .npy."));
    parser.addHelpOption();
    const QList<QCommandLineOption> options{
        {QStringLiteral("backbone"), QStringLiteral("TorchScript backbone (.pt)."), QStringLiteral("FILE")},
        {QStringLiteral("video"), QStringLiteral("One video to extract."), QStringLiteral("FILE")},
        {QStringLiteral("out"), QStringLiteral("The .npy to write for --video."), QStringLiteral("FILE")},
        {QStringLiteral("frames"), QStringLiteral("With --video: the frame count the output must have (default: every decoded frame)."), QStringLiteral("N")},
        {QStringLiteral("data"), QStringLiteral("Dataset folder whose missing features to compute."), QStringLiteral("DS")},
        {QStringLiteral("split"), QStringLiteral("Only the streams of this split (default: all)."), QStringLiteral("S")},
        {QStringLiteral("overwrite"), QStringLiteral("Recompute features that exist.")},
        {QStringLiteral("stride"), QStringLiteral("Temporal stride inside a clip (1, the paper; the model zoo uses 5)."), QStringLiteral("N")},
        {QStringLiteral("crop"), QStringLiteral("Centre crop (the JSON's, else 224)."), QStringLiteral("N")},
        {QStringLiteral("short-side"), QStringLiteral("Short side before the crop (the JSON's, else 256 for crop 224)."), QStringLiteral("N")},
        {QStringLiteral("batch"), QStringLiteral("Clips per forward pass (1: on CPU, batches make X3D-M slower)."), QStringLiteral("N")},
        {QStringLiteral("every"), QStringLiteral("Compute every k-th frame, interpolate the rest (1)."), QStringLiteral("K")},
        {QStringLiteral("clip-end"), QStringLiteral("Frame t is the LAST frame of its clip (t-15s .. t) instead of the 9th: causal\n"
                                                    "features for online use (xtas live, causal models).")},
        {QStringLiteral("threads"), QStringLiteral("Torch threads (all cores)."), QStringLiteral("N")},
        {QStringLiteral("shard"), QStringLiteral("With --data: only shard i of n (0 <= i < n): the streams sorted by name, every n-th from the\n"
                                                 "i-th, for extraction arrays (--shard $SLURM_ARRAY_TASK_ID/n); shards may run at once."), QStringLiteral("i/n")},
        deviceOption(),
    };
    parser.addOptions(options);
    const QString cmd = QStringLiteral("extract");
    if (auto code = parseArguments(parser, args, cmd))
        return *code;
    if (auto code = requireOptions(parser, cmd, {QStringLiteral("backbone")}))
        return *code;
    const bool one = parser.isSet(QStringLiteral("video"));
    const bool data = parser.isSet(QStringLiteral("data"));
    if (one == data)
        return usageError(parser, cmd, QStringLiteral("give either --video FILE --out FILE.npy or --data DS"));
    if (one && !parser.isSet(QStringLiteral("out")))
        return usageError(parser, cmd, QStringLiteral("--out is required with --video"));
    if (data && (parser.isSet(QStringLiteral("out")) || parser.isSet(QStringLiteral("frames"))))
        return usageError(parser, cmd, QStringLiteral("--out and --frames go with --video; --data writes features/<stream>.npy"));
    if (one && (parser.isSet(QStringLiteral("split")) || parser.isSet(QStringLiteral("overwrite")) || parser.isSet(QStringLiteral("shard"))))
        return usageError(parser, cmd, QStringLiteral("--split, --overwrite and --shard go with --data"));
    int shardIndex = 0, shardCount = 1;
    if (parser.isSet(QStringLiteral("shard"))) {
        const QString v = parser.value(QStringLiteral("shard"));
        const QStringList parts = v.split(QLatin1Char('/'));
        bool okI = false, okN = false;
        if (parts.size() == 2) {
            shardIndex = parts[0].trimmed().toInt(&okI);
            shardCount = parts[1].trimmed().toInt(&okN);
        }
        if (!okI || !okN || shardCount < 1 || shardIndex < 0 || shardIndex >= shardCount)
            return usageError(parser, cmd, QStringLiteral("--shard: expected i/n with 0 <= i < n (e.g. 0/4), got \"%1\"").arg(v));
    }
    if (auto code = applyDevice(parser, cmd))
        return *code;
    ExtractOptions o;
    int threads = 0, frames = -1;
    if (!intOption(parser, QStringLiteral("stride"), 1, 64, &o.stride) || !intOption(parser, QStringLiteral("crop"), 8, 2048, &o.crop) ||
        !intOption(parser, QStringLiteral("short-side"), 8, 4096, &o.shortSide) || !intOption(parser, QStringLiteral("batch"), 1, 1024, &o.batch) ||
        !intOption(parser, QStringLiteral("every"), 1, 100000, &o.every) || !intOption(parser, QStringLiteral("threads"), 1, 1024, &threads) ||
        !intOption(parser, QStringLiteral("frames"), 1, 2000000000, &frames))
        return 2;
    o.clipEnd = parser.isSet(QStringLiteral("clip-end"));
    if (one && QFileInfo(parser.value(QStringLiteral("out"))).suffix().compare(QLatin1String("npy"), Qt::CaseInsensitive) != 0)
        return usageError(parser, cmd, QStringLiteral("--out: expected a .npy file, got \"%1\"").arg(parser.value(QStringLiteral("out"))));

    const int usedThreads = setTorchThreads(threads);
    auto extractor = FeatureExtractor::open(parser.value(QStringLiteral("backbone")), o);
    if (!extractor) {
        err() << "xtas extract: " << extractor.error() << "\n";
        err().flush();
        return 1;
    }
    const ExtractOptions &r = extractor->options();
    installInterruptHandler();
    err() << QStringLiteral("xtas extract: %1 (%2-d, clip %3 %10, stride %4, short side %5, crop %6, batch %7, every %8), %9 threads\n")
                 .arg(extractor->backbone().path).arg(extractor->outputDim()).arg(extractor->sampling().clipLength).arg(r.stride)
                 .arg(r.shortSide).arg(r.crop).arg(r.batch).arg(r.every).arg(usedThreads)
                 .arg(r.clipEnd ? QStringLiteral("ending at its frame") : QStringLiteral("centred"));
    err().flush();
    QElapsedTimer timer, streamTimer;
    timer.start();
    streamTimer.start();
    qint64 lastLine = -1000000;
    // One line at most every 2 s, "key value" pairs like `xtas train` (parsed by the job panel).
    const auto line = [&](const QString &stream, const ExtractProgress &p, qint64 done, qint64 total, bool force) {
        if (!force && timer.elapsed() - lastLine < 2000)
            return;
        lastLine = timer.elapsed();
        const double s = timer.elapsed() / 1000.0;
        err() << QStringLiteral("stream %1 frame %2/%3 clips %4 clips_per_s %5 decode_s %6 infer_s %7 eta %8\n")
                     .arg(stream).arg(p.frames).arg(p.total).arg(p.clips)
                     .arg(p.clips / std::max(1e-3, streamTimer.elapsed() / 1000.0), 0, 'f', 2)
                     .arg(p.decodeSeconds, 0, 'f', 1).arg(p.inferenceSeconds, 0, 'f', 1).arg(etaText(s, done, total));
        err().flush();
    };
    const auto failed = [&](const QString &message) {
        err() << "xtas extract: " << message << "\n";
        err().flush();
        return interruptFlag().load() ? 130 : 1;
    };

    if (one) {
        const QString video = parser.value(QStringLiteral("video"));
        const QString name = QFileInfo(video).completeBaseName();
        ExtractStats stats;
        auto features = extractor->extract(
            video, frames, [&](const ExtractProgress &p) { line(name, p, p.frames, p.total, false); }, &interruptFlag(), &stats);
        if (!features)
            return failed(features.error());
        const QString outPath = parser.value(QStringLiteral("out"));
        if (auto ok = writeNpy(outPath, *features); !ok)
            return failed(ok.error());
        if (auto ok = writeFileAtomically(featureInfoPath(outPath), QJsonDocument(extractor->describe(features->cols())).toJson(QJsonDocument::Indented)); !ok)
            return failed(ok.error());
        out() << QStringLiteral("%1: (%2, %3) float32 from %4 in %5 s (%6 clips, decode %7 s, inference %8 s)\n")
                     .arg(outPath).arg(features->rows()).arg(features->cols()).arg(video).arg(stats.seconds, 0, 'f', 1)
                     .arg(stats.clips).arg(stats.decodeSeconds, 0, 'f', 1).arg(stats.inferenceSeconds, 0, 'f', 1);
        out().flush();
        return 0;
    }

    auto ds = Dataset::open(parser.value(QStringLiteral("data")));
    if (!ds)
        return failed(ds.error());
    DatasetExtractOptions dopt;
    dopt.split = parser.value(QStringLiteral("split"));
    dopt.overwrite = parser.isSet(QStringLiteral("overwrite"));
    dopt.shardIndex = shardIndex;
    dopt.shardCount = shardCount;
    int lastStream = -1;
    const auto progress = [&](const DatasetExtractProgress &p) {
        if (p.streamIndex != lastStream) {
            lastStream = p.streamIndex;
            streamTimer.restart();
            err() << QStringLiteral("[%1/%2] %3\n").arg(p.streamIndex + 1).arg(p.streams).arg(p.stream);
        }
        line(p.stream, p.video, p.framesDone, p.framesTotal, p.video.frames == p.video.total);
    };
    auto result = extractDatasetFeatures(*ds, *extractor, dopt, progress, &interruptFlag());
    if (!result)
        return failed(result.error());
    out() << QStringLiteral("%1: features written for %2 streams (%3 frames, %4 clips, %5 s: decode %6 s, inference %7 s); "
                            "%8 already had features, %9 have no video\n")
                 .arg(ds->root).arg(result->written.size()).arg(result->stats.frames).arg(result->stats.clips)
                 .arg(result->stats.seconds, 0, 'f', 1).arg(result->stats.decodeSeconds, 0, 'f', 1).arg(result->stats.inferenceSeconds, 0, 'f', 1)
                 .arg(result->present.size()).arg(result->noVideo.size());
    if (!result->noVideo.isEmpty())
        out() << "  no video: " << result->noVideo.join(QStringLiteral(", ")) << "\n";
    out().flush();
    return 0;
}

} // namespace xtas::cli
