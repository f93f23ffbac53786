#include "reviewpanel.h"

#include "videopanel.h"

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QStandardItemModel>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QTextDocument>
#include <QVBoxLayout>

namespace xtas {

namespace {

QString decisionText(ReviewDecision d)
{
    switch (d) {
    case ReviewDecision::Pending: return ReviewPanel::tr("pending");
    case ReviewDecision::Accepted: return ReviewPanel::tr("accepted");
    case ReviewDecision::Rejected: return ReviewPanel::tr("rejected");
    case ReviewDecision::Relabelled: return ReviewPanel::tr("relabelled");
    case ReviewDecision::Edited: return ReviewPanel::tr("span edited");
    }
    return {};
}

} // namespace

ReviewPanel::ReviewPanel(QWidget *parent)
    : QWidget(parent), m_split(new QCheckBox(tr("Whole split"))), m_progress(new QLabel), m_list(new QListWidget), m_details(new QLabel),
      m_answer(new QPlainTextEdit), m_rule(new QComboBox), m_buttons(new QGridLayout)
{
    setAccessibleName(tr("Review queue"));
    m_list->setAccessibleName(tr("Flagged segments"));
    m_details->setWordWrap(true);
    m_details->setTextFormat(Qt::RichText);
    m_details->setAlignment(Qt::AlignTop | Qt::AlignLeft);
    m_answer->setReadOnly(true);
    m_answer->setMaximumHeight(70);
    m_answer->setPlaceholderText(tr("The VLM's raw answer appears here (Q asks it)."));
    m_rule->addItem(tr("set-safe (no ground truth needed)"), int(AcceptRule::SetSafe));
    m_rule->addItem(tr("edit-safe (audit: needs ground truth)"), int(AcceptRule::EditSafe));
    // A narrow panel cuts the chosen rule: its whole text on hover.
    connect(m_rule, &QComboBox::currentTextChanged, m_rule, &QWidget::setToolTip);
    connect(m_rule, &QComboBox::activated, this, [this] { m_ruleChosen = true; });
    m_rule->setToolTip(m_rule->currentText());
    auto *top = new QHBoxLayout;
    top->addWidget(m_split);
    top->addStretch(1);
    top->addWidget(m_progress);
    auto *thumbs = new QHBoxLayout;
    const QString names[3] = {tr("before"), tr("flagged"), tr("after")};
    for (int i = 0; i < 3; ++i) {
        m_thumbs[i] = new FrameView;
        m_thumbs[i]->setMinimumSize(96, 72);
        m_thumbs[i]->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
        m_thumbs[i]->setFixedHeight(110);
        m_thumbs[i]->setAccessibleName(names[i]);
        thumbs->addWidget(m_thumbs[i]);
    }
    const auto button = [&](const QString &text, auto signal) {
        auto *b = new QPushButton(text);
        b->setFocusPolicy(Qt::NoFocus);
        connect(b, &QPushButton::clicked, this, [this, signal] {
            if (currentIndex() >= 0)
                Q_EMIT(this->*signal)(currentIndex());
        });
        m_buttonList << b;
    };
    button(tr("Accept (A)"), &ReviewPanel::acceptRequested);
    button(tr("Reject (R)"), &ReviewPanel::rejectRequested);
    button(tr("Relabel (E)"), &ReviewPanel::relabelRequested);
    button(tr("Ask VLM (Q)"), &ReviewPanel::askVlmRequested);
    arrangeButtons();
    auto *all = new QHBoxLayout;
    auto *acceptAll = new QPushButton(tr("Accept All..."));
    acceptAll->setFocusPolicy(Qt::NoFocus);
    connect(acceptAll, &QPushButton::clicked, this, [this] { Q_EMIT acceptAllRequested(acceptAllRule()); });
    all->addWidget(new QLabel(tr("Rule")));
    all->addWidget(m_rule, 1);
    all->addWidget(acceptAll);
    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);
    layout->addLayout(top);
    layout->addWidget(m_list, 2);
    layout->addLayout(thumbs);
    layout->addWidget(m_details);
    layout->addWidget(m_answer);
    layout->addLayout(m_buttons);
    layout->addLayout(all);
    connect(m_list, &QListWidget::currentRowChanged, this, [this](int row) {
        showCurrent();
        if (row >= 0)
            Q_EMIT itemSelected(row);
    });
    connect(m_split, &QCheckBox::toggled, this, &ReviewPanel::scopeChanged);
    const auto emitFor = [this](auto signal) {
        return [this, signal] {
            if (currentIndex() >= 0)
                Q_EMIT(this->*signal)(currentIndex());
        };
    };
    addKey(tr("Accept"), {QKeySequence(Qt::Key_A)}, emitFor(&ReviewPanel::acceptRequested));
    addKey(tr("Reject"), {QKeySequence(Qt::Key_R)}, emitFor(&ReviewPanel::rejectRequested));
    addKey(tr("Relabel"), {QKeySequence(Qt::Key_E), QKeySequence(Qt::Key_F2)}, emitFor(&ReviewPanel::relabelRequested));
    addKey(tr("Ask VLM"), {QKeySequence(Qt::Key_Q)}, emitFor(&ReviewPanel::askVlmRequested));
    addKey(tr("Next"), {QKeySequence(Qt::Key_J)}, [this] { setCurrentIndex(std::min(currentIndex() + 1, m_list->count() - 1)); });
    addKey(tr("Previous"), {QKeySequence(Qt::Key_K)}, [this] { setCurrentIndex(std::max(currentIndex() - 1, 0)); });
}

