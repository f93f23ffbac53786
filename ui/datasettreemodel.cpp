#include "datasettreemodel.h"

#include <map>

namespace xtas {

DatasetTreeModel::DatasetTreeModel(QObject *parent) : QStandardItemModel(parent)
{
    setHorizontalHeaderLabels({tr("Name"), tr("Frames"), tr("Annotation")});
}

QString DatasetTreeModel::statusText(AnnotationStatus status)
{
    switch (status) {
    case AnnotationStatus::None: return tr("not annotated");
    case AnnotationStatus::GroundTruth: return tr("ground truth");
    case AnnotationStatus::Draft: return tr("draft");
    case AnnotationStatus::Done: return tr("done");
    case AnnotationStatus::Approved: return tr("approved");
    }
    return QString();
}

void DatasetTreeModel::setDataset(const Dataset &dataset)
{
    removeRows(0, rowCount());
    // domain -> split -> demonstration rows, in name order.
    std::map<QString, std::map<QString, std::vector<int>>> tree;
    for (int d = 0; d < int(dataset.demonstrations.size()); ++d) {
        const Demonstration &demo = dataset.demonstrations[d];
        const QString split = demo.streams.front().splits.isEmpty() ? tr("(no split)")
                                                                     : demo.streams.front().splits.join(QStringLiteral(", "));
        tree[domainName(demo.domain)][split].push_back(d);
    }
    for (const auto &[domain, splits] : tree) {
        auto *domainItem = new QStandardItem(domain == QLatin1String("hand") ? tr("Hand demonstrations") : tr("Robot demonstrations"));
        int domainDemos = 0;
        for (const auto &[split, demos] : splits) {
            auto *splitItem = new QStandardItem(split);
            for (int d : demos) {
                const Demonstration &demo = dataset.demonstrations[d];
                auto *demoItem = new QStandardItem(demo.id);
                int annotated = 0;
                for (int s = 0; s < int(demo.streams.size()); ++s) {
                    const StreamInfo &info = demo.streams[s];
                    const AnnotationStatus status = dataset.annotationStatus({d, s});
                    annotated += status != AnnotationStatus::None;
                    auto *name = new QStandardItem(info.view.isEmpty() ? info.name : QStringLiteral("%1 (%2)").arg(info.name, info.view));
                    name->setData(info.name, StreamNameRole);
                    auto *frames = new QStandardItem(info.frames >= 0 ? QString::number(info.frames) : QString());
                    frames->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
                    demoItem->appendRow({name, frames, new QStandardItem(statusText(status))});
                }
                demoItem->setData(demo.id, DemonstrationRole);
                splitItem->appendRow({demoItem, new QStandardItem(),
                                      new QStandardItem(tr("%1 of %2 views annotated").arg(annotated).arg(demo.streams.size()))});
                ++domainDemos;
            }
            splitItem->setText(QStringLiteral("%1 (%2)").arg(split).arg(demos.size()));
            domainItem->appendRow({splitItem, new QStandardItem(), new QStandardItem()});
        }
        domainItem->setText(QStringLiteral("%1 (%2)").arg(domainItem->text()).arg(domainDemos));
        appendRow({domainItem, new QStandardItem(), new QStandardItem()});
    }
}

QVariant DatasetTreeModel::data(const QModelIndex &index, int role) const
{
    if (role == Qt::ToolTipRole && !QStandardItemModel::data(index, Qt::ToolTipRole).isValid())
        return QStandardItemModel::data(index, Qt::DisplayRole);
    return QStandardItemModel::data(index, role);
}

bool DatasetTreeModel::setStreamStatus(const QString &name, const QString &status, bool modified)
{
    const QModelIndexList hits = match(index(0, 0), StreamNameRole, name, 1, Qt::MatchExactly | Qt::MatchRecursive);
    if (hits.isEmpty())
        return false;
    QStandardItem *cell = itemFromIndex(hits.front().siblingAtColumn(StatusColumn));
    cell->setText(modified ? tr("%1, modified").arg(status) : status);
    QFont font = cell->font();
    font.setBold(modified);
    cell->setFont(font);
    QStandardItem *nameItem = itemFromIndex(hits.front());
    font = nameItem->font();
    font.setBold(modified);
    nameItem->setFont(font);
    return true;
}

} // namespace xtas
