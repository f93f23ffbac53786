#include "review/reviewqueue.h"

#include "common/atomicfile.h"
#include "common/textio.h"

#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>

#include <algorithm>

namespace xtas {

QString reviewDecisionName(ReviewDecision d)
{
    switch (d) {
    case ReviewDecision::Pending: return QStringLiteral("pending");
    case ReviewDecision::Accepted: return QStringLiteral("accepted");
    case ReviewDecision::Rejected: return QStringLiteral("rejected");
    case ReviewDecision::Relabelled: return QStringLiteral("relabelled");
    case ReviewDecision::Edited: return QStringLiteral("edited");
    }
    return {};
}

QString ReviewItem::key() const
{
    if (kind == ReviewKind::Mistake)
        return QStringLiteral("%1:mistake-%2-%3-%4").arg(stream, mistake.type).arg(mistake.start).arg(mistake.end);
    return QStringLiteral("%1:%2-%3").arg(stream).arg(segment.start).arg(segment.end);
}

ReviewQueue ReviewQueue::build(const QHash<QString, StreamOverlay> &overlays, const QStringList &streams,
                               const QHash<QString, std::vector<Mistake>> &mistakes)
{
    ReviewQueue q;
    std::vector<ReviewItem> found;
    for (const QString &name : streams)
        for (const Mistake &m : mistakes.value(name)) {
            ReviewItem item;
            item.kind = ReviewKind::Mistake;
            item.mistake = m;
            item.stream = name;
            item.segment = {m.start, m.end, kUnlabelled};
            item.meanConfidence = m.score;
            found.push_back(std::move(item));
        }
    for (const QString &name : streams) {
        const auto it = overlays.constFind(name);
        if (it == overlays.constEnd())
            continue;
        const StreamOverlay &o = *it;
        for (const FlaggedSegment &f : o.flags) {
            ReviewItem item;
            item.stream = name;
            item.segment = f.segment;
            item.meanConfidence = f.meanConfidence;
            item.lowConfidence = f.lowConfidence;
            item.tooShort = f.tooShort;
            const int n = f.segment.length();
            if (!o.setSize.empty()) {
                double sum = 0;
                for (int t = f.segment.start; t < f.segment.end; ++t)
                    sum += o.setSize[std::size_t(t)];
                item.meanSetSize = sum / n;
            }
            // Members of the set anywhere in the segment, by mean probability over it.
            if (o.sets) {
                for (int c = 0; c < o.sets->rows; ++c) {
                    bool member = false;
                    double p = 0;
                    for (int t = f.segment.start; t < f.segment.end; ++t) {
                        member = member || o.sets->at(c, t);
                        p += std::max(0.0f, o.probability(c, t));
                    }
                    if (member)
                        item.setMembers.emplace_back(c, o.probabilities.empty() ? -1.0 : p / n);
                }
                std::stable_sort(item.setMembers.begin(), item.setMembers.end(), [](const auto &a, const auto &b) { return a.second > b.second; });
            }
            for (const VlmSuggestionView &v : o.suggestions)
                if (v.segment.start == f.segment.start && v.segment.end == f.segment.end) {
                    item.suggested = v.suggested;
                    item.answer = v.answer;
                    item.ruleAccepted = v.accepted;
                }
            q.m_items.push_back(std::move(item));
        }
    }
    std::stable_sort(q.m_items.begin(), q.m_items.end(), [](const ReviewItem &a, const ReviewItem &b) {
        if (a.meanSetSize != b.meanSetSize)
            return a.meanSetSize > b.meanSetSize;
        return a.meanConfidence < b.meanConfidence;
    });
    q.m_items.insert(q.m_items.begin(), found.begin(), found.end());
    return q;
}

int ReviewQueue::pendingCount() const
{
    return int(std::count_if(m_items.begin(), m_items.end(), [](const ReviewItem &i) { return i.decision == ReviewDecision::Pending; }));
}

int ReviewQueue::indexOf(const QString &key) const
{
    for (int i = 0; i < int(m_items.size()); ++i)
        if (m_items[std::size_t(i)].key() == key)
            return i;
    return -1;
}

void ReviewQueue::setDecision(const QString &key, ReviewDecision decision, int finalLabel, const Vocabulary &vocabulary)
{
    if (const int i = indexOf(key); i >= 0) {
        m_items[std::size_t(i)].decision = decision;
        m_items[std::size_t(i)].finalLabel = decision == ReviewDecision::Pending ? -1 : finalLabel;
        return;
    }
    if (decision == ReviewDecision::Pending) {
        m_other.remove(key);
        return;
    }
    QJsonObject o{{QStringLiteral("decision"), reviewDecisionName(decision)}};
    if (finalLabel >= 0)
        o.insert(QStringLiteral("label"), vocabulary.name(finalLabel));
    m_other.insert(key, o);
}

QJsonObject ReviewQueue::decisionsJson(const Vocabulary &vocabulary) const
{
    QJsonObject decisions = m_other;
    for (const ReviewItem &i : m_items) {
        if (i.decision == ReviewDecision::Pending) {
            decisions.remove(i.key());
            continue;
        }
        QJsonObject o{{QStringLiteral("decision"), reviewDecisionName(i.decision)}};
        if (i.finalLabel >= 0)
            o.insert(QStringLiteral("label"), vocabulary.name(i.finalLabel));
        decisions.insert(i.key(), o);
    }
    return QJsonObject{{QStringLiteral("schema"), QStringLiteral("xtas-review")}, {QStringLiteral("schema_version"), 1},
                       {QStringLiteral("decisions"), decisions}};
}

void ReviewQueue::applyDecisions(const QJsonObject &json, const Vocabulary &vocabulary)
{
    m_other = json.value(QStringLiteral("decisions")).toObject();
    for (ReviewItem &i : m_items) {
        const QJsonObject o = m_other.value(i.key()).toObject();
        if (o.isEmpty())
            continue;
        const QString d = o.value(QStringLiteral("decision")).toString();
        i.decision = d == QLatin1String("accepted") ? ReviewDecision::Accepted
                     : d == QLatin1String("rejected") ? ReviewDecision::Rejected
                     : d == QLatin1String("relabelled") ? ReviewDecision::Relabelled
                     : d == QLatin1String("edited") ? ReviewDecision::Edited : ReviewDecision::Pending;
        i.finalLabel = vocabulary.id(o.value(QStringLiteral("label")).toString());
        m_other.remove(i.key());
    }
}

Expected<void> ReviewQueue::saveDecisions(const QString &path, const Vocabulary &vocabulary) const
{
    return writeFileAtomically(path, QJsonDocument(decisionsJson(vocabulary)).toJson(QJsonDocument::Indented));
}

Expected<void> ReviewQueue::loadDecisions(const QString &path, const Vocabulary &vocabulary)
{
    if (!QFileInfo::exists(path))
        return {};
    Expected<QByteArray> bytes = readWholeFile(path);
    if (!bytes)
        return makeError(bytes.error());
    QJsonParseError error;
    const QJsonDocument doc = QJsonDocument::fromJson(*bytes, &error);
    if (error.error != QJsonParseError::NoError)
        return makeError(QStringLiteral("%1: invalid JSON at byte %2: %3").arg(path).arg(error.offset).arg(error.errorString()));
    if (doc.object().value(QStringLiteral("schema")).toString() != QLatin1String("xtas-review"))
        return makeError(QStringLiteral("%1: not an XTAS review file").arg(path));
    applyDecisions(doc.object(), vocabulary);
    return {};
}

QString ReviewQueue::streamOfKey(const QString &key) { return key.left(key.lastIndexOf(QLatin1Char(':'))); }

Expected<void> ReviewQueue::updateDecisionsFile(const QString &path, const Vocabulary &vocabulary, const DecisionChanges &changes)
{
    ReviewQueue file; // no items: everything in the file is kept as it is
    if (auto ok = file.loadDecisions(path, vocabulary); !ok)
        return ok;
    for (auto it = changes.constBegin(); it != changes.constEnd(); ++it)
        file.setDecision(it.key(), it->first, it->second, vocabulary);
    return file.saveDecisions(path, vocabulary);
}

} // namespace xtas
