// MainWindow's review queue: flagged segments of the stream or its split, their VLM suggestions,
// and the reviewer's decisions, each an undo step on the stream's history (accept and relabel
// also write the ground truth, provenance vlm or human) and saved in annotations/review.json.
#include "mainwindow.h"

#include "jobs/jobqueue.h"
#include "jobs/threadjob.h"
#include "reviewpanel.h"
#include "vlm/vlmcorrection.h"

#include <QApplication>
#include <QDir>
#include <QLabel>
#include <QStatusBar>

namespace xtas {

QStringList MainWindow::reviewScope() const
{
    // The current stream, or every stream of its (first) split.
    const Dataset &ds = m_session->dataset();
    const StreamRef ref = ds.find(m_stream);
    QStringList streams;
    if (ref.isValid() && m_reviewPanel->wholeSplit() && !ds.stream(ref).splits.isEmpty()) {
        for (const StreamRef r : ds.streamsInSplit(ds.stream(ref).splits.front()))
            streams << ds.stream(r).name;
    } else if (ref.isValid()) {
        streams << m_stream;
    }
    return streams;
}

void MainWindow::rebuildReview()
{
    if (m_reviewPanel)
        m_session->setReviewScope(reviewScope()); // reviewRebuilt shows it
}

void MainWindow::selectReviewItem(int index)
{
    if (index < 0 || index >= int(m_session->review().items().size()))
        return;
    const ReviewItem item = m_session->review().items()[std::size_t(index)];
    if (item.stream != m_stream)
        selectStream(item.stream); // the queue stays: a split queue is the same for all its streams
    const StreamRef ref = m_session->dataset().find(item.stream);
    seek(item.segment.start + (ref.isValid() ? m_session->dataset().stream(ref).frameOffset : 0));
    m_reviewPanel->setCurrentIndex(m_session->review().indexOf(item.key()));
}

bool MainWindow::reviewDone(const Expected<void> &result)
{
    if (!result) {
        m_status->setText(result.error());
        QApplication::beep();
        return false;
    }
    if (const int pending = m_reviewPanel->nextPending(); pending >= 0)
        selectReviewItem(pending);
    return true;
}

bool MainWindow::acceptSuggestion(int index) { return reviewDone(m_session->accept(index)); }
bool MainWindow::rejectSuggestion(int index) { return reviewDone(m_session->reject(index)); }
bool MainWindow::relabelReviewItem(int index, int label) { return reviewDone(m_session->relabel(index, label)); }

int MainWindow::acceptAll(AcceptRule rule)
{
    const WorkbenchSession::AcceptAllPlan plan = m_session->planAcceptAll(rule);
    if (plan.total == 0) {
        m_status->setText(tr("No pending VLM suggestions in the queue."));
        return 0;
    }
    const auto answer = m_prompt(tr("Accept All"),
                                 tr("The %1 rule keeps %2 of %3 pending suggestions.\n%4\n\nWrite them into the ground truth?")
                                     .arg(rule == AcceptRule::EditSafe ? tr("edit-safe") : rule == AcceptRule::SetSafe ? tr("set-safe") : tr("none"))
                                     .arg(plan.kept).arg(plan.total).arg(plan.summary()),
                                 QMessageBox::Yes | QMessageBox::No);
    if (answer != QMessageBox::Yes || plan.kept == 0)
        return 0;
    // The prompt ran an event loop: the session checks that every kept item is still there.
    m_acceptingAll = true; // one selection at the end, not one per decision
    const Expected<int> written = m_session->applyAcceptAll(plan);
    m_acceptingAll = false;
    if (!written) {
        m_status->setText(written.error());
        return 0;
    }
    m_status->setText(tr("Accepted %n suggestion(s)", nullptr, *written));
    return *written;
}

Job *MainWindow::askVlm(const QString &stream)
{
    const QString endpoint = m_settings.vlm.endpoint;
    if (endpoint.isEmpty()) {
        m_status->setText(tr("Set the VLM endpoint first (Model > Settings)."));
        return nullptr;
    }
    const auto it = m_session->overlays().constFind(stream);
    const StreamRef ref = m_session->dataset().find(stream);
    if (it == m_session->overlays().constEnd() || !ref.isValid())
        return nullptr;
    StreamForCorrection input;
    input.name = stream;
    input.prediction = it->prediction;
    input.confidence = it->confidence;
    input.sets = it->sets;
    if (!m_session->dataset().stream(ref).labels.isEmpty())
        if (auto labels = m_session->dataset().loadLabels(ref); labels && int(labels->size()) == it->frameCount())
            input.truth = std::move(*labels); // used by the simulation backend only
    if (!m_session->dataset().stream(ref).video.isEmpty())
        input.video = m_session->dataset().absolutePath(m_session->dataset().stream(ref).video);
    VlmOptions options = m_settings.vlm;
    options.endpoint = endpoint;
    auto result = std::make_shared<std::vector<VlmSuggestionView>>();
    auto *job = new ThreadJob(tr("Ask the VLM about %1").arg(stream), {});
    options.cancel = job->cancelFlag().get(); // Cancel in the jobs panel aborts the open requests
    job->setWork([input, options, vocabulary = m_session->dataset().vocabulary, result, cancel = job->cancelFlag()](const JobContext &context) -> QString {
        context.progress(-1, QCoreApplication::translate("xtas::MainWindow", "asking %1").arg(options.endpoint));
        Expected<std::unique_ptr<VlmBackend>> backend = makeVlmBackend(options.endpoint, options, vocabulary);
        if (!backend)
            return backend.error();
        CorrectionOptions correction;
        correction.rule = AcceptRule::None; // the reviewer decides
        Expected<StreamCorrection> answer = correctStream(input, vocabulary, **backend, correction);
        if (!answer)
            return answer.error();
        if (context.cancelled())
            return QString(); // the job ends Cancelled; nothing half-answered is shown
        for (const SuggestionRecord &r : answer->suggestions)
            result->push_back({r.suggestion.segment, r.suggestion.suggested, false, r.answer});
        return QString();
    });
    connect(job, &Job::finished, this, [this, stream, result, generation = m_session->generation()](bool ok) {
        if (!ok || generation != m_session->generation())
            return;
        m_session->setSuggestions(stream, *result); // overlaysChanged redraws
        m_status->setText(tr("The VLM answered %n question(s) about %1", nullptr, int(result->size())).arg(stream));
    });
    m_session->jobs()->enqueue(job);
    return job;
}

} // namespace xtas
