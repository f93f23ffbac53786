#pragma once
// MS-TCN split bundles: splits/<split>.bundle lists one "<stream>.txt" per line.

#include "common/expected.h"

#include <QString>
#include <QStringList>

namespace xtas {

// Stream names (".txt" removed), in file order; blank lines are skipped; CRLF accepted.
Expected<QStringList> readSplitBundle(const QString &path);
Expected<void> writeSplitBundle(const QString &path, const QStringList &streams);

} // namespace xtas
