#pragma once
// TrainingCurves: live loss and accuracy curves of a training job (per epoch, from `xtas train`'s
// progress lines): loss on the left axis, train/validation accuracy (%) on the right.

#include "jobs/processjob.h"

#include <QWidget>

namespace xtas {

class TrainingCurves : public QWidget {
    Q_OBJECT
public:
    explicit TrainingCurves(QWidget *parent = nullptr);
    void setHistory(const std::vector<TrainEpochLine> &history, int epochs);
    int pointCount() const { return int(m_history.size()); }
    QSize sizeHint() const override { return QSize(360, 180); }

protected:
    void paintEvent(QPaintEvent *event) override;

private:
    std::vector<TrainEpochLine> m_history;
    int m_epochs = 0;
};

} // namespace xtas
