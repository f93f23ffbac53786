#include "vlm/prompts.h"

namespace xtas {

QueryMode queryModeFor(const Segment &flagged)
{
    return flagged.length() < kBoundaryModeMaxLength ? QueryMode::Boundary : QueryMode::Classify;
}

QStringList frameCaptions(const ContextWindow &window)
{
    QStringList out;
    for (std::size_t i = 0; i < window.frames.size(); ++i) {
        const ContextPart p = window.frames[i].part;
        out.append(QStringLiteral("Frame %1 (%2)").arg(i + 1).arg(p == ContextPart::Before ? QStringLiteral("BEFORE")
                                                                 : p == ContextPart::After ? QStringLiteral("AFTER")
                                                                                           : QStringLiteral("FLAGGED")));
    }
    return out;
}

QString boundaryPrompt(const ContextWindow &window, const QString &before, const QString &after)
{
    QString options;
    if (!before.isEmpty())
        options += QStringLiteral("- %1 (the action BEFORE continues through the flagged frames)\n").arg(before);
    if (!after.isEmpty())
        options += QStringLiteral("- %1 (the action AFTER starts earlier)\n").arg(after);
    options += QStringLiteral("- KEEP (the flagged frames are a separate, short action)\n");
    return QStringLiteral("You are checking the frame-by-frame labels of a robot assembly video (toy car).\n"
                          "The images are frames in time order: %1.\n"
                          "The FLAGGED frames are a very short segment between two actions. Which is right?\n%2"
                          "Answer with exactly one line: ACTION: <label>")
        .arg(frameCaptions(window).join(QStringLiteral(", ")), options);
}

QString classifyPrompt(const ContextWindow &window, const QStringList &classNames, const QString &taskDescription)
{
    return QStringLiteral("You are labelling a video of %1.\n"
                          "The images are frames in time order: %2.\n"
                          "Which action is performed during the FLAGGED frames? Choose one of:\n%3\n"
                          "Answer with exactly one line: ACTION: <label>")
        .arg(taskDescription, frameCaptions(window).join(QStringLiteral(", ")), classNames.join(QStringLiteral(", ")));
}

} // namespace xtas
