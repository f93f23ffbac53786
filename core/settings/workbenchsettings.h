#pragma once
// WorkbenchSettings: the user's preferences, stored with QSettings (per user, never in a dataset
// or project file): the VLM server (endpoint, model, answer options; the API key is NOT here: it
// stays in XTAS_VLM_API_KEY or the system's secret store), torch threads, autosave interval,
// interface language, the annotator's name, the last model bundle used, the recently opened
// datasets and where the last session stopped (stream and frame), to pick up from there.

#include "vlm/vlmclient.h"

#include <QSettings>
#include <QString>

namespace xtas {

struct WorkbenchSettings {
    VlmOptions vlm;                 // endpoint, model, maxTokens, temperature, timeoutMs
    int threads = 0;                // 0: all cores
    int autosaveSeconds = 60;       // 0: autosave off
    QString language;               // "" (system), "en", "de", "zh_CN"
    QString modelBundle;            // last bundle chosen for inference
    QString backbone;               // last TorchScript backbone for feature extraction
    QString annotator;              // the author of edits; "" : the login name
    QStringList recentDatasets;     // most recent first, at most kRecentDatasets
    QString lastStream;             // of recentDatasets.front(), when the window closed
    int lastFrame = 0;              // the playhead then (demonstration frames)
    double lastFramesPerPixel = 0;  // the timeline's zoom then (0: the whole stream in view)
    double lastFirstFrame = 0;      // and its first frame in view

    static constexpr int kRecentDatasets = 8;
    // Puts `folder` first in recentDatasets (once), dropping the oldest beyond the limit.
    void rememberDataset(const QString &folder);
    // The author of edits: the annotator's name, else AnnotationWorkspace::loginName().
    QString author() const;

    static WorkbenchSettings load(QSettings &settings);
    void save(QSettings &settings) const;
    bool operator==(const WorkbenchSettings &o) const;

    // The languages the workbench ships: code -> name in that language.
    static QList<std::pair<QString, QString>> languages();
};

} // namespace xtas
