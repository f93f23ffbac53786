#pragma once
// Per-frame features from video with a frozen TorchScript backbone (docs/method.md, Features; plain API,
// the torch code is in featureextractor.cpp). Each video is decoded once, front to back, on a
// decode thread that preprocesses the frames and assembles the clips into batches; the calling
// thread runs the batches through the backbone under inference mode, so decoding and inference
// overlap. The result is a (D, T) float32 matrix, D = the backbone's output size (192 for X3D-M).
//
// Background use (the workbench): open() and extract() may be called on any thread; extract()
// reports progress on the thread that called it and stops soon after `cancel` becomes true. One
// extraction at a time per FeatureExtractor (calls are serialised).

#include "common/expected.h"
#include "data/dataset.h"
#include "data/npy.h"
#include "media/clipsampler.h"

#include <QJsonObject>
#include <QString>
#include <QStringList>

#include <atomic>
#include <functional>
#include <memory>

namespace xtas {

// What the JSON beside a backbone says (tools/export_x3d.py writes it as <name>.json next to
// <name>.pt); every field has the X3D-M default when the file or the field is absent.
struct BackboneInfo {
    QString path;          // the .pt file
    QString jsonPath;      // the .json beside it, empty when there is none
    QString model = QStringLiteral("x3d_m");
    int clipLength = 16;
    int outputDim = 192;
    FramePreprocess preprocess; // mean, std, crop and short side as recorded (or the defaults)
    QJsonObject json;      // the whole file, for provenance
};

// <dir>/<stem>.json for <dir>/<stem>.pt; reads it when present. Errors name the JSON file and the
// bad field.
Expected<BackboneInfo> readBackboneInfo(const QString &backbonePath);

struct ExtractOptions {
    int stride = 1;     // temporal stride inside a clip (the paper: 1)
    int crop = -1;      // centre crop; -1: the JSON's, else 224
    int shortSide = -1; // -1: the JSON's when the crop is the JSON's, else defaultShortSide(crop)
    int batch = 1;      // clips per forward pass (on CPU, X3D-M is fastest unbatched: README)
    int every = 1;      // compute every k-th frame (and the last), interpolate linearly between
    bool clipEnd = false; // frame t is the last frame of its clip (causal features), not the 9th
};

struct ExtractProgress {
    int frames = 0;           // frames covered so far (computed or filled)
    int total = 0;            // the expected frame count, or the container's estimate
    int clips = 0;            // clips run through the backbone so far
    double decodeSeconds = 0; // decode + preprocessing + clip assembly (decode thread)
    double inferenceSeconds = 0;
};

struct ExtractStats {
    int frames = 0;
    int clips = 0;
    double decodeSeconds = 0;
    double inferenceSeconds = 0;
    double seconds = 0;       // wall-clock
};

class FeatureExtractor {
public:
    // Loads the TorchScript file and its JSON, resolves the options, and runs one all-zero clip to
    // check the output size. Errors name the file: missing, not TorchScript, wrong output size,
    // bad options.
    static Expected<FeatureExtractor> open(const QString &backbonePath, const ExtractOptions &options = {});

    FeatureExtractor(FeatureExtractor &&) noexcept;
    FeatureExtractor &operator=(FeatureExtractor &&) noexcept;
    ~FeatureExtractor();

    const BackboneInfo &backbone() const;
    const ExtractOptions &options() const;  // resolved: crop and short side are set
    ClipSampling sampling() const;
    FramePreprocess preprocess() const;
    int outputDim() const;

    // Features of every frame of `video`. `frames` is the count the output must have (the labels'),
    // -1 for every frame the video decodes; a video with fewer or more frames is an error naming
    // the file and both counts. On cancel the error says "interrupted" and nothing is returned.
    // `onFeature` receives each computed clip's feature as soon as the backbone returns it, in
    // frame order (outputDim() floats, valid during the call): with clip-end placement, every 1
    // and batch 1, the feature of frame t arrives once frame t is decoded (live use).
    Expected<FloatMatrix> extract(const QString &video, int frames = -1,
                                  const std::function<void(const ExtractProgress &)> &progress = {},
                                  const std::atomic<bool> *cancel = nullptr, ExtractStats *stats = nullptr,
                                  const std::function<void(int frame, const float *feature)> &onFeature = {}) const;
    // What a feature file made by this extractor says about how it was made (the JSON written
    // beside it, schema "xtas-features" v1): backbone, clip length, stride, every, placement, crop.
    QJsonObject describe(int frames) const;

    // Per-frame features for the frames and the clips computed: fills the frames between computed
    // centres by linear interpolation (exposed for tests).
    static void interpolateColumns(FloatMatrix &features, const std::vector<int> &computed);

private:
    FeatureExtractor();
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

// Filling a dataset's missing features.
struct DatasetExtractOptions {
    QString split;          // empty: every stream
    bool overwrite = false; // recompute features that exist
    // Shard i of n (xtas extract --shard i/n, one task of an extraction array): the streams sorted by
    // name, every n-th from the i-th. Whatever the shard, dataset.json is updated under a lock and
    // re-read, so extractions running at once keep each other's entries.
    int shardIndex = 0;
    int shardCount = 1;
};

// The streams of shard `index` of `count` among `refs`: sorted by name, positions index, index + n, ...
// Every stream is in exactly one shard, whatever the order of `refs`.
std::vector<StreamRef> shardStreams(const Dataset &dataset, std::vector<StreamRef> refs, int index, int count);

struct DatasetExtractProgress {
    QString stream;
    int streamIndex = 0;    // 0-based among the streams to extract
    int streams = 0;
    ExtractProgress video;  // of the current stream
    qint64 framesDone = 0;  // over the whole job, finished streams plus the current one
    qint64 framesTotal = 0; // over the whole job (labels' counts or container estimates)
};

struct DatasetExtractResult {
    QStringList written;    // stream names whose features were written
    QStringList present;    // skipped: features already there
    QStringList noVideo;    // skipped: no video to extract from
    ExtractStats stats;     // summed over the written streams
};

// The JSON beside a feature file: features/x.npy -> features/x.json.
QString featureInfoPath(const QString &npyPath);

// The streams of `split` (or all) with a video and without features (or all, with overwrite)
// get features/<name>.npy (with its JSON, describe()) (or the path their manifest already names,
// and the stream's "feature_clip" in dataset.json), T = their labels' frame
// count (else the manifest's "frames", else every decoded frame). After each stream the manifest
// is rewritten (a dataset.json dataset; an MS-TCN folder reads features/ by itself), so an
// interrupted job keeps what it finished. `dataset` is updated in place.
Expected<DatasetExtractResult> extractDatasetFeatures(Dataset &dataset, const FeatureExtractor &extractor,
                                                      const DatasetExtractOptions &options,
                                                      const std::function<void(const DatasetExtractProgress &)> &progress = {},
                                                      const std::atomic<bool> *cancel = nullptr);

} // namespace xtas
