// MainWindow's model-in-the-loop part: choosing a model bundle, inference jobs whose results
// become timeline tracks, fine-tuning and feature-extraction jobs through the xtas program, the
// jobs panel, and the settings.
#include "mainwindow.h"

#include "datasettreemodel.h"
#include "finetunedialog.h"
#include "jobs/jobqueue.h"
#include "jobs/processjob.h"
#include "jobs/threadjob.h"
#include "jobspanel.h"
#include "ml/modelbundle.h"
#include "ml/overlaypredictor.h"
#include "reviewpanel.h"
#include "settingsdialog.h"

#include <QAction>
#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QMenuBar>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>
#include <QTreeView>

namespace xtas {

QString MainWindow::xtasProgram()
{
    if (const QString env = qEnvironmentVariable("XTAS_CLI"); !env.isEmpty())
        return env;
    const QString beside = QDir(QCoreApplication::applicationDirPath()).filePath(QStringLiteral("xtas"));
    return QFileInfo(beside).isExecutable() ? beside : QStringLiteral("xtas");
}

void MainWindow::createModelActions()
{
    // The jobs live in the side tabs beside the inspector and the review queue.
    m_jobsPanel = new JobsPanel(m_session->jobs());
    QTabWidget *side = m_sideTabs;
    const int jobsTab = side->addTab(m_jobsPanel, tr("Jobs"));
    const auto updateJobsTab = [this, side, jobsTab] {
        const int running = int(m_session->jobs()->unfinished().size());
        side->setTabText(jobsTab, running > 0 ? tr("Jobs (%1)").arg(running) : tr("Jobs"));
    };

    QMenu *model = new QMenu(tr("&Model"), this);
    menuBar()->insertMenu(m_viewMenu->menuAction(), model);
    m_modelMenu = model;
    const auto named = [](QAction *a, const QString &name) {
        a->setObjectName(name);
        return a;
    };
    named(model->addAction(tr("&Choose Model Bundle..."), this, [this] {
        const QString dir = QFileDialog::getExistingDirectory(this, tr("Model Bundle (model.json + model.pt)"),
                                                              m_session->bundle().isEmpty() ? m_session->dataset().root : m_session->bundle());
        if (!dir.isEmpty())
            setModelBundle(dir);
    }), QStringLiteral("chooseModel"));
    named(model->addAction(tr("Run Inference on &Stream"), this, [this] { runInference({m_stream}); }), QStringLiteral("inferStream"))
        ->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
    named(model->addAction(tr("Run Inference on &Demonstration"), this, [this] { runInference(currentDemonstrationStreams()); }),
          QStringLiteral("inferDemo"))
        ->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_R));
    m_splitMenu = model->addMenu(tr("Run Inference on S&plit"));
    m_splitMenu->setObjectName(QStringLiteral("inferSplitMenu"));
    model->addSeparator();
    named(model->addAction(tr("&Fine-tune..."), this, &MainWindow::openFineTuneDialog), QStringLiteral("fineTune"))
        ->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_T));
    named(model->addAction(tr("&Extract Features..."), this, &MainWindow::openExtractDialog), QStringLiteral("extractFeatures"));
    model->addSeparator();
    named(model->addAction(tr("Show &Jobs"), this, [side, jobsTab] { side->setCurrentIndex(jobsTab); }), QStringLiteral("showJobs"))
        ->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_J));
    // QKeySequence::Preferences has no key outside KDE and GNOME: Ctrl+, everywhere, the platform's too.
    QList<QKeySequence> settingsKeys{QKeySequence(Qt::CTRL | Qt::Key_Comma)};
    for (const QKeySequence &k : QKeySequence::keyBindings(QKeySequence::Preferences))
        if (!settingsKeys.contains(k))
            settingsKeys << k;
    named(model->addAction(tr("&Settings..."), this, &MainWindow::openSettingsDialog), QStringLiteral("settings"))->setShortcuts(settingsKeys);

    connect(m_session->jobs(), &JobQueue::jobAdded, this, updateJobsTab);
    connect(m_session->jobs(), &JobQueue::jobFinished, this, [this, updateJobsTab](Job *job, bool ok) {
        updateJobsTab();
        if (!ok && job->state() == Job::State::Failed)
            m_status->setText(tr("%1 failed: %2").arg(job->title(), job->error()));
        else
            m_status->setText(tr("%1: %2").arg(job->title(), Job::stateName(job->state())));
    });
}

