#pragma once
// "1 epoch", "2 epochs": a count with its noun for messages and reports (English only: translated
// strings use Qt's %n plurals instead).

#include <QString>

namespace xtas {

inline QString counted(qint64 n, const QString &singular, const QString &plural)
{
    return QStringLiteral("%1 %2").arg(n).arg(n == 1 ? singular : plural);
}

// The plural made by adding "s" ("epoch" -> "epochs").
inline QString counted(qint64 n, const QString &singular)
{
    return counted(n, singular, singular + QLatin1Char('s'));
}

} // namespace xtas
