#pragma once
// The questions asked about a flagged segment. Short segments (< 20 frames) are about a boundary:
// absorb into the action BEFORE, the action AFTER, or KEEP. Longer ones classify over every class
// name with the model's own label withheld, so the VLM is not anchored on it. Both ask for the
// fixed answer form "ACTION: <label>".

#include "vlm/contextwindow.h"

#include <QString>
#include <QStringList>

namespace xtas {

enum class QueryMode { Boundary, Classify };

inline constexpr int kBoundaryModeMaxLength = 20; // frames

QueryMode queryModeFor(const Segment &flagged);

// The frame captions, in order ("Frame 1 (BEFORE)", ...), that go beside the images.
QStringList frameCaptions(const ContextWindow &window);

// Boundary question: the labels of the neighbouring segments are named; `before`/`after` may be
// empty at the start/end of a stream.
QString boundaryPrompt(const ContextWindow &window, const QString &before, const QString &after);
// Classification over all classes (display names with their labels); the current label is not shown.
QString classifyPrompt(const ContextWindow &window, const QStringList &classNames, const QString &taskDescription);

} // namespace xtas
