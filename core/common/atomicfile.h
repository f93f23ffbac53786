#pragma once
// Atomic file writes: the data goes to a temporary file beside the target which is renamed over
// it only when everything was written, so a crash or a full disk never leaves a half file.

#include "common/expected.h"

#include <QByteArray>
#include <QString>

namespace xtas {

Expected<void> writeFileAtomically(const QString &path, const QByteArray &data);
// Creates the parent folder of `path` when missing.
Expected<void> ensureParentDir(const QString &path);

} // namespace xtas
