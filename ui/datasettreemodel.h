#pragma once
// DatasetTreeModel: the dataset browser's model: domain -> split -> demonstration -> stream, with
// frame counts and annotation status. Read-only; rebuilt when a dataset is opened.

#include "data/dataset.h"

#include <QStandardItemModel>

namespace xtas {

class DatasetTreeModel : public QStandardItemModel {
    Q_OBJECT
public:
    enum Column { NameColumn, FramesColumn, StatusColumn, ColumnCount };
    enum Role { StreamNameRole = Qt::UserRole + 1, DemonstrationRole };

    explicit DatasetTreeModel(QObject *parent = nullptr);
    void setDataset(const Dataset &dataset);
    // Rewrites the status cell of stream `name` (after a save, or "modified" while unsaved);
    // false when there is no such stream.
    bool setStreamStatus(const QString &name, const QString &status, bool modified);

    static QString statusText(AnnotationStatus status);
    // Every cell's tooltip is its whole text: a narrow browser elides names and states.
    QVariant data(const QModelIndex &index, int role = Qt::DisplayRole) const override;
};

} // namespace xtas
