#pragma once
// LabelPalette: a searchable list of the vocabulary's labels (by display name, id or number) for
// relabelling without remembering key numbers. Enter picks the highlighted label, Esc cancels.

#include "data/vocabulary.h"

#include <QDialog>

class QLineEdit;
class QListWidget;

namespace xtas {

class LabelPalette : public QDialog {
    Q_OBJECT
public:
    LabelPalette(const Vocabulary &vocabulary, int current, QWidget *parent = nullptr);

    // The chosen label (kUnlabelled for "unlabelled"), or -2 when nothing is chosen.
    int chosenLabel() const;
    QLineEdit *filterEdit() const { return m_filter; }
    QListWidget *list() const { return m_list; }
    // The labels shown for the current filter, in order.
    std::vector<int> visibleLabels() const;

    static constexpr int kNone = -2;

protected:
    bool eventFilter(QObject *watched, QEvent *event) override;

private:
    void applyFilter(const QString &text);

    QLineEdit *m_filter;
    QListWidget *m_list;
};

} // namespace xtas
