#include "trainingcurves.h"

#include <QPainter>
#include <QPainterPath>

#include <algorithm>

namespace xtas {

TrainingCurves::TrainingCurves(QWidget *parent) : QWidget(parent)
{
    setMinimumHeight(120);
    setAccessibleName(tr("Training curves"));
}

void TrainingCurves::setHistory(const std::vector<TrainEpochLine> &history, int epochs)
{
    m_history = history;
    m_epochs = epochs;
    update();
}

std::vector<TrainingCurves::Series> TrainingCurves::series() const
{
    // Validation curves only when the run validates (xtas train --val).
    const bool validated = std::any_of(m_history.begin(), m_history.end(), [](const TrainEpochLine &e) { return e.valAccuracy || e.valLoss; });
    std::vector<Series> out{{tr("loss"), QColor(200, 60, 40), false, [](const TrainEpochLine &e) { return std::optional<double>(e.loss); }}};
    if (validated)
        out.push_back({tr("val loss"), QColor(230, 140, 40), false, [](const TrainEpochLine &e) { return e.valLoss; }});
    out.push_back({tr("train acc"), QColor(40, 110, 200), true, [](const TrainEpochLine &e) { return std::optional<double>(e.trainAccuracy); }});
    if (validated)
        out.push_back({tr("val acc"), QColor(40, 160, 90), true, [](const TrainEpochLine &e) { return e.valAccuracy; }});
    return out;
}

QStringList TrainingCurves::legendEntries() const
{
    QStringList names;
    if (!m_history.empty())
        for (const Series &s : series())
            names << s.name;
    return names;
}

void TrainingCurves::paintEvent(QPaintEvent *)
{
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    p.fillRect(rect(), palette().color(QPalette::Base));
    const QRect plot = rect().adjusted(44, 10, -40, -22);
    p.setPen(palette().color(QPalette::Mid));
    p.drawRect(plot);
    if (m_history.empty()) {
        p.setPen(palette().color(QPalette::PlaceholderText));
        p.drawText(plot, Qt::AlignCenter, tr("Loss and accuracy appear here after the first epoch."));
        return;
    }
    const int epochs = std::max({m_epochs, m_history.back().epoch, 2});
    double maxLoss = 0;
    for (const TrainEpochLine &e : m_history)
        maxLoss = std::max({maxLoss, e.loss, e.valLoss.value_or(0.0)});
    maxLoss = std::max(maxLoss * 1.05, 1e-6);
    const auto x = [&](int epoch) { return plot.left() + double(epoch - 1) / double(epochs - 1) * plot.width(); };
    const auto yLoss = [&](double v) { return plot.bottom() - v / maxLoss * plot.height(); };
    const auto yAcc = [&](double v) { return plot.bottom() - v / 100.0 * plot.height(); };
    const auto curve = [&](const QColor &color, auto value) {
        QPainterPath path;
        bool started = false;
        for (const TrainEpochLine &e : m_history) {
            const std::optional<double> v = value(e);
            if (!v)
                continue;
            const QPointF pt(x(e.epoch), *v);
            started ? path.lineTo(pt) : path.moveTo(pt);
            started = true;
        }
        p.setPen(QPen(color, 1.6));
        p.drawPath(path);
    };
    const std::vector<Series> drawn = series();
    for (const Series &c : drawn)
        curve(c.color, [&](const TrainEpochLine &e) {
            const std::optional<double> v = c.value(e);
            return v ? std::optional<double>(c.accuracy ? yAcc(*v) : yLoss(*v)) : std::nullopt;
        });
    // The legend: a line in each curve's colour and its name, along the bottom of the plot.
    const QFontMetrics fm(font());
    int lx = plot.left() + 6;
    const int ly = plot.bottom() - fm.height() / 2 - 4;
    int legendWidth = 0;
    for (const Series &c : drawn)
        legendWidth += 18 + fm.horizontalAdvance(c.name) + 12;
    QColor behind = palette().color(QPalette::Base);
    behind.setAlpha(210); // the curves stay visible under it, the names readable
    p.fillRect(QRect(lx - 4, ly - fm.height() / 2 - 2, legendWidth, fm.height() + 4), behind);
    for (const Series &c : drawn) {
        p.setPen(QPen(c.color, 2));
        p.drawLine(QPointF(lx, ly), QPointF(lx + 14, ly));
        p.setPen(palette().color(QPalette::WindowText));
        p.drawText(QPoint(lx + 18, ly + fm.ascent() / 2 - 1), c.name);
        lx += 18 + fm.horizontalAdvance(c.name) + 12;
    }
    p.setPen(palette().color(QPalette::WindowText));
    p.drawText(QRect(0, plot.top() - 6, 40, 14), Qt::AlignRight, QString::number(maxLoss, 'g', 3));
    p.drawText(QRect(0, plot.bottom() - 8, 40, 14), Qt::AlignRight, QStringLiteral("0"));
    p.drawText(QRect(plot.right() + 4, plot.top() - 6, 40, 14), Qt::AlignLeft, QStringLiteral("100%"));
    p.drawText(QRect(plot.left(), plot.bottom() + 4, plot.width(), 16), Qt::AlignLeft, tr("epoch 1"));
    p.drawText(QRect(plot.left(), plot.bottom() + 4, plot.width(), 16), Qt::AlignRight, tr("epoch %1").arg(epochs));
    const TrainEpochLine &last = m_history.back();
    QString legend = tr("loss %1  train acc %2%").arg(last.loss, 0, 'f', 3).arg(last.trainAccuracy, 0, 'f', 1);
    if (last.valAccuracy)
        legend += tr("  val acc %1%").arg(*last.valAccuracy, 0, 'f', 1);
    p.drawText(plot.adjusted(6, 4, -6, 0), Qt::AlignTop | Qt::AlignHCenter, legend);
}

} // namespace xtas