void MainWindow::applySettings(const WorkbenchSettings &settings)
{
    m_settings = settings;
    m_session->workspace()->setAuthor(settings.author());
    rebuildRecentMenu();
    if (settings.autosaveSeconds > 0) {
        setAutosaveInterval(settings.autosaveSeconds * 1000);
        m_autosave->start();
    } else {
        m_autosave->stop();
    }
}

void MainWindow::openSettingsDialog()
{
    SettingsDialog dialog(m_settings, this);
    if (dialog.exec() != QDialog::Accepted)
        return;
    const WorkbenchSettings next = dialog.settings();
    const bool languageChanged = next.language != m_settings.language;
    applySettings(next);
    saveSettings();
    if (languageChanged)
        m_status->setText(tr("The language changes when the workbench is started again."));
}

void MainWindow::setModelBundle(const QString &folder)
{
    if (auto ok = m_session->setBundle(folder); !ok) {
        m_status->setText(ok.error());
        return;
    }
    m_settings.modelBundle = m_session->bundle();
    const QString bundle = QDir::toNativeSeparators(m_session->bundle());
    m_status->setText(m_session->bundleIsCalibrated() ? tr("Model: %1").arg(bundle)
                                                      : tr("Model: %1 (not calibrated: no prediction sets or set sizes; calibrate it with xtas calibrate, "
                                                           "or choose a calibration split when fine-tuning)").arg(bundle));
}

void MainWindow::showActiveModel()
{
    const QString bundle = m_session->bundle();
    m_reviewPanel->setSetSafeAvailable(m_session->bundleIsCalibrated());
    if (m_live && !m_tracesBundle.isEmpty()) {
        // Live runs a causal model, often not the chosen (offline) one: the label names the one running.
        auto live = ModelBundle::read(m_tracesBundle);
        const QString name = QFileInfo(m_tracesBundle).fileName();
        m_modelLabel->setText(live && !live->calibration.isEmpty() ? tr("Live model: %1").arg(name) : tr("Live model: %1 (not calibrated)").arg(name));
        m_modelLabel->setToolTip(bundle.isEmpty() || bundle == m_tracesBundle
                                     ? QDir::toNativeSeparators(m_tracesBundle)
                                     : tr("%1 runs Live (it is causal); %2 is the model for everything else")
                                           .arg(QDir::toNativeSeparators(m_tracesBundle), QDir::toNativeSeparators(bundle)));
        return;
    }
    if (bundle.isEmpty()) {
        m_modelLabel->setText(tr("No model"));
        m_modelLabel->setToolTip(tr("Choose a model bundle in the Model menu"));
        return;
    }
    m_modelLabel->setText(m_session->bundleIsCalibrated() ? tr("Model: %1").arg(QFileInfo(bundle).fileName())
                                                          : tr("Model: %1 (not calibrated)").arg(QFileInfo(bundle).fileName()));
    m_modelLabel->setToolTip(QDir::toNativeSeparators(bundle));
}

QStringList MainWindow::currentDemonstrationStreams() const
{
    QStringList out;
    if (m_demo >= 0)
        for (const StreamInfo &s : m_session->dataset().demonstrations[std::size_t(m_demo)].streams)
            out << s.name;
    return out;
}

