#pragma once
// TrainingCurves: live loss and accuracy curves of a training job (per epoch, from `xtas train`'s
// progress lines): loss on the left axis, train/validation accuracy (%) on the right, with a
// legend.

#include "jobs/processjob.h"

#include <QColor>
#include <QWidget>

#include <functional>
#include <optional>

namespace xtas {

class TrainingCurves : public QWidget {
    Q_OBJECT
public:
    explicit TrainingCurves(QWidget *parent = nullptr);
    void setHistory(const std::vector<TrainEpochLine> &history, int epochs);
    int pointCount() const { return int(m_history.size()); }
    QSize sizeHint() const override { return QSize(360, 180); }
    // The curves' names in the legend, in order (empty before the first epoch).
    QStringList legendEntries() const;

protected:
    void paintEvent(QPaintEvent *event) override;

private:
    struct Series {
        QString name;
        QColor color;
        bool accuracy; // right axis (%), else the loss axis
        std::function<std::optional<double>(const TrainEpochLine &)> value;
    };
    std::vector<Series> series() const;

    std::vector<TrainEpochLine> m_history;
    int m_epochs = 0;
};

} // namespace xtas
