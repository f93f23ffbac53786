#pragma once
// The label tracks of one stream of a dataset, for export (ground truth, a model's predictions,
// VLM suggestions, mistakes), and a track imported into the stream's annotation document.

#include "common/expected.h"
#include "data/dataset.h"
#include "interchange/labeltrack.h"

#include <QStringList>

#include <vector>

namespace xtas {

// The track names export understands, in the order tiers are written.
QStringList exportTrackKinds(); // gt, pred, vlm, mistakes

struct StreamTracks {
    std::vector<LabelTrack> classTiers; // labels are classes: gt, pred
    std::vector<LabelTrack> noteTiers;  // free text: vlm, mistakes
};

// `kinds` from exportTrackKinds():
// - gt: the stream's annotation document when one is saved, else its groundTruth file;
// - pred: <predDir>/<stream>.txt of `xtas predict`;
// - vlm: the suggestions of <predDir>/suggestions.json, "label" or "label (accepted)" per flagged segment;
// - mistakes: the truth of the demonstration (notes, mistakes/, confirmed in review) and the
//   detections of <predDir>/<stream>.mistakes.json when present, "type: step".
// A kind that needs a file it cannot find is an error naming the file (nothing is left out silently).
Expected<StreamTracks> collectStreamTracks(const Dataset &dataset, StreamRef ref, const QStringList &kinds, const QString &predDir);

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