Job *MainWindow::runInference(const QStringList &streams)
{
    if (m_session->bundle().isEmpty()) {
        m_status->setText(tr("Choose a model bundle first (Model > Choose Model Bundle)"));
        return nullptr;
    }
    QStringList valid;
    for (const QString &s : streams)
        if (m_session->dataset().find(s).isValid())
            valid << s;
    if (valid.isEmpty())
        return nullptr;
    auto results = std::make_shared<std::vector<StreamOverlay>>();
    const QString title = valid.size() == 1 ? tr("Inference on %1").arg(valid.front()) : tr("Inference on %n streams", nullptr, int(valid.size()));
    auto *job = new ThreadJob(title, {});
    job->setWork([dataset = m_session->dataset(), bundle = m_session->bundle(), valid, threads = m_settings.threads, results, cancel = job->cancelFlag()](const JobContext &context) {
        auto done = predictOverlays(dataset, bundle, valid, threads, cancel.get(), [&context](int i, int total, const QString &stream) {
            context.progress(double(i) / total, QCoreApplication::translate("xtas::MainWindow", "%1 (%2 of %3)").arg(stream).arg(i + 1).arg(total));
        });
        if (!done)
            return done.error();
        *results = std::move(*done);
        return QString();
    });
    // Results belong to the dataset they were computed on: dropped if another one is open now.
    connect(job, &Job::finished, this, [this, results, job, generation = m_session->generation()](bool ok) {
        if (generation != m_session->generation())
            return;
        // Whatever finished before a cancel is kept, also on disk for the next session.
        QStringList streams;
        for (const StreamOverlay &o : *results)
            streams << o.stream;
        m_session->setOverlays(std::move(*results), m_recordSession);
        detectStreamMistakes(streams);
        if (ok)
            m_status->setText(tr("%1: done (%2)").arg(job->title(), QFileInfo(m_session->bundle()).fileName()));
    });
    m_session->jobs()->enqueue(job);
    return job;
}

bool MainWindow::runInferenceNow(const QStringList &streams, QString *error)
{
    auto results = predictOverlays(m_session->dataset(), m_session->bundle(), streams, m_settings.threads, nullptr, {});
    if (!results) {
        if (error)
            *error = results.error();
        return false;
    }
    m_session->setOverlays(std::move(*results), m_recordSession);
    detectStreamMistakes(streams);
    return true;
}

Job *MainWindow::startTraining(const QStringList &arguments, const QString &outBundle, const QStringList &calibrate)
{
    auto *job = new TrainJob(tr("Fine-tune %1").arg(QFileInfo(outBundle).fileName()), xtasProgram(), arguments, outBundle);
    // Asked after the queue has started the next job, never holding it up; while the quit
    // question is open it waits for the answer (and is dropped when the window closes).
    const auto offer = [this](const QString &bundle, const QString &text) {
        QTimer::singleShot(0, this, [this, bundle, text] {
            auto ask = [this, bundle, text] {
                if (m_prompt(tr("Fine-tuning finished"), text, QMessageBox::Yes | QMessageBox::No) == QMessageBox::Yes)
                    setModelBundle(bundle);
            };
            if (m_closing)
                return;
            if (m_askingToQuit)
                m_deferredQuestions.push_back(ask);
            else
                ask();
        });
    };
    connect(job, &Job::finished, this, [this, job, calibrate, offer](bool ok) {
        if (!ok)
            return;
        const QString bundle = job->outBundle();
        if (m_closing)
            return; // the window is closing: nothing new starts
        if (calibrate.isEmpty()) {
            offer(bundle, tr("%1 is trained (not calibrated: no prediction sets). Use it for inference now?").arg(QDir::toNativeSeparators(bundle)));
            return;
        }
        auto *cal = new ProcessJob(tr("Calibrate %1").arg(QFileInfo(bundle).fileName()), xtasProgram(), calibrate);
        connect(cal, &Job::finished, this, [bundle, offer](bool calibrated) {
            offer(bundle, calibrated ? tr("%1 is trained and calibrated. Use it for inference now?").arg(QDir::toNativeSeparators(bundle))
                                     : tr("%1 is trained, but its calibration failed (see the Jobs panel): it has no prediction sets. "
                                          "Use it for inference now?").arg(QDir::toNativeSeparators(bundle)));
        });
        m_session->jobs()->enqueue(cal);
    });
    m_session->jobs()->enqueue(job);
    return job;
}

void MainWindow::openFineTuneDialog()
{
    if (m_session->dataset().root.isEmpty())
        return;
    FineTuneDialog dialog(m_session->dataset(), m_session->bundle(), m_settings.threads, this);
    if (dialog.exec() == QDialog::Accepted)
        startTraining(dialog.arguments(), dialog.outputBundle(), dialog.calibrationArguments());
}

void MainWindow::openExtractDialog()
{
    if (m_session->dataset().root.isEmpty())
        return;
    const QString backbone = QFileDialog::getOpenFileName(this, tr("X3D-M Backbone (TorchScript, see README: tools/export_x3d.py)"),
                                                          m_settings.backbone, tr("TorchScript (*.pt)"));
    if (backbone.isEmpty())
        return;
    startFeatureExtraction(backbone);
}