ReviewPanel::~ReviewPanel() = default;

void ReviewPanel::resizeEvent(QResizeEvent *event)
{
    QWidget::resizeEvent(event);
    arrangeButtons();
}

// The four review buttons in one row where their texts fit (English), else two by two (German on
// a 1366x768 screen cut "Neu beschriften (E)").
void ReviewPanel::arrangeButtons()
{
    int needed = std::max(0, m_buttons->horizontalSpacing()) * int(m_buttonList.size() - 1) + 8; // 8: the panel's margins
    for (const QWidget *b : m_buttonList)
        needed += b->sizeHint().width();
    const int columns = needed <= width() ? int(m_buttonList.size()) : 2;
    if (columns == m_buttonColumns)
        return;
    m_buttonColumns = columns;
    for (QWidget *b : m_buttonList)
        m_buttons->removeWidget(b);
    for (int i = 0; i < int(m_buttonList.size()); ++i)
        m_buttons->addWidget(m_buttonList[i], i / columns, i % columns);
}

QAction *ReviewPanel::addKey(const QString &text, const QList<QKeySequence> &keys, std::function<void()> slot)
{
    auto *a = new QAction(text, this);
    a->setShortcuts(keys);
    a->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    connect(a, &QAction::triggered, this, std::move(slot));
    addAction(a);
    return a;
}

void ReviewPanel::setQueue(const ReviewQueue *queue, const Dataset *dataset)
{
    if (!dataset || dataset->root != m_root) { // another dataset: its videos, not the old ones
        m_readers.clear();
        m_root = dataset ? dataset->root : QString();
    }
    m_queue = queue;
    m_dataset = dataset;
    refresh();
}

bool ReviewPanel::wholeSplit() const { return m_split->isChecked(); }
void ReviewPanel::setSetSafeAvailable(bool available)
{
    const int row = m_rule->findData(int(AcceptRule::SetSafe));
    auto *model = qobject_cast<QStandardItemModel *>(m_rule->model());
    if (row < 0 || !model)
        return;
    QStandardItem *item = model->item(row);
    item->setEnabled(available);
    item->setToolTip(available ? QString() : tr("The model is not calibrated: it has no prediction sets to check suggestions against"));
    if (!available && m_rule->currentIndex() == row)
        m_rule->setCurrentIndex(m_rule->findData(int(AcceptRule::EditSafe)));
    else if (available && !m_ruleChosen) // set-safe is the default once there are sets, unless the reviewer chose
        m_rule->setCurrentIndex(row);
}

AcceptRule ReviewPanel::acceptAllRule() const { return AcceptRule(m_rule->currentData().toInt()); }
int ReviewPanel::currentIndex() const { return m_list->currentRow(); }

