#pragma once
// ReviewQueue: what a reviewer has to decide about one stream or a whole split: first the mistakes
// the detector found (confirm, dismiss or edit the span), then the flagged segments, most
// uncertain first (larger mean conformal set, then lower mean confidence), each with its set
// members, the VLM's suggestion and raw answer when there is one, and the reviewer's decision.
// Decisions are kept per dataset in annotations/review.json (atomically), so a review can stop
// and go on later.

#include "review/streamoverlay.h"
#include "common/expected.h"
#include "intent/mistake.h"
#include "vlm/acceptance.h"

#include <QHash>
#include <QJsonObject>
#include <QStringList>

#include <vector>

namespace xtas {

// For a mistake: Accepted = confirmed, Rejected = dismissed, Edited = confirmed with another span.
enum class ReviewDecision { Pending, Accepted, Rejected, Relabelled, Edited };
QString reviewDecisionName(ReviewDecision d);

enum class ReviewKind { Segment, Mistake };

struct ReviewItem {
    ReviewKind kind = ReviewKind::Segment;
    Mistake mistake;              // a Mistake item: the detection, in stream frames
    QString stream;
    Segment segment;              // stream frames, with the predicted label
    double meanConfidence = 0;
    double meanSetSize = 0;       // 0 when the stream has no sets
    bool lowConfidence = false;
    bool tooShort = false;
    std::vector<std::pair<int, double>> setMembers; // label, mean probability over the segment; most probable first
    int suggested = -1;           // the VLM's label, -1 when none (yet)
    QString answer;               // raw VLM answer
    bool ruleAccepted = false;    // the acceptance rule of `xtas vlm` kept it
    ReviewDecision decision = ReviewDecision::Pending;
    int finalLabel = -1;          // the label written into the ground truth (accept / relabel)

    QString key() const; // "stream:start-end", a mistake "stream:mistake-type-start-end"
};

class ReviewQueue {
public:
    // Items for `streams`: their detected mistakes (in the order raised), then the flagged segments
    // of those with an overlay, most uncertain first.
    static ReviewQueue build(const QHash<QString, StreamOverlay> &overlays, const QStringList &streams,
                             const QHash<QString, std::vector<Mistake>> &mistakes = {});

    std::vector<ReviewItem> &items() { return m_items; }
    const std::vector<ReviewItem> &items() const { return m_items; }
    int pendingCount() const;
    int indexOf(const QString &key) const;
    // Sets the decision of item `key`, whether it is in this queue or only in the loaded file.
    void setDecision(const QString &key, ReviewDecision decision, int finalLabel, const Vocabulary &vocabulary);

    // Decisions, keyed by item: merged into the items that still exist.
    QJsonObject decisionsJson(const Vocabulary &vocabulary) const;
    void applyDecisions(const QJsonObject &json, const Vocabulary &vocabulary);
    Expected<void> saveDecisions(const QString &path, const Vocabulary &vocabulary) const;
    Expected<void> loadDecisions(const QString &path, const Vocabulary &vocabulary);

    // Writes `changes` (key -> decision and final label; pending removes the entry) into the
    // decisions file at `path`, keeping every other entry. Written when the annotations the
    // decisions belong to are saved, so the two never disagree on disk.
    using DecisionChanges = QHash<QString, std::pair<ReviewDecision, int>>;
    static Expected<void> updateDecisionsFile(const QString &path, const Vocabulary &vocabulary, const DecisionChanges &changes);
    // The stream of an item key ("stream:start-end").
    static QString streamOfKey(const QString &key);

private:
    std::vector<ReviewItem> m_items;
    QJsonObject m_other; // decisions of items not in this queue (other streams): kept on save
};

} // namespace xtas
