#pragma once
// Reading a VLM's answer. The prompts ask for "ACTION: <label>"; models add case changes, spaces
// for underscores, quotes, markdown, punctuation and explanations. Anything that names no valid
// candidate is "no suggestion", kept with the raw answer, never an error.

#include <QString>
#include <QStringList>

namespace xtas {

struct ParsedAnswer {
    enum class Kind { Label, Keep, None };
    Kind kind = Kind::None;
    int candidate = -1; // index into the candidates when kind == Label
    QString raw;
};

// `candidates` are class names such as "pick_wheel"; with `allowKeep`, "ACTION: KEEP" is accepted.
ParsedAnswer parseActionAnswer(const QString &answer, const QStringList &candidates, bool allowKeep);

// "Pick Wheel", "pick-wheel", "`pick_wheel`" -> "pick_wheel".
QString normaliseLabelText(const QString &text);

} // namespace xtas
