#pragma once
// Agreement between two label folders of the same streams (two annotators, or an annotator and a
// model): frame accuracy, Cohen's kappa over all frames pooled, Edit and F1@{10,25,50} of b
// against a (as `xtas score` computes them), and how each class agrees. Files are read as
// `xtas score` reads them (one label per line or MS-TCN's results form; `x` or `x.txt`), and
// annotation documents (`annotations/<stream>.json`) too, so another annotator's folder of the
// workbench can be compared as it is.

#include "common/expected.h"
#include "data/vocabulary.h"
#include "eval/metrics.h"

#include <QJsonObject>
#include <QString>
#include <QStringList>

#include <array>
#include <map>
#include <optional>
#include <vector>

namespace xtas {

struct ClassAgreement {
    int label = 0;
    qint64 framesA = 0; // frames a gave this label
    qint64 framesB = 0;
    qint64 both = 0;    // frames both gave it
    // 2 x both / (framesA + framesB): the frame-level F1 of the class; 1 when neither used it.
    double dice() const { return framesA + framesB == 0 ? 1.0 : 2.0 * double(both) / double(framesA + framesB); }
};

struct AgreementScores {
    double accuracy = 0;          // x100, frames where b equals a
    std::optional<double> kappa;  // a fraction in [-1, 1]; none when chance agreement is 1 (one class everywhere)
    double edit = 0;              // x100, mean over streams
    std::array<double, 3> f1{};   // x100, at kF1Overlaps, counts summed over streams
    qint64 frames = 0;
    int streams = 0;
    std::vector<ClassAgreement> perClass; // every class, in vocabulary order
    // {"acc", "kappa", "edit", "f1_10", "f1_25", "f1_50", "frames", "per_class": {label: {...}}}
    QJsonObject toJson(const Vocabulary &vocabulary) const;
};

// Counts of label pairs over frames, pooled over streams: what accuracy, kappa and the per-class
// numbers come from. `add` needs equally long sequences (checked by the caller).
class AgreementCounter {
public:
    AgreementCounter(int classes, std::vector<bool> background);
    Expected<void> add(const FrameLabels &a, const FrameLabels &b, const QString &name);
    AgreementScores scores() const;

private:
    int m_classes = 0;
    std::vector<qint64> m_countA, m_countB, m_both;
    qint64 m_frames = 0, m_equal = 0;
    int m_streams = 0;
    MetricAccumulator m_segments;
};

struct AgreementOptions {
    QString dirA;
    QString dirB;
    QString mappingFile;     // empty: beside either folder (../mapping.txt), else the labels met in the files
    QStringList background;  // left out of Edit and F1 only
};

struct StreamAgreement {
    QString name;
    AgreementScores scores;
};

struct Agreement {
    AgreementScores total;
    std::vector<StreamAgreement> streams;
    Vocabulary vocabulary;
    QString mapping;   // the mapping used, or empty
    QStringList notes; // streams only one folder has, a background label no file has
};

// Stream name -> its label file in `dir`: an annotation document x.json, else x.txt, else x (the
// results form); other files (review.json, logits) are not labels.
Expected<std::map<QString, QString>> agreementLabelFiles(const QString &dir);
// Every frame's class in such a file; an annotation document must have every frame labelled.
Expected<FrameLabels> readAgreementLabels(const QString &path, const Vocabulary &vocabulary);

// Errors name the file: unreadable or unknown labels (with a mapping), a stream whose two files
// differ in length, unlabelled frames in an annotation document, folders with no stream in common.
Expected<Agreement> measureAgreement(const AgreementOptions &options);

} // namespace xtas
