#pragma once
// Reading whole files and splitting text into lines the way the MS-TCN tools write them, while
// remembering the quirks (CRLF endings, a missing final newline) so validators can report them.

#include "common/expected.h"

#include <QByteArray>
#include <QString>

#include <vector>

namespace xtas {

// The whole file; errors say whether it is missing or unreadable.
Expected<QByteArray> readWholeFile(const QString &path);

struct TextLines {
    std::vector<QByteArray> lines; // without their line endings
    bool trailingNewline = true;   // false when the last line has no '\n' (MS-TCN drops it)
    bool crlf = false;             // some line ended in "\r\n"
};

// Lines separated by '\n' (a trailing '\r' is removed). A final '\n' ends the last line; it does
// not start an empty one. Empty input gives no lines.
TextLines splitLines(const QByteArray &text);

} // namespace xtas
