#include "settings/workbenchsettings.h"

#include "annotation/annotationworkspace.h"

namespace xtas {

WorkbenchSettings WorkbenchSettings::load(QSettings &s)
{
    WorkbenchSettings out;
    out.vlm.endpoint = s.value(QStringLiteral("vlm/endpoint")).toString();
    out.vlm.model = s.value(QStringLiteral("vlm/model")).toString();
    out.vlm.maxTokens = std::clamp(s.value(QStringLiteral("vlm/maxTokens"), out.vlm.maxTokens).toInt(), 1, 4096);
    out.vlm.temperature = std::clamp(s.value(QStringLiteral("vlm/temperature"), out.vlm.temperature).toDouble(), 0.0, 2.0);
    out.vlm.timeoutMs = std::clamp(s.value(QStringLiteral("vlm/timeoutMs"), out.vlm.timeoutMs).toInt(), 1000, 3600000);
    out.threads = std::clamp(s.value(QStringLiteral("threads"), 0).toInt(), 0, 1024);
    // A damaged value falls back to the default rather than silently turning autosave off.
    bool ok = false;
    const int autosave = s.value(QStringLiteral("autosaveSeconds"), out.autosaveSeconds).toInt(&ok);
    if (ok && autosave >= 0 && autosave <= 3600)
        out.autosaveSeconds = autosave;
    out.language = s.value(QStringLiteral("language")).toString();
    out.modelBundle = s.value(QStringLiteral("modelBundle")).toString();
    out.backbone = s.value(QStringLiteral("backbone")).toString();
    out.annotator = s.value(QStringLiteral("annotator")).toString().trimmed();
    for (const QString &folder : s.value(QStringLiteral("recentDatasets")).toStringList())
        if (!folder.isEmpty() && !out.recentDatasets.contains(folder) && out.recentDatasets.size() < kRecentDatasets)
            out.recentDatasets << folder;
    out.lastStream = s.value(QStringLiteral("session/stream")).toString();
    out.lastFrame = std::max(0, s.value(QStringLiteral("session/frame"), 0).toInt());
    out.lastFramesPerPixel = std::max(0.0, s.value(QStringLiteral("session/framesPerPixel"), 0.0).toDouble());
    out.lastFirstFrame = std::max(0.0, s.value(QStringLiteral("session/firstFrame"), 0.0).toDouble());
    return out;
}

void WorkbenchSettings::save(QSettings &s) const
{
    s.setValue(QStringLiteral("vlm/endpoint"), vlm.endpoint);
    s.setValue(QStringLiteral("vlm/model"), vlm.model);
    s.setValue(QStringLiteral("vlm/maxTokens"), vlm.maxTokens);
    s.setValue(QStringLiteral("vlm/temperature"), vlm.temperature);
    s.setValue(QStringLiteral("vlm/timeoutMs"), vlm.timeoutMs);
    s.setValue(QStringLiteral("threads"), threads);
    s.setValue(QStringLiteral("autosaveSeconds"), autosaveSeconds);
    s.setValue(QStringLiteral("language"), language);
    s.setValue(QStringLiteral("modelBundle"), modelBundle);
    s.setValue(QStringLiteral("backbone"), backbone);
    s.setValue(QStringLiteral("annotator"), annotator);
    s.setValue(QStringLiteral("recentDatasets"), recentDatasets);
    s.setValue(QStringLiteral("session/stream"), lastStream);
    s.setValue(QStringLiteral("session/frame"), lastFrame);
    s.setValue(QStringLiteral("session/framesPerPixel"), lastFramesPerPixel);
    s.setValue(QStringLiteral("session/firstFrame"), lastFirstFrame);
    s.sync();
}

bool WorkbenchSettings::operator==(const WorkbenchSettings &o) const
{
    return vlm.endpoint == o.vlm.endpoint && vlm.model == o.vlm.model && vlm.maxTokens == o.vlm.maxTokens
           && vlm.temperature == o.vlm.temperature && vlm.timeoutMs == o.vlm.timeoutMs && threads == o.threads
           && autosaveSeconds == o.autosaveSeconds && language == o.language && modelBundle == o.modelBundle && backbone == o.backbone
           && annotator == o.annotator && recentDatasets == o.recentDatasets && lastStream == o.lastStream && lastFrame == o.lastFrame
           && lastFramesPerPixel == o.lastFramesPerPixel && lastFirstFrame == o.lastFirstFrame;
}

void WorkbenchSettings::rememberDataset(const QString &folder)
{
    if (folder.isEmpty())
        return;
    recentDatasets.removeAll(folder);
    recentDatasets.prepend(folder);
    while (recentDatasets.size() > kRecentDatasets)
        recentDatasets.removeLast();
}

QString WorkbenchSettings::author() const
{
    return annotator.isEmpty() ? AnnotationWorkspace::loginName() : annotator;
}

QList<std::pair<QString, QString>> WorkbenchSettings::languages()
{
    return {{QStringLiteral("en"), QStringLiteral("English")},
            {QStringLiteral("de"), QStringLiteral("Deutsch")},
            {QStringLiteral("zh_CN"), QStringLiteral("简体中文")}};
}

} // namespace xtas
