#include "labelpalette.h"

#include "data/segments.h"

#include <QKeyEvent>
#include <QLineEdit>
#include <QListWidget>
#include <QPainter>
#include <QVBoxLayout>

namespace xtas {

namespace {

QIcon swatch(const QColor &color)
{
    QPixmap pm(14, 14);
    pm.fill(color);
    QPainter p(&pm);
    p.setPen(color.darker(150));
    p.drawRect(0, 0, 13, 13);
    return QIcon(pm);
}

} // namespace

LabelPalette::LabelPalette(const Vocabulary &vocabulary, int current, QWidget *parent)
    : QDialog(parent), m_filter(new QLineEdit), m_list(new QListWidget)
{
    setWindowTitle(tr("Relabel Segment"));
    m_filter->setPlaceholderText(tr("Type to search labels (name or number)"));
    m_filter->setClearButtonEnabled(true);
    m_filter->installEventFilter(this);
    auto *layout = new QVBoxLayout(this);
    layout->addWidget(m_filter);
    layout->addWidget(m_list);
    const auto add = [&](int label, const QString &text, const QString &search, const QColor &color) {
        auto *item = new QListWidgetItem(swatch(color), text, m_list);
        item->setData(Qt::UserRole, label);
        item->setData(Qt::UserRole + 1, search);
        if (label == current)
            m_list->setCurrentItem(item);
    };
    for (int c = 0; c < vocabulary.size(); ++c)
        add(c, QStringLiteral("%1  %2").arg(c, 2).arg(vocabulary.displayName(c)),
            QStringLiteral("%1 %2 %3").arg(c).arg(vocabulary.displayName(c), vocabulary.name(c)), vocabulary.color(c));
    add(kUnlabelled, tr("    (unlabelled)"), tr("unlabelled none clear"), QColor(225, 225, 225));
    if (!m_list->currentItem())
        m_list->setCurrentRow(0);
    connect(m_filter, &QLineEdit::textChanged, this, &LabelPalette::applyFilter);
    connect(m_list, &QListWidget::itemActivated, this, &QDialog::accept);
    resize(360, 480);
}

void LabelPalette::applyFilter(const QString &text)
{
    const QStringList words = text.simplified().split(QLatin1Char(' '), Qt::SkipEmptyParts);
    QListWidgetItem *firstVisible = nullptr;
    for (int i = 0; i < m_list->count(); ++i) {
        QListWidgetItem *item = m_list->item(i);
        const QString search = item->data(Qt::UserRole + 1).toString();
        const QStringList tokens = search.split(QLatin1Char(' '));
        bool match = true;
        for (const QString &w : words) {
            bool number = false;
            w.toInt(&number);
            // A number matches a label id exactly; words match anywhere in the names.
            match = match && (number ? tokens.front() == w : search.contains(w, Qt::CaseInsensitive));
        }
        item->setHidden(!match);
        if (match && !firstVisible)
            firstVisible = item;
    }
    if (firstVisible && (!m_list->currentItem() || m_list->currentItem()->isHidden()))
        m_list->setCurrentItem(firstVisible);
}

std::vector<int> LabelPalette::visibleLabels() const
{
    std::vector<int> out;
    for (int i = 0; i < m_list->count(); ++i)
        if (!m_list->item(i)->isHidden())
            out.push_back(m_list->item(i)->data(Qt::UserRole).toInt());
    return out;
}

int LabelPalette::chosenLabel() const
{
    const QListWidgetItem *item = m_list->currentItem();
    return item && !item->isHidden() ? item->data(Qt::UserRole).toInt() : kNone;
}

bool LabelPalette::eventFilter(QObject *watched, QEvent *event)
{
    // Up/Down in the search field move through the list, so the hands stay on the keyboard.
    if (watched == m_filter && event->type() == QEvent::KeyPress) {
        const int key = static_cast<QKeyEvent *>(event)->key();
        if (key == Qt::Key_Up || key == Qt::Key_Down) {
            int row = m_list->currentRow();
            do
                row += key == Qt::Key_Down ? 1 : -1;
            while (row >= 0 && row < m_list->count() && m_list->item(row)->isHidden());
            if (row >= 0 && row < m_list->count())
                m_list->setCurrentRow(row);
            return true;
        }
        if (key == Qt::Key_Return || key == Qt::Key_Enter) {
            if (chosenLabel() != kNone)
                accept();
            return true;
        }
    }
    return QDialog::eventFilter(watched, event);
}

} // namespace xtas
