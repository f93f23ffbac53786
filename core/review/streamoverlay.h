#pragma once
// StreamOverlay: what a model and a VLM said about one stream, for the timeline and the
// inspector: the predicted labels, per-frame confidence, conformal set sizes and members, the
// segments flagged as uncertain, and VLM suggestions. Read from a prediction folder
// (`xtas predict`: <stream>.txt, .logits.npy, .confidence.npy, .sets.npy, .setsize.npy, and
// predictions.json, whose temperature scales the probabilities of the logits) and an
// `xtas vlm` suggestions.json; every part is optional except the predicted labels.

#include "common/expected.h"
#include "data/npy.h"
#include "data/segments.h"
#include "data/vocabulary.h"
#include "vlm/flagging.h"

#include <QHash>

#include <optional>
#include <vector>

namespace xtas {

class PredictionRecords; // review/predictionsinfo.h

struct VlmSuggestionView {
    Segment segment;      // the flagged segment with its predicted label
    int suggested = -1;   // the VLM's label, -1 when it gave none
    bool accepted = false;
    QString answer;       // raw answer (or why there is none)
};

struct StreamOverlay {
    QString stream;
    FrameLabels prediction;
    std::vector<float> confidence;   // empty when unknown
    std::vector<float> setSize;      // empty when uncalibrated
    std::optional<ByteMatrix> sets;  // C x T membership
    std::vector<FlaggedSegment> flags;
    std::vector<VlmSuggestionView> suggestions;

    int frameCount() const { return int(prediction.size()); }
    // Set members of `frame`, most probable first when logits were loaded (else by class id).
    std::vector<int> setMembers(int frame) const;
    std::vector<float> probabilities; // softmax per frame, frame-major (T x C); empty when no logits
    int classes = 0;
    float probability(int label, int frame) const;
    void setProbabilities(const FloatMatrix &probs); // probs: C x T
    // Takes the suggestions that still describe a segment of this prediction (same frames, same
    // predicted label); the others were made for another model's output and would show on the
    // timeline while the review queue, keyed by this prediction's segments, has no item for them.
    void attachSuggestions(const std::vector<VlmSuggestionView> &all);
};

// The overlay of `stream` from `predDir`; `frames` (>= 0) is the frame count it must have.
// Nothing is returned (an empty optional) when the folder has nothing for this stream.
// `records`: the folder's predictions.json, when the caller loading many streams read it once.
Expected<std::optional<StreamOverlay>> loadStreamOverlay(const QString &predDir, const QString &stream, const Vocabulary &vocabulary,
                                                         int frames, const FlagOptions &flagOptions = {},
                                                         const PredictionRecords *records = nullptr);

// Writes `overlay` into `dir` in the layout loadStreamOverlay reads back (<stream>.txt, and where
// known .logits.npy as log-probabilities with temperature 1, .confidence.npy, .setsize.npy,
// .sets.npy), each file atomically. The frames' probabilities come back to within float rounding.
Expected<void> saveStreamOverlay(const QString &dir, const StreamOverlay &overlay, const Vocabulary &vocabulary);
// Records in predictions.json of such a folder (review/predictionsinfo.h) that `streams` were
// written with temperature 1 from `bundle`; the other streams' records stay.
Expected<void> saveOverlayFolderInfo(const QString &dir, const QString &bundle, const QStringList &streams);

// suggestions.json of `xtas vlm`: stream name -> its suggestions. Errors name the file.
Expected<QHash<QString, std::vector<VlmSuggestionView>>> loadVlmSuggestions(const QString &path, const Vocabulary &vocabulary);

} // namespace xtas