void ReviewPanel::setCurrentIndex(int index)
{
    if (index >= 0 && index < m_list->count())
        m_list->setCurrentRow(index);
}

int ReviewPanel::nextPending() const
{
    if (!m_queue || m_queue->items().empty())
        return -1;
    const int n = int(m_queue->items().size());
    for (int step = 1; step <= n; ++step) {
        const int i = (std::max(0, currentIndex()) + step) % n;
        if (m_queue->items()[std::size_t(i)].decision == ReviewDecision::Pending)
            return i;
    }
    return -1;
}

void ReviewPanel::refresh()
{
    const int keep = currentIndex();
    const QSignalBlocker block(m_list);
    m_list->clear();
    if (!m_queue || !m_dataset) {
        m_progress->clear();
        showCurrent();
        return;
    }
    const Vocabulary &v = m_dataset->vocabulary;
    for (const ReviewItem &item : m_queue->items()) {
        if (item.kind == ReviewKind::Mistake) {
            QString text = tr("%1  %2-%3  mistake: %4  score %5").arg(item.stream).arg(item.mistake.start).arg(item.mistake.end - 1)
                               .arg(item.mistake.type).arg(item.mistake.score, 0, 'f', 2);
            if (item.decision != ReviewDecision::Pending)
                text += QStringLiteral("  [%1]").arg(item.decision == ReviewDecision::Accepted ? tr("confirmed")
                                                     : item.decision == ReviewDecision::Rejected ? tr("dismissed") : decisionText(item.decision));
            auto *row = new QListWidgetItem(text, m_list);
            row->setToolTip(text); // a narrow panel cuts the row
            row->setForeground(item.decision != ReviewDecision::Pending ? palette().color(QPalette::PlaceholderText) : QColor(180, 40, 40));
            continue;
        }
        QString text = tr("%1  %2-%3  %4").arg(item.stream).arg(item.segment.start).arg(item.segment.end - 1).arg(v.displayName(item.segment.label));
        if (item.meanSetSize > 0)
            text += tr("  set %1").arg(item.meanSetSize, 0, 'f', 1);
        text += tr("  conf %1").arg(item.meanConfidence, 0, 'f', 2);
        if (item.suggested >= 0)
            text += tr("  -> %1").arg(v.displayName(item.suggested));
        if (item.decision != ReviewDecision::Pending)
            text += QStringLiteral("  [%1]").arg(decisionText(item.decision));
        auto *row = new QListWidgetItem(text, m_list);
        row->setToolTip(text);
        if (item.decision != ReviewDecision::Pending)
            row->setForeground(palette().color(QPalette::PlaceholderText));
    }
    const int total = int(m_queue->items().size());
    m_progress->setText(tr("%1 of %2 reviewed").arg(total - m_queue->pendingCount()).arg(total));
    m_list->setCurrentRow(std::clamp(keep, total > 0 ? 0 : -1, total - 1));
    showCurrent();
}

