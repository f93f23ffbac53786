#include "vlm/answerparser.h"

#include <QRegularExpression>

namespace xtas {

QString normaliseLabelText(const QString &text)
{
    QString out;
    bool gap = false;
    for (const QChar ch : text.toLower()) {
        if (ch.isLetterOrNumber()) {
            if (gap && !out.isEmpty())
                out += QLatin1Char('_');
            out += ch;
            gap = false;
        } else {
            gap = true; // spaces, underscores, hyphens, quotes, punctuation separate words
        }
    }
    return out;
}

ParsedAnswer parseActionAnswer(const QString &answer, const QStringList &candidates, bool allowKeep)
{
    ParsedAnswer out;
    out.raw = answer;
    // The last "ACTION:" wins: models sometimes repeat the instruction before answering.
    static const QRegularExpression marker(QStringLiteral("action\\s*[:=]"), QRegularExpression::CaseInsensitiveOption);
    qsizetype at = -1, length = 0;
    for (auto it = marker.globalMatch(answer); it.hasNext();) {
        const QRegularExpressionMatch m = it.next();
        at = m.capturedStart();
        length = m.capturedLength();
    }
    if (at < 0)
        return out;
    QString rest = answer.mid(at + length);
    const qsizetype newline = rest.indexOf(QLatin1Char('\n'), rest.trimmed().isEmpty() ? 0 : 1);
    if (newline > 0 && !rest.left(newline).trimmed().isEmpty())
        rest = rest.left(newline);
    const QString said = normaliseLabelText(rest);
    if (said.isEmpty())
        return out;
    // The longest candidate the answer starts with, on a word boundary ("pick_wheel" must not
    // match "pick_wheelbase"; "insert_bolt_now" matches "insert_bolt").
    int best = -1;
    qsizetype bestLength = 0;
    for (int i = 0; i < candidates.size(); ++i) {
        const QString c = normaliseLabelText(candidates[i]);
        if (c.isEmpty() || !said.startsWith(c))
            continue;
        if (said.size() > c.size() && said[c.size()] != QLatin1Char('_'))
            continue;
        if (c.size() > bestLength) {
            best = i;
            bestLength = c.size();
        }
    }
    if (best >= 0) {
        out.kind = ParsedAnswer::Kind::Label;
        out.candidate = best;
    } else if (allowKeep && (said == QLatin1String("keep") || said.startsWith(QLatin1String("keep_")))) {
        out.kind = ParsedAnswer::Kind::Keep;
    }
    return out;
}

} // namespace xtas
