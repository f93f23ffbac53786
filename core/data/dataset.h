#pragma once
// Dataset: demonstrations (hand or robot), each with one or more streams (views); the files of a
// stream are kept as paths relative to the dataset folder. Opened from dataset.json or from a bare
// MS-TCN layout folder (features/, groundTruth/, mapping.txt, splits/).

#include "common/expected.h"
#include "data/npy.h"
#include "data/segments.h"
#include "data/vocabulary.h"

#include <QJsonObject>
#include <QString>
#include <QStringList>

#include <vector>

namespace xtas {

enum class Domain { Hand, Robot };
QString domainName(Domain domain);
bool parseDomain(const QString &text, Domain *out);

// Frames per second as an exact fraction (e.g. 30000/1001), so frame <-> time never drifts.
struct Rational {
    qint64 num = 30;
    qint64 den = 1;
    double value() const { return den ? double(num) / double(den) : 0.0; }
    QString toString() const;
    // "30000/1001", "15" or "15/1"; false on anything else or a non-positive value.
    static bool parse(const QString &text, Rational *out);
    bool operator==(const Rational &o) const { return num * o.den == o.num * den; }
    // Time in seconds of frame `frame`, and the frame shown at `seconds` (floor, exact arithmetic
    // on milliseconds).
    double secondsOf(qint64 frame) const { return double(frame) * double(den) / double(num); }
    qint64 frameAtMs(qint64 ms) const { return num > 0 && den > 0 ? (ms * num) / (1000 * den) : 0; }
};

struct StreamInfo {
    QString name;      // unique in the dataset; the MS-TCN file stem
    QString view;      // "left", "right" or empty for a single-view demonstration
    QString video;     // paths relative to the dataset folder; empty when absent
    QString features;
    QString labels;
    Rational fps;
    int frameOffset = 0;  // demonstration-timeline frame at which this stream's frame 0 occurs
    int frames = -1;      // frame count declared by the manifest, -1 when not declared
    QStringList splits;   // the splits this stream belongs to (MS-TCN folds can list several)
    // How `xtas extract` made the features: placement ("centre" or "end"), clip length, stride,
    // every, backbone; empty when unknown (e.g. features from another tool).
    QJsonObject featureClip;
};

struct Demonstration {
    QString id;
    Domain domain = Domain::Robot;
    std::vector<StreamInfo> streams;
    QJsonObject notes; // free-form metadata (e.g. the synthetic generator's mistakes)
};

// How far the annotation of a stream has come, for the dataset browser: Done and Approved are the
// review state of its annotation document (AnnotationState), Draft one in progress.
enum class AnnotationStatus { None, GroundTruth, Draft, Done, Approved };

struct StreamRef {
    int demo = -1;
    int stream = -1;
    bool isValid() const { return demo >= 0 && stream >= 0; }
};

class Dataset {
public:
    enum class Source { Manifest, MsTcnFolder };

    QString root;           // absolute folder
    Source source = Source::Manifest;
    QString mappingFile = QStringLiteral("mapping.txt"); // relative to root
    Vocabulary vocabulary;
    std::vector<Demonstration> demonstrations;
    QJsonObject metadata; // free-form: e.g. how the dataset was generated

    // dataset.json when present, else the MS-TCN layout. Fails on the first structural problem
    // (and on a demonstration whose views are in different splits), naming file and place.
    static Expected<Dataset> open(const QString &folder);

    QString absolutePath(const QString &relative) const;
    int streamCount() const;
    StreamRef find(const QString &streamName) const;
    const StreamInfo &stream(StreamRef ref) const { return demonstrations[ref.demo].streams[ref.stream]; }
    const Demonstration &demonstration(StreamRef ref) const { return demonstrations[ref.demo]; }
    std::vector<StreamRef> allStreams() const;
    std::vector<StreamRef> streamsInSplit(const QString &split) const;
    QStringList splitNames() const; // sorted

    // One message per demonstration whose streams are not all in the same splits.
    QStringList splitLeaks() const;

    // annotations/<stream>.json: the editable annotation document of a stream.
    QString annotationPath(StreamRef ref) const;
    // When an annotation document exists, its state: Done, Approved, else Draft (in progress, or
    // a file that cannot be read); GroundTruth when only a label file does.
    AnnotationStatus annotationStatus(StreamRef ref) const;

    Expected<FrameLabels> loadLabels(StreamRef ref) const;
    Expected<FloatMatrix> loadFeatures(StreamRef ref) const;
};

} // namespace xtas
