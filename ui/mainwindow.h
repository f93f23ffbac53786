#pragma once
// MainWindow: the workbench's first window: open a dataset folder (dataset.json or an MS-TCN
// layout) and browse its demonstrations by domain and split; the selected stream's files and
// properties show beside the tree, with a synchronised still of every view of its demonstration.

#include "data/dataset.h"

#include <QMainWindow>

class QLabel;
class QTreeView;
class QTextBrowser;

namespace xtas {

class DatasetTreeModel;

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(QString sampleFolder, QWidget *parent = nullptr);

    // Opens `folder`; on failure shows the error (unless `quiet`) and keeps the current dataset.
    bool openDataset(const QString &folder, QString *error = nullptr, bool quiet = false);
    const Dataset &dataset() const { return m_dataset; }
    bool selectStream(const QString &name);
    QTreeView *browser() const { return m_tree; }

private:
    void openDialog();
    void showSelection();
    void showPreview(const Demonstration &demo, const QString &current);
    void createActions();

    QString m_sampleFolder;
    Dataset m_dataset;
    DatasetTreeModel *m_model = nullptr;
    QTreeView *m_tree = nullptr;
    QTextBrowser *m_details = nullptr;
    QLabel *m_preview = nullptr;
    QLabel *m_status = nullptr;
};

} // namespace xtas
