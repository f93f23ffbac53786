#include "jobspanel.h"

#include "jobs/jobqueue.h"
#include "jobs/processjob.h"
#include "trainingcurves.h"

#include <QHBoxLayout>
#include <QListWidget>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QVBoxLayout>

namespace xtas {

namespace {
constexpr int kJobRole = Qt::UserRole + 1;
}

JobsPanel::JobsPanel(JobQueue *queue, QWidget *parent)
    : QWidget(parent), m_queue(queue), m_list(new QListWidget), m_curves(new TrainingCurves), m_log(new QPlainTextEdit),
      m_cancel(new QPushButton(tr("Cancel Job"))), m_clear(new QPushButton(tr("Clear Finished")))
{
    m_list->setAccessibleName(tr("Jobs"));
    m_log->setReadOnly(true);
    m_log->setMaximumBlockCount(5000);
    m_log->setAccessibleName(tr("Job log"));
    m_curves->hide();
    auto *buttons = new QHBoxLayout;
    buttons->addWidget(m_cancel);
    buttons->addWidget(m_clear);
    buttons->addStretch(1);
    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);
    layout->addWidget(m_list, 1);
    layout->addLayout(buttons);
    layout->addWidget(m_curves, 1);
    layout->addWidget(m_log, 1);
    connect(m_queue, &JobQueue::jobAdded, this, &JobsPanel::addJob);
    connect(m_queue, &JobQueue::jobRemoved, this, [this](Job *job) {
        for (int i = 0; i < m_list->count(); ++i)
            if (m_list->item(i)->data(kJobRole).value<QObject *>() == job)
                delete m_list->takeItem(i--);
        showSelected();
    });
    connect(m_list, &QListWidget::currentRowChanged, this, &JobsPanel::showSelected);
    connect(m_cancel, &QPushButton::clicked, this, [this] {
        if (Job *job = selectedJob())
            job->cancel();
    });
    connect(m_clear, &QPushButton::clicked, m_queue, &JobQueue::clearFinished);
    for (Job *job : m_queue->jobs())
        addJob(job);
    showSelected();
}

Job *JobsPanel::selectedJob() const
{
    QListWidgetItem *item = m_list->currentItem();
    return item ? qobject_cast<Job *>(item->data(kJobRole).value<QObject *>()) : nullptr;
}

void JobsPanel::select(Job *job)
{
    for (int i = 0; i < m_list->count(); ++i)
        if (m_list->item(i)->data(kJobRole).value<QObject *>() == job)
            m_list->setCurrentRow(i);
}

void JobsPanel::addJob(Job *job)
{
    auto *item = new QListWidgetItem(m_list);
    item->setData(kJobRole, QVariant::fromValue<QObject *>(job));
    connect(job, &Job::changed, this, [this, job] { refresh(job); });
    connect(job, &Job::logAppended, this, [this, job](const QString &line) {
        if (selectedJob() == job)
            m_log->appendPlainText(line);
    });
    if (auto *train = qobject_cast<TrainJob *>(job))
        connect(train, &TrainJob::epochFinished, this, [this, train] {
            if (selectedJob() == train)
                m_curves->setHistory(train->history(), train->history().back().epochs);
        });
    refresh(job);
    m_list->setCurrentItem(item); // a new job is what one wants to watch
}

void JobsPanel::refresh(Job *job)
{
    for (int i = 0; i < m_list->count(); ++i) {
        QListWidgetItem *item = m_list->item(i);
        if (item->data(kJobRole).value<QObject *>() != job)
            continue;
        const QString progress = job->progress() >= 0 && job->state() == Job::State::Running
                                     ? QStringLiteral(" %1%").arg(int(job->progress() * 100)) : QString();
        item->setText(QStringLiteral("%1 - %2%3").arg(job->title(), job->statusText(), progress));
        item->setToolTip(job->error().isEmpty() ? item->text() : QStringLiteral("%1\n%2").arg(item->text(), job->error()));
        item->setForeground(job->state() == Job::State::Failed ? QColor(190, 30, 30) : palette().color(QPalette::Text));
    }
    if (job == selectedJob())
        m_cancel->setEnabled(!job->isFinished());
}

void JobsPanel::showSelected()
{
    Job *job = selectedJob();
    m_log->clear();
    m_cancel->setEnabled(job && !job->isFinished());
    auto *train = qobject_cast<TrainJob *>(job);
    m_curves->setVisible(train != nullptr);
    if (train)
        m_curves->setHistory(train->history(), train->history().empty() ? 0 : train->history().back().epochs);
    if (job)
        m_log->setPlainText(job->log().join(QLatin1Char('\n')));
}

} // namespace xtas
