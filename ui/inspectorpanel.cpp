#include "inspectorpanel.h"

#include "annotation/segmenttrackmodel.h"

#include <QHeaderView>
#include <QItemSelectionModel>
#include <QScopedValueRollback>
#include <QLabel>
#include <QTableView>
#include <QTextDocument>
#include <QVBoxLayout>

namespace xtas {

InspectorPanel::InspectorPanel(QWidget *parent) : QWidget(parent), m_summary(new QLabel), m_table(new QTableView)
{
    m_summary->setTextFormat(Qt::RichText);
    m_summary->setWordWrap(true);
    m_summary->setAlignment(Qt::AlignTop | Qt::AlignLeft);
    m_summary->setMinimumHeight(150);
    m_summary->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_summary->setAccessibleName(tr("Inspector"));
    m_table->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_table->setSelectionMode(QAbstractItemView::SingleSelection);
    m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_table->verticalHeader()->setDefaultSectionSize(20);
    m_table->horizontalHeader()->setStretchLastSection(true);
    m_table->setAccessibleName(tr("Ground-truth segments"));
    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);
    layout->addWidget(m_summary);
    layout->addWidget(m_table, 1);
    connect(m_table, &QTableView::clicked, this, [this](const QModelIndex &index) { Q_EMIT rowActivated(index.row()); });
    connect(m_table, &QTableView::activated, this, [this](const QModelIndex &index) { Q_EMIT rowActivated(index.row()); });
}

void InspectorPanel::setModel(SegmentTrackModel *model)
{
    m_table->setModel(model);
    if (model) {
        // Moving through the table with the keys moves the playhead too (the edit keys act on the
        // segment under it); the playhead's own updates of the row do not echo back.
        connect(m_table->selectionModel(), &QItemSelectionModel::currentRowChanged, this, [this](const QModelIndex &current) {
            if (!m_settingRow && current.isValid() && m_table->hasFocus())
                Q_EMIT rowActivated(current.row());
        });
        m_table->setColumnHidden(SegmentTrackModel::AuthorColumn, true);
        m_table->resizeColumnsToContents();
    }
}

void InspectorPanel::setSummary(const QString &html) { m_summary->setText(html); }

QString InspectorPanel::summaryText() const
{
    QTextDocument doc;
    doc.setHtml(m_summary->text());
    return doc.toPlainText();
}

void InspectorPanel::setCurrentRow(int row)
{
    if (!m_table->model() || row < 0 || row >= m_table->model()->rowCount()) {
        m_table->clearSelection();
        return;
    }
    const QModelIndex index = m_table->model()->index(row, SegmentTrackModel::LabelColumn);
    if (m_table->currentIndex().row() != row) {
        const QScopedValueRollback guard(m_settingRow, true);
        m_table->setCurrentIndex(index);
        m_table->scrollTo(index);
    }
}

} // namespace xtas
