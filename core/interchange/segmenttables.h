#pragma once
// Two plain exchange formats for one label track:
// - CSV, header `start_frame,end_frame,label`, one row per span, frames 0-based with the end
//   exclusive (the project's own convention);
// - Label Studio's video TimelineLabels (its JSON export: a list of tasks, each with annotations
//   whose results hold {"value": {"ranges": [{"start", "end"}], "timelinelabels": [label]}}).
//   Label Studio numbers video frames from 1 and a range includes its end frame, so the span
//   [s, e) is the range {s + 1, e} (docs/interchange.md).

#include "common/expected.h"
#include "interchange/labeltrack.h"

#include <QByteArray>
#include <QString>
#include <QStringList>

namespace xtas {

QByteArray writeTrackCsv(const LabelTrack &track);
// Errors name the file and the line: a header without the three columns, a frame that is not a
// whole number >= 0, an end before its start.
Expected<LabelTrack> parseTrackCsv(const QByteArray &text, const QString &fileName);

// One task for `videoUrl` whose single annotation holds the track, as Label Studio imports it
// (pre-annotated tasks); `fromName` / `toName` name the labeling config's TimelineLabels and
// Video tags.
QByteArray writeLabelStudioTasks(const LabelTrack &track, const QString &videoUrl, const QString &fromName = QStringLiteral("actions"),
                                 const QString &toName = QStringLiteral("video"));

struct LabelStudioChoice {
    int task = -1;       // index into the exported tasks; -1: the only one with results, else the one `media` names
    int annotation = -1; // index into the task's annotations; -1: the only one not cancelled
    QStringList media;   // names the stream goes by (its video's file name, its own name): a project
                         // export holds a task per video, and the one whose data names the stream is meant
};

// The TimelineLabels results of one annotation of one task. The file may be Label Studio's export
// (a list of tasks), one task, one annotation ({"result": [...]}) or a bare result list. Errors
// name the file and the JSON path; several candidates without a choice are an error listing them.
Expected<LabelTrack> parseLabelStudio(const QByteArray &json, const QString &fileName, const LabelStudioChoice &choice = {});

} // namespace xtas
