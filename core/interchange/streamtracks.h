#pragma once
// The label tracks of one stream of a dataset, for export (ground truth, a model's predictions,
// VLM suggestions, mistakes), and a track imported into the stream's annotation document.

#include "common/expected.h"
#include "data/dataset.h"
#include "review/streamoverlay.h"
#include "intent/mistake.h"
#include "interchange/labeltrack.h"
#include "interchange/segmenttables.h"

#include <QDateTime>
#include <QStringList>

#include <optional>

#include <vector>

namespace xtas {

enum class TrackFormat { Eaf, Csv, LabelStudio };
// "eaf", "csv", "labelstudio"; and from a file name: .eaf, .csv, .json.
std::optional<TrackFormat> trackFormatNamed(const QString &name);
std::optional<TrackFormat> trackFormatOfFile(const QString &path);

// The track names export understands, in the order tiers are written.
QStringList exportTrackKinds(); // gt, pred, vlm, mistakes

struct StreamTracks {
    std::vector<LabelTrack> classTiers; // labels are classes: gt, pred
    std::vector<LabelTrack> noteTiers;  // free text: vlm, mistakes
};

// The free-text tracks: "label", "label (accepted)" or "(no answer)" per suggestion; "type: step"
// per mistake, moved by -`frameOffset` (truth counts demonstration frames) and cut to the
// stream's `frames` (a mistake of the demonstration before this view starts is not on it).
LabelTrack suggestionTrack(const std::vector<VlmSuggestionView> &suggestions, const Vocabulary &vocabulary);
LabelTrack mistakeTrack(const QString &name, const std::vector<Mistake> &mistakes, int frameOffset, int frames);

// `kinds` from exportTrackKinds():
// - gt: the stream's annotation document when one is saved, else its groundTruth file;
// - pred: <predDir>/<stream>.txt of `xtas predict`;
// - vlm: the suggestions of <predDir>/suggestions.json, "label" or "label (accepted)" per flagged segment;
// - mistakes: the truth of the demonstration (notes, mistakes/, confirmed in review) and the
//   detections of <predDir>/<stream>.mistakes.json when present, "type: step".
// A kind that needs a file it cannot find is an error naming the file (nothing is left out silently).
Expected<StreamTracks> collectStreamTracks(const Dataset &dataset, StreamRef ref, const QStringList &kinds, const QString &predDir);

struct TrackFileOptions {
    QString author;  // eaf
    QDateTime date;  // eaf, UTC
};

// The bytes of `outPath` in `format`: an .eaf with every track as a tier and the stream's video
// (its path relative to `outPath` too), or the first track as CSV or a Label Studio task.
QByteArray formatStreamTracks(const Dataset &dataset, StreamRef ref, const StreamTracks &tracks, TrackFormat format,
                              const QString &outPath, const TrackFileOptions &options);

struct TrackReadOptions {
    QString tier;                 // eaf: required
    LabelStudioChoice choice;     // labelstudio
};

// One track of a file in `format`, frames through `fps` (eaf). Errors name the file and the place.
Expected<LabelTrack> readTrackFile(const QString &path, TrackFormat format, const Rational &fps, const TrackReadOptions &options);
// The tiers of an .eaf file (for asking which one to import).
Expected<QStringList> eafTierNames(const QString &path);

// The stream's length in frames: declared, else its annotation document's, else its label file's.
Expected<int> streamFrameCount(const Dataset &dataset, StreamRef ref);

struct TrackImportRequest {
    LabelTrack track;
    QString fileName;   // where the track came from, for messages
    bool replace = false;
    TrackImportOptions options;
};

// Writes annotations/<stream>.json from the track (atomically). A stream that already has an
// annotation document is refused unless `replace`; the mistakes confirmed in it are kept.
Expected<TrackImportReport> importStreamTrack(const Dataset &dataset, StreamRef ref, const TrackImportRequest &request);

} // namespace xtas
