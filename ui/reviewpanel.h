#pragma once
// ReviewPanel: the review queue of detected mistakes and flagged segments (most uncertain first)
// for the current stream or its whole split. For a flagged segment: BEFORE / FLAGGED / AFTER
// frames, the predicted label, the conformal set with mean probabilities, the VLM's suggestion
// and raw answer, the decision; for a mistake: its start, the frame it was raised at and its end,
// why, and the decision. Keys: A accept (confirm), R reject (dismiss), E relabel (edit the span),
// Q ask the VLM, J/K (or Down/Up) next/previous. It only reads the queue; the main window carries
// out what is asked (undoably).

#include "review/reviewqueue.h"
#include "data/dataset.h"
#include "media/videoframereader.h"

#include <QWidget>

#include <functional>
#include <map>
#include <memory>

class QCheckBox;
class QComboBox;
class QGridLayout;
class QLabel;
class QListWidget;
class QPlainTextEdit;

namespace xtas {

class FrameView;

class ReviewPanel : public QWidget {
    Q_OBJECT
public:
    explicit ReviewPanel(QWidget *parent = nullptr);
    ~ReviewPanel() override;

    // The panel reads `queue` (owned by the caller) until the next call.
    void setQueue(const ReviewQueue *queue, const Dataset *dataset);
    // set-safe needs the model's conformal sets: without them it is disabled and edit-safe chosen.
    void setSetSafeAvailable(bool available);
    void refresh();
    int currentIndex() const;
    void setCurrentIndex(int index);
    // The next pending item after the current one (wrapping), or -1.
    int nextPending() const;
    bool wholeSplit() const;
    AcceptRule acceptAllRule() const;

    // The ground-truth label of a stream's frame now (-1: unlabelled, -2: unknown), for "current label".
    void setGroundTruthLookup(std::function<int(const QString &stream, int frame)> lookup) { m_groundTruth = std::move(lookup); }

    QListWidget *list() const { return m_list; }
    FrameView *thumbnail(int i) const { return m_thumbs[i]; }
    QString detailsText() const;
    QString answerText() const;

protected:
    void resizeEvent(QResizeEvent *event) override;

Q_SIGNALS:
    void itemSelected(int index);
    void acceptRequested(int index);
    void rejectRequested(int index);
    void relabelRequested(int index);
    void askVlmRequested(int index);
    void acceptAllRequested(xtas::AcceptRule rule);
    void scopeChanged(bool wholeSplit);

private:
    void showCurrent();
    void arrangeButtons();
    QAction *addKey(const QString &text, const QList<QKeySequence> &keys, std::function<void()> slot);

    const ReviewQueue *m_queue = nullptr;
    const Dataset *m_dataset = nullptr;
    QString m_root;
    std::map<QString, std::unique_ptr<VideoFrameReader>> m_readers;
    QCheckBox *m_split;
    QLabel *m_progress;
    QListWidget *m_list;
    FrameView *m_thumbs[3];
    QLabel *m_details;
    QPlainTextEdit *m_answer;
    QComboBox *m_rule;
    bool m_ruleChosen = false; // the reviewer picked a rule: a model change keeps it where it can
    QGridLayout *m_buttons;
    QList<QWidget *> m_buttonList; // Accept, Reject, Relabel, Ask VLM: one row, or two where they do not fit
    int m_buttonColumns = 0;
    std::function<int(const QString &, int)> m_groundTruth;
};

} // namespace xtas