Job *MainWindow::startFeatureExtraction(const QString &backbone)
{
    m_settings.backbone = backbone;
    QStringList args{QStringLiteral("extract"), QStringLiteral("--backbone"), backbone, QStringLiteral("--data"), m_session->dataset().root};
    if (m_settings.threads > 0)
        args << QStringLiteral("--threads") << QString::number(m_settings.threads);
    auto *job = new ProcessJob(tr("Extract features"), xtasProgram(), args);
    connect(job, &Job::finished, this, [this, generation = m_session->generation()](bool ok) {
        if (ok && generation == m_session->generation())
            reloadDatasetFiles();
    });
    m_session->jobs()->enqueue(job);
    return job;
}

void MainWindow::reloadDatasetFiles()
{
    // The manifest changed on disk (new feature files): take its paths, keep every open editor.
    if (auto ok = m_session->reloadDatasetFiles(); !ok) {
        m_status->setText(ok.error());
        return;
    }
    const QString stream = m_stream;
    m_model->setDataset(m_session->dataset());
    m_tree->expandToDepth(1);
    for (const QString &s : m_session->workspace()->modifiedStreams())
        refreshStatus(s);
    m_stream.clear();
    selectStream(stream);
}

bool MainWindow::askAboutRunningJobs(const QString &why)
{
    const QList<Job *> running = m_session->jobs()->unfinished();
    if (running.isEmpty())
        return true;
    QStringList titles;
    for (Job *j : running)
        titles << j->title();
    const QString text = why.isEmpty()
                             ? tr("%1 still running or queued:\n%2\n\nCancel them and quit? (A cancelled training run keeps its last epoch.)")
                             : tr("%1 still running or queued:\n%2\n\nThey belong to this dataset. Cancel them? (A cancelled training run keeps its last epoch.)");
    const auto answer = m_prompt(why.isEmpty() ? tr("Jobs are running") : why, text.arg(running.size()).arg(titles.join(QLatin1Char('\n'))),
                                 QMessageBox::Yes | QMessageBox::No);
    return answer == QMessageBox::Yes;
}

void MainWindow::askDeferredQuestions()
{
    // One question after the other, each asked once.
    const std::vector<std::function<void()>> questions = std::move(m_deferredQuestions);
    m_deferredQuestions.clear();
    for (const auto &question : questions)
        question();
}

namespace {
int closeGraceMs = 15000; // how long closing waits for cancelled jobs (setCloseGraceMsForTests)
} // namespace

void MainWindow::setCloseGraceMsForTests(int ms)
{
    closeGraceMs = ms;
}

void MainWindow::cancelJobsAndWait()
{
    jobs()->cancelAll();
    if (jobs()->unfinished().isEmpty())
        return;
    // Children get their time to save and exit (xtas answers SIGTERM by saving its last epoch),
    // but no nested event loop waits for them: the window stays as it is and closes itself once
    // no job is left unfinished, or when the grace has passed (what still runs then is let go:
    // the jobs' destructors never wait). Meanwhile a job queued now is cancelled at once.
    m_status->setText(tr("Closing once the cancelled jobs have ended..."));
    m_jobsWait = JobsWait::Waiting;
    auto *grace = new QTimer(this);
    grace->setSingleShot(true);
    const auto closeNow = [this, grace] {
        if (m_jobsWait != JobsWait::Waiting)
            return;
        m_jobsWait = JobsWait::Over;
        grace->stop();
        grace->deleteLater(); // and its connections with it
        // Not from inside a job's finish; and only if nothing closed the window meanwhile.
        QMetaObject::invokeMethod(this, [this] {
            if (m_jobsWait == JobsWait::Over)
                close();
        }, Qt::QueuedConnection);
    };
    connect(grace, &QTimer::timeout, this, closeNow);
    connect(jobs(), &JobQueue::jobFinished, grace, [this, closeNow] {
        if (jobs()->unfinished().isEmpty())
            closeNow();
    });
    connect(jobs(), &JobQueue::jobAdded, grace, [](Job *job) { job->cancel(); });
    grace->start(closeGraceMs);
}

} // namespace xtas
