#pragma once
// WorkbenchSettings: the user's preferences, stored with QSettings (per user, never in a dataset
// or project file): the VLM server (endpoint, model, answer options; the API key is NOT here: it
// stays in XTAS_VLM_API_KEY or the system's secret store), torch threads, autosave interval,
// interface language, and the last model bundle used.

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

    static WorkbenchSettings load(QSettings &settings);
    void save(QSettings &settings) const;
    bool operator==(const WorkbenchSettings &o) const;

    // The languages the workbench ships: code -> name in that language.
    static QList<std::pair<QString, QString>> languages();
};

} // namespace xtas
