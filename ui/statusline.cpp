#include "statusline.h"

#include <QDialog>
#include <QDialogButtonBox>
#include <QMouseEvent>
#include <QPlainTextEdit>
#include <QScrollBar>
#include <QVBoxLayout>

namespace xtas {

StatusLine::StatusLine(QWidget *parent) : QLabel(parent), m_clock([] { return QDateTime::currentDateTime(); })
{
    setToolTip(tr("Click for the earlier messages (View > Messages)"));
}

QPlainTextEdit *StatusLine::historyView() const { return m_view.data(); }

QString StatusLine::line(const Entry &e)
{
    return QStringLiteral("%1  %2").arg(e.time.toString(QStringLiteral("yyyy-MM-dd HH:mm:ss")), e.text);
}

void StatusLine::setText(const QString &text)
{
    QLabel::setText(text);
    if (text.isEmpty() || (!m_history.empty() && m_history.back().text == text))
        return;
    m_history.push_back({m_clock(), text});
    if (m_history.size() > kKept)
        m_history.pop_front();
    if (m_view) // an open Messages window follows (it drops its oldest lines itself)
        m_view->appendPlainText(line(m_history.back()));
}

void StatusLine::fillView()
{
    QStringList lines;
    for (const Entry &e : m_history)
        lines << line(e);
    m_view->setPlainText(lines.join(QLatin1Char('\n')));
    m_view->verticalScrollBar()->setValue(m_view->verticalScrollBar()->maximum());
}

void StatusLine::showHistory()
{
    if (!m_view) {
        auto *dialog = new QDialog(window());
        dialog->setObjectName(QStringLiteral("messages"));
        dialog->setWindowTitle(tr("Messages"));
        dialog->resize(760, 360);
        m_view = new QPlainTextEdit(dialog);
        m_view->setReadOnly(true);
        m_view->setMaximumBlockCount(int(kKept));
        auto *buttons = new QDialogButtonBox(QDialogButtonBox::Close, dialog);
        connect(buttons, &QDialogButtonBox::rejected, dialog, &QDialog::close);
        auto *layout = new QVBoxLayout(dialog);
        layout->addWidget(m_view);
        layout->addWidget(buttons);
    }
    fillView();
    QWidget *dialog = m_view->window();
    dialog->show();
    dialog->raise();
    dialog->activateWindow();
}

void StatusLine::mouseReleaseEvent(QMouseEvent *event)
{
    if (event->button() == Qt::LeftButton && rect().contains(event->position().toPoint())) // a click, not a drag off the line
        showHistory();
    QLabel::mouseReleaseEvent(event);
}

} // namespace xtas
