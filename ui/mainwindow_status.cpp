// MainWindow's review state of a stream (issue 16): the annotator marks the annotation done, a
// reviewer approves it; each is an undo step saved with the document, the same action again puts
// it back in progress, and any later edit of its segments does so too (AnnotationEditor). The
// browser shows the saved state, the inspector the current one with who set it and when.
#include "mainwindow.h"

#include <QAction>
#include <QLabel>
#include <QLocale>
#include <QMenu>

namespace xtas {

namespace {

const char *actionName(AnnotationState state)
{
    return state == AnnotationState::Approved ? "approveStream" : "markDone";
}

} // namespace

void MainWindow::createStatusActions(QMenu *edit)
{
    edit->addSeparator();
    const std::pair<AnnotationState, QString> marks[] = {
        {AnnotationState::Done, tr("Mark Stream Do&ne")}, {AnnotationState::Approved, tr("&Approve Stream")}};
    for (const auto &[state, text] : marks) {
        QAction *a = edit->addAction(text);
        a->setObjectName(QString::fromLatin1(actionName(state)));
        a->setCheckable(true);
        a->setShortcut(state == AnnotationState::Approved ? QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_D) : QKeySequence(Qt::CTRL | Qt::Key_D));
        connect(a, &QAction::triggered, this, [this, state = state] { toggleStreamState(state); });
    }
    // The check marks say the current stream's state. They show only in the menu, so they are
    // brought up to date when it opens, and after every change of a document (an edit or an undo
    // that changes the state). The actions stay enabled: without an annotation they say so.
    connect(edit, &QMenu::aboutToShow, this, &MainWindow::updateStatusActions);
    connect(workspace(), &AnnotationWorkspace::documentChanged, this, &MainWindow::updateStatusActions);
    updateStatusActions();
}

void MainWindow::updateStatusActions()
{
    const AnnotationEditor *e = currentEditor();
    for (AnnotationState state : {AnnotationState::Done, AnnotationState::Approved})
        if (QAction *a = action(QString::fromLatin1(actionName(state))))
            a->setChecked(e && e->document().state == state);
}

void MainWindow::toggleStreamState(AnnotationState state)
{
    AnnotationEditor *e = currentEditor();
    if (!e) {
        updateStatusActions();
        m_status->setText(tr("No annotation open to mark: select a stream first"));
        return;
    }
    const QString stream = e->stream();
    reportEdit(e->setState(e->document().state == state ? AnnotationState::InProgress : state));
    updateStatusActions();
    refreshStatus(stream);
}

QString MainWindow::streamStateSummary() const
{
    const AnnotationEditor *e = currentEditor();
    if (!e)
        return QString();
    const AnnotationDocument &doc = e->document();
    if (doc.state == AnnotationState::InProgress && doc.stateAuthor.isEmpty())
        return QString(); // nothing set: no paragraph
    QString state;
    switch (doc.state) {
    case AnnotationState::InProgress: state = tr("in progress"); break;
    case AnnotationState::Done: state = tr("done"); break;
    case AnnotationState::Approved: state = tr("approved"); break;
    }
    QString html = tr("<p><b>Annotation</b>: %1").arg(state);
    if (!doc.stateAuthor.isEmpty())
        html += tr(" by %1").arg(doc.stateAuthor.toHtmlEscaped());
    if (doc.stateTime.isValid())
        html += QStringLiteral(", %1").arg(QLocale().toString(doc.stateTime.toLocalTime(), QLocale::ShortFormat).toHtmlEscaped());
    return html + QStringLiteral("</p>");
}

} // namespace xtas
