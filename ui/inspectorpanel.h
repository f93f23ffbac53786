#pragma once
// InspectorPanel: what is under the playhead (the ground-truth segment with its provenance, each
// view's prediction, confidence and conformal set members with probabilities) above the list of
// the ground-truth segments. It only reads; a click on a row, or moving to it with the keys, asks to
// seek there (the window's edit keys then act on that segment).

#include <QWidget>

class QLabel;
class QTableView;

namespace xtas {

class SegmentTrackModel;

class InspectorPanel : public QWidget {
    Q_OBJECT
public:
    explicit InspectorPanel(QWidget *parent = nullptr);
    void setModel(SegmentTrackModel *model);
    void setSummary(const QString &html);
    QString summaryText() const;
    void setCurrentRow(int row);
    QTableView *table() const { return m_table; }

Q_SIGNALS:
    void rowActivated(int row);

private:
    QLabel *m_summary;
    QTableView *m_table;
    bool m_settingRow = false;
};

} // namespace xtas
