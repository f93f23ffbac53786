#pragma once
// JobsPanel: the list of background jobs (inference, fine-tuning, feature extraction) with their
// state and progress; the selected job's curves (training) and log, and Cancel. Reads the
// JobQueue; never runs anything itself.

#include <QWidget>

class QListWidget;
class QPlainTextEdit;
class QPushButton;

namespace xtas {

class Job;
class JobQueue;
class TrainingCurves;

class JobsPanel : public QWidget {
    Q_OBJECT
public:
    explicit JobsPanel(JobQueue *queue, QWidget *parent = nullptr);
    QListWidget *list() const { return m_list; }
    QPlainTextEdit *logView() const { return m_log; }
    TrainingCurves *curves() const { return m_curves; }
    Job *selectedJob() const;
    void select(Job *job);

private:
    void addJob(Job *job);
    void refresh(Job *job);
    void showSelected();

    JobQueue *m_queue;
    QListWidget *m_list;
    TrainingCurves *m_curves;
    QPlainTextEdit *m_log;
    QPushButton *m_cancel;
    QPushButton *m_clear;
};

} // namespace xtas
