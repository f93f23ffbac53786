#pragma once
// Scoring a folder of predictions against a folder of ground truth, the way MS-TCN's eval.py
// does: every prediction file (`x` or `x.txt`, either MS-TCN form) against the ground-truth
// file of the same name.

#include "common/expected.h"
#include "data/vocabulary.h"
#include "eval/metrics.h"

#include <QString>
#include <QStringList>

#include <vector>

namespace xtas {

struct FolderScoringOptions {
    QString groundTruthDir;
    QString predictionDir;
    QString mappingFile;     // empty: <groundTruthDir>/../mapping.txt
    QStringList background;  // label names excluded from Edit and F1
    QString bundleFile;      // empty: every prediction file in predictionDir
};

struct VideoScore {
    QString name;
    SegmentationScores scores; // of this video alone
};

struct FolderScores {
    SegmentationScores total;
    std::vector<VideoScore> videos;
};

// Errors name the file: a missing ground-truth file, an unknown label (file:line), a
// prediction shorter than its ground truth, an empty folder, a background label not in the mapping.
Expected<FolderScores> scoreFolders(const FolderScoringOptions &options);

} // namespace xtas