void ReviewPanel::showCurrent()
{
    const int index = currentIndex();
    if (!m_queue || !m_dataset || index < 0 || index >= int(m_queue->items().size())) {
        for (FrameView *t : m_thumbs)
            t->setMessage(QString(), QString());
        m_details->setText(m_queue && m_queue->items().empty() ? tr("No flagged segments: run inference (Model menu) or load predictions.") : QString());
        m_answer->clear();
        return;
    }
    const ReviewItem &item = m_queue->items()[std::size_t(index)];
    const Vocabulary &v = m_dataset->vocabulary;
    const StreamRef ref = m_dataset->find(item.stream);
    // Thumbnails just before, in the middle of and just after the flagged segment.
    VideoFrameReader *reader = nullptr;
    if (ref.isValid() && !m_dataset->stream(ref).video.isEmpty()) {
        auto &slot = m_readers[item.stream];
        if (!slot) {
            slot = std::make_unique<VideoFrameReader>();
            (void)slot->open(m_dataset->absolutePath(m_dataset->stream(ref).video));
        }
        reader = slot->isOpen() ? slot.get() : nullptr;
    }
    const bool mistake = item.kind == ReviewKind::Mistake;
    const int frames[3] = {mistake ? item.mistake.start : std::max(0, item.segment.start - 5),
                           mistake ? std::max(item.mistake.start, item.mistake.detectedAt) : (item.segment.start + item.segment.end) / 2,
                           mistake ? item.mistake.end - 1 : item.segment.end + 4};
    const QString captions[3] = {mistake ? tr("start") : tr("before"), mistake ? tr("raised") : tr("flagged"), mistake ? tr("end") : tr("after")};
    for (int i = 0; i < 3; ++i) {
        if (!reader) {
            m_thumbs[i]->setMessage(tr("no video"), captions[i]);
            continue;
        }
        const int f = std::min(frames[i], reader->frameCount() - 1);
        if (auto image = reader->frame(f))
            m_thumbs[i]->setFrame(*image, QStringLiteral("%1 %2").arg(captions[i]).arg(f));
        else
            m_thumbs[i]->setMessage(image.error(), captions[i]);
    }
    if (mistake) {
        const Mistake &m = item.mistake;
        QString html = tr("<b>%1</b>, frames %2-%3: <b>%4</b> (score %5), raised at frame %6<br>%7")
                           .arg(item.stream.toHtmlEscaped()).arg(m.start).arg(m.end - 1).arg(m.type).arg(m.score, 0, 'f', 2).arg(m.detectedAt)
                           .arg(m.reason.toHtmlEscaped());
        if (!m.step.isEmpty())
            html += tr("<br>step: %1%2").arg(m.step.toHtmlEscaped(), m.otherStep.isEmpty() ? QString() : tr(" (with %1)").arg(m.otherStep.toHtmlEscaped()));
        html += tr("<br>A confirms it into the annotation, R dismisses it, E edits its span.<br>decision: %1").arg(decisionText(item.decision));
        m_details->setText(html);
        m_answer->clear();
        return;
    }
    QString html = tr("<b>%1</b>, frames %2-%3 (%4 frames)<br>predicted: <b>%5</b>, mean confidence %6%7")
                       .arg(item.stream.toHtmlEscaped()).arg(item.segment.start).arg(item.segment.end - 1).arg(item.segment.length())
                       .arg(v.displayName(item.segment.label).toHtmlEscaped()).arg(item.meanConfidence, 0, 'f', 2)
                       .arg(item.tooShort ? tr(", short") : QString());
    if (m_groundTruth) {
        const int gt = m_groundTruth(item.stream, (item.segment.start + item.segment.end) / 2);
        if (gt >= 0)
            html += tr("<br>ground truth now: <b>%1</b>").arg(v.displayName(gt).toHtmlEscaped());
        else if (gt == -1)
            html += tr("<br>ground truth now: unlabelled");
    }
    if (!item.setMembers.empty()) {
        QStringList members;
        for (const auto &[label, p] : item.setMembers)
            members << (p >= 0 ? QStringLiteral("%1 %2").arg(v.displayName(label).toHtmlEscaped()).arg(p, 0, 'f', 2) : v.displayName(label).toHtmlEscaped());
        html += tr("<br>conformal set (mean size %1): %2").arg(item.meanSetSize, 0, 'f', 1).arg(members.join(QStringLiteral(", ")));
    }
    html += item.suggested >= 0 ? tr("<br>VLM suggests: <b>%1</b>%2").arg(v.displayName(item.suggested).toHtmlEscaped(),
                                                                          item.ruleAccepted ? tr(" (kept by the acceptance rule)") : QString())
                                : tr("<br>VLM: no suggestion yet");
    html += tr("<br>decision: %1").arg(decisionText(item.decision));
    if (item.finalLabel >= 0)
        html += QStringLiteral(" (%1)").arg(v.displayName(item.finalLabel).toHtmlEscaped());
    m_details->setText(html);
    m_answer->setPlainText(item.answer);
}

QString ReviewPanel::detailsText() const
{
    QTextDocument doc;
    doc.setHtml(m_details->text());
    return doc.toPlainText();
}

QString ReviewPanel::answerText() const { return m_answer->toPlainText(); }

} // namespace xtas
