#pragma once
// The status bar's message line, with a memory: each message overwrites the one before (a failed
// job's reason by the next "Saved ..."), so the line keeps the last messages with the time they
// were shown, listed in a Messages window that opens from View > Messages or a click on the line.

#include <QDateTime>
#include <QLabel>
#include <QPointer>

#include <deque>
#include <functional>

class QPlainTextEdit;

namespace xtas {

class StatusLine : public QLabel {
    Q_OBJECT
public:
    struct Entry {
        QDateTime time;
        QString text;
    };
    using Clock = std::function<QDateTime()>;
    static constexpr std::size_t kKept = 500;

    explicit StatusLine(QWidget *parent = nullptr);
    // Where the times come from (tests pass a fixed clock); the system's local time by default.
    void setClock(Clock clock) { m_clock = std::move(clock); }
    const std::deque<Entry> &history() const { return m_history; }
    // The Messages window (created on first use, not modal): oldest first, scrolled to the newest;
    // while open it follows the new messages.
    void showHistory();
    QPlainTextEdit *historyView() const;

public Q_SLOTS:
    // Shows `text` and keeps it; the same text twice in a row is kept once, an empty one not at all.
    // Hides QLabel::setText on purpose: every message of the window goes through here.
    void setText(const QString &text);

protected:
    void mouseReleaseEvent(QMouseEvent *event) override;

private:
    static QString line(const Entry &e);
    void fillView();

    Clock m_clock;
    std::deque<Entry> m_history;
    QPointer<QPlainTextEdit> m_view;
};

} // namespace xtas
