#pragma once
// ELAN's annotation format (EAF 3.0): writing label tracks as tiers of one .eaf file, and reading
// a tier back. Elements are written in the order the EAF 3.0 schema requires (HEADER,
// TIME_ORDER, TIER, LINGUISTIC_TYPE, LANGUAGE, CONTROLLED_VOCABULARY); times are integer
// milliseconds from frames through the stream's fps (docs/interchange.md).

#include "common/expected.h"
#include "data/dataset.h"
#include "data/vocabulary.h"
#include "interchange/labeltrack.h"

#include <QByteArray>
#include <QDateTime>
#include <QString>

#include <vector>

namespace xtas {

struct EafExport {
    QString author;
    QDateTime date;             // UTC
    QString mediaUrl;           // file:// URL of the video; empty: no MEDIA_DESCRIPTOR
    QString relativeMediaUrl;   // the video relative to the .eaf file, e.g. "./videos/x.mp4"
    Rational fps;
    Vocabulary vocabulary;      // the controlled vocabulary of the class tiers
    std::vector<LabelTrack> classTiers; // labels are classes (ground truth, predictions)
    std::vector<LabelTrack> noteTiers;  // free text (VLM suggestions, mistakes)
};

QByteArray writeEaf(const EafExport &eaf);

struct EafAnnotation {
    QString id;
    qint64 startMs = 0;
    qint64 endMs = 0;
    QString value;
};

struct EafTier {
    QString id;
    std::vector<EafAnnotation> annotations; // sorted by start
    bool references = false; // a child tier of reference annotations (no times of its own)
};

// Every tier of an .eaf file. Errors name the file and the line: not an EAF file,
// time units other than milliseconds, an annotation whose time slot is missing or has no time,
// one that ends before it starts.
Expected<std::vector<EafTier>> parseEaf(const QByteArray &xml, const QString &fileName);

// Tier `tierId` as frames of a stream at `fps`; an unknown tier is an error listing the tiers.
Expected<LabelTrack> eafTierTrack(const std::vector<EafTier> &tiers, const QString &tierId, const Rational &fps,
                                  const QString &fileName);

} // namespace xtas
