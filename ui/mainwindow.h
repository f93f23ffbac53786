#pragma once
// MainWindow: the workbench. Left, the dataset browser (demonstrations by domain and split, with
// annotation status); centre, every wrist view of the selected demonstration, synchronised, with
// the transport bar; bottom, the timeline (ground truth of the selected stream, predictions,
// confidence, set size, flags, VLM suggestions); right, the inspector with the segment list.
// Editing goes through the AnnotationWorkspace's editors (one undo stack per stream, grouped so
// Undo/Redo follow the selected stream); autosave writes recovery files, offered back on the next
// open; unsaved changes are asked about before they could be lost.

#include "annotation/annotationworkspace.h"
#include "review/reviewqueue.h"
#include "review/streamoverlay.h"
#include "session/workbenchsession.h"
#include "settings/workbenchsettings.h"
#include "statusline.h"
#include "data/dataset.h"
#include "intent/anticipation.h"
#include "intent/mistake.h"
#include "intent/taskmodel.h"

#include <QHash>
#include <QMainWindow>
#include <QMessageBox>

#include <functional>
#include <map>

class QComboBox;
class QHBoxLayout;
class QScrollBar;
class QLabel;
class QTabWidget;
class QTextBrowser;
class QTimer;
class QTreeView;
class QUndoGroup;

namespace xtas {

class DatasetTreeModel;
class Job;
class JobQueue;
class JobsPanel;
class InspectorPanel;
class NowNextPanel;
struct StreamTracks;
struct TimelineTrack;
class PlaybackController;
class ReviewPanel;
class TimelineWidget;
class VideoPanel;

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    // The questions the window asks (unsaved changes, recovery); tests replace it.
    using Prompt = std::function<QMessageBox::StandardButton(const QString &title, const QString &text,
                                                             QMessageBox::StandardButtons buttons)>;

    explicit MainWindow(QString sampleFolder, QWidget *parent = nullptr, RecoveryStore recovery = RecoveryStore());
    ~MainWindow() override;

    // Opens `folder`; on failure shows the error (unless `quiet`) and keeps the current dataset.
    // Asks first when there are unsaved changes. `<folder>/predictions`, when present, is loaded.
    bool openDataset(const QString &folder, QString *error = nullptr, bool quiet = false);
    const Dataset &dataset() const { return m_session->dataset(); }
    // The session state the window shows (dataset, annotation, overlays, review, model, jobs).
    WorkbenchSession *session() const { return m_session; }
    bool selectStream(const QString &name);
    QString currentStream() const { return m_stream; }
    // The status bar's message line and the messages it showed (View > Messages).
    StatusLine *statusLine() const { return m_status; }
    AnnotationEditor *currentEditor() const;
    AnnotationWorkspace *workspace() const { return m_session->workspace(); }

    // Prediction folder of `xtas predict` and suggestions.json of `xtas vlm` as timeline tracks.
    bool loadPredictions(const QString &folder, QString *error = nullptr, bool quiet = false);
    bool loadSuggestions(const QString &file, QString *error = nullptr, bool quiet = false);

    void setPrompt(Prompt prompt) { m_prompt = std::move(prompt); }
    // A question with named answers (buttons that say what they do): the index chosen, -1 for the
    // button that chooses none (`none`, e.g. "Later"; empty: Cancel) or Escape.
    using Choice = std::function<int(const QString &title, const QString &text, const QStringList &answers, const QString &none)>;
    void setChoice(Choice choice) { m_choose = std::move(choice); }

    // Model in the loop. The model bundle used for inference (default: the dataset's models/).
    QString modelBundle() const { return m_session->bundle(); }
    QString activeModelText() const;
    void setModelBundle(const QString &folder);
    // Queues an inference job on these streams; their overlays replace the old ones when done.
    Job *runInference(const QStringList &streams);
    // The same, synchronously (for --screenshot): false with the error when it fails.
    bool runInferenceNow(const QStringList &streams, QString *error);
    QStringList currentDemonstrationStreams() const;
    // Queues `xtas extract --backbone FILE --data DATASET` (fills missing features); the
    // dataset's new feature files are taken over when it finishes.
    Job *startFeatureExtraction(const QString &backbone);
    // Queues `xtas train ARGS` (the fine-tuning dialog's arguments), then, when it succeeds and
    // `calibrate` is given, `xtas calibrate CALIBRATE` on the new bundle; returns the training job.
    Job *startTraining(const QStringList &arguments, const QString &outBundle, const QStringList &calibrate = {});
    // Whether the chosen bundle has temperature and conformal thresholds (model.json "calibration").
    bool modelIsCalibrated() const { return m_session->bundleIsCalibrated(); }
    JobQueue *jobs() const { return m_session->jobs(); }
    JobsPanel *jobsPanel() const { return m_jobsPanel; }
    ReviewPanel *reviewPanel() const { return m_reviewPanel; }
    const ReviewQueue &reviewQueue() const { return m_session->review(); }
    // The review gestures (the panel's keys call these); each is one undo step on the stream.
    bool acceptSuggestion(int index);
    bool rejectSuggestion(int index);
    bool relabelReviewItem(int index, int label);
    // Accepts every pending suggestion the rule keeps; asks first with the Edit change.
    int acceptAll(AcceptRule rule);
    // Asks the configured VLM about the flagged segments of `stream` (a background job).
    Job *askVlm(const QString &stream);
    QString reviewPath() const { return m_session->reviewPath(); }
    // The xtas program the jobs run: $XTAS_CLI, else next to this program, else on PATH.
    static QString xtasProgram();
    // For tests: how long closing waits for cancelled jobs to end before it closes anyway (15 s).
    static void setCloseGraceMsForTests(int ms);
    const WorkbenchSettings &settings() const { return m_settings; }
    void applySettings(const WorkbenchSettings &settings);

    // Where the last session stopped: reopens the most recent dataset at its stream and frame.
    // False (and nothing changed) when there is none or it cannot be opened any more.
    bool restoreSession();
    // Whether opening datasets and closing record the session (recent datasets, stream, frame,
    // zoom) and inference results are kept with the dataset; off for screenshots.
    void setSessionRecorded(bool on) { m_recordSession = on; }
    // Selects the dataset's first stream (the first screen of a fresh start).
    bool selectFirstStream();
    // A short hint on what to do first, in the status bar.
    void showFirstSteps();
    void setAutosaveInterval(int ms);
    int autosaveInterval() const;
    bool isAutosaveActive() const;
    void autosaveNow();

    // The playhead on the demonstration timeline, and the ground-truth segment under it.
    int playhead() const { return m_playhead; }
    void seek(int demoFrame);
    int currentSegment() const;
    void applyPendingDigits();
    // Digits typed that could still become a two-digit class: the timer applies them (tests fire it by hand).
    const QTimer *pendingDigitsTimer() const { return m_digitTimer; }

    QTreeView *browser() const { return m_tree; }
    TimelineWidget *timeline() const { return m_timeline; }
    QScrollBar *timelineScrollBar() const { return m_timelineScroll; }
    VideoPanel *videoPanel() const { return m_video; }
    InspectorPanel *inspector() const { return m_inspector; }
    PlaybackController *playback() const { return m_playback; }
    QAction *action(const QString &objectName) const;

    // Intention and mistakes (mainwindow_intent.cpp). The task model: <dataset>/TASK.json when
    // there is one, else learned or chosen from the Model menu.
    bool setTaskModel(const QString &path, QString *error = nullptr, bool quiet = false);
    const TaskModel *taskModel() const { return m_task.get(); }
    QString taskModelPath() const { return m_taskPath; }
    // Learns it from the ground truth of the dataset's training splits into <dataset>/TASK.json.
    bool learnTaskModel(QString *error = nullptr);
    // An `xtas mistakes` folder (<stream>.mistakes.json) as the Mistakes track and review items.
    bool loadMistakes(const QString &folder, QString *error = nullptr, bool quiet = false);
    std::vector<Mistake> mistakesOf(const QString &stream) const { return m_session->mistakes().value(stream); }
    // Live mode: the causal model's view up to the playhead and the Now / Next panel. Turning it
    // on computes the current stream's trace in the background (the job is returned) unless it
    // is known; it needs a task model and a causal bundle (the chosen one, else the first causal
    // one of the dataset's models/), and says why it cannot start.
    Job *setLive(bool on);
    bool setLiveNow(bool on, QString *error); // the same, synchronously (screenshots, tests)
    bool isLive() const { return m_live; }
    const StreamTrace *liveTrace(const QString &stream) const;
    QString liveBundle() const { return m_tracesBundle; }
    NowNextPanel *nowNextPanel() const { return m_nowNext; }
    // Mistake review items: confirm (a truth entry in the stream's annotation, optionally with
    // another span) and dismiss, each an undo step.
    bool confirmMistake(int index, std::optional<std::pair<int, int>> span = std::nullopt);
    bool dismissMistake(int index);

    // Exchange with other tools (mainwindow_exchange.cpp), by the file's suffix (.eaf, .csv, .json):
    // the current stream's tracks as the window shows them (unsaved edits, loaded predictions,
    // suggestions, mistakes), and a track of such a file as the stream's annotation (one undo
    // step; `tier` names the ELAN tier).
    bool exportAnnotation(const QString &path, QString *error = nullptr);
    bool importAnnotation(const QString &path, const QString &tier, QString *error = nullptr);
    // Another annotator's folder (label files or annotation documents) as a comparison track, the
    // frames where it disagrees with the ground truth track marked and their agreement in the
    // inspector.
    bool loadComparison(const QString &folder, QString *error = nullptr, bool quiet = false);
    void closeComparison();
    QString comparisonFolder() const { return m_comparisonDir; }
    QString comparisonSummary() const; // the inspector's agreement paragraph for the current stream

    // Stream status (done / approved), mainwindow_status.cpp
    // The actions "markDone" and "approveStream" mark the current stream's annotation so (one
    // undo step, saved with it), or back in progress when it is so already; the inspector's
    // paragraph on its state, who set it and when (empty while nothing was set).
    void toggleStreamState(AnnotationState state);
    QString streamStateSummary() const;
private:
    void createStatusActions(QMenu *edit);
    void updateStatusActions();

protected:
    void closeEvent(QCloseEvent *event) override;

private:
    void createActions();
    QAction *addPlayerAction(QMenu *menu, const QString &name, const QString &text, const QList<QKeySequence> &keys,
                             std::function<void()> slot);
    void openDialog();
    void showSelection();
    void showDetails(StreamRef ref);
    void activateStream(const QString &name);
    void rebuildTracks();
    void updatePosition();
    void updateActions();
    void reportEdit(const Expected<void> &result);
    bool askToKeepChanges(const QString &why);
    void offerRecovery(AnnotationEditor *editor);
    void refreshStatus(const QString &stream);
    int streamOffset() const;
    void createModelActions();
    void createIntentActions();
    std::vector<TimelineTrack> buildTracks() const;
    void appendIntentTracks(std::vector<TimelineTrack> &tracks) const;
    void updateLiveView();
    void detectStreamMistakes(const QStringList &streams);
    void editMistakeSpan(int index);
    bool startLive(QString *error);
    Job *showLiveStream();
    void openFineTuneDialog();
    void openSettingsDialog();
    void openExtractDialog();
    void reloadDatasetFiles();
    // Running jobs are cancelled for `why` (empty: quitting); false when the user says no.
    bool askAboutRunningJobs(const QString &why = QString());
    Expected<AnnotationEditor *> openEditorAsking(const QString &stream);
    void askDeferredQuestions();
    void rebuildReview();
    // The editor of `stream`, opened on first use, offering an autosave of it back. When the
    // stream's label file cannot be used, offers to start from its readable part, a prediction or
    // an empty track instead (`why`: the reason it cannot be used).
    Expected<AnnotationEditor *> editorFor(const QString &stream);
    Expected<AnnotationEditor *> offerFreshStart(const QString &stream, const QString &why);
    void cancelJobsAndWait();
    void selectReviewItem(int index);
    // A review request's result: on success the next pending item is selected, else the reason is shown.
    bool reviewDone(const Expected<void> &result);
    QStringList reviewScope() const;

    // Editing and navigation gestures (the actions call these).
    void relabelCurrent(int label);
    void openLabelPalette();
    void splitAtPlayhead();
    void mergeCurrent(bool withNext);
    void deleteCurrent();
    void stepFrames(int frames);
    void jumpToSegmentEdge(bool end);
    void jumpSegments(int delta);
    void togglePlay();
    void setSpeed(int quarters);
    void typeDigit(int digit);
    void saveCurrent();
    void saveAll();
    void exportGroundTruth();
    void importGroundTruth();
    void createExchangeActions(QMenu *file);
    StreamTracks currentStreamTracks() const;
    void appendComparisonTracks(std::vector<TimelineTrack> &tracks) const;
    // The comparison of the current stream, recomputed when the stream, its document or the folder changes.
    struct Comparison {
        QString folder;
        QString stream;
        const AnnotationEditor *editor = nullptr;
        quint64 revision = 0;
        FrameLabels labels;    // the other folder's, empty when it has none for this stream
        Segments disagreement; // stream frames where the two differ
        QString summary;       // inspector HTML
    };
    const Comparison &comparisonOfCurrentStream() const;

    QString m_sampleFolder;
    WorkbenchSession *m_session;
    DatasetTreeModel *m_model = nullptr;
    QTreeView *m_tree = nullptr;
    QTextBrowser *m_details = nullptr;
    QWidget *m_player = nullptr;
    VideoPanel *m_video = nullptr;
    TimelineWidget *m_timeline = nullptr;
    InspectorPanel *m_inspector = nullptr;
    PlaybackController *m_playback = nullptr;
    QHBoxLayout *m_transport = nullptr;
    QComboBox *m_speed = nullptr;
    QLabel *m_position = nullptr;
    StatusLine *m_status = nullptr; // keeps what it showed: View > Messages
    QString m_openProblem; // the first problem met opening the dataset, leading the status line's first messages
    QString withOpenProblem(const QString &message) const;
    QTimer *m_autosave = nullptr;
    QTimer *m_digitTimer = nullptr;
    QString m_digits;
    int m_demo = -1;
    QString m_stream;
    int m_playhead = 0;
    bool m_loop = false;
    Prompt m_prompt;
    Choice m_choose;
    bool m_acceptingAll = false;                          // Accept All writes: the selection stays
    bool m_askingToQuit = false;                          // a question of closing the window is open
    bool m_closing = false;                               // the window closes: no new job, no question
    // Closing with running jobs: they are cancelled, and the window stays until they have ended or
    // had their time, without a nested event loop; then it closes itself (cancelJobsAndWait).
    enum class JobsWait { None, Waiting, Over } m_jobsWait = JobsWait::None;
    std::vector<std::function<void()>> m_deferredQuestions; // questions that came up meanwhile
    WorkbenchSettings m_settings;
    JobsPanel *m_jobsPanel = nullptr;
    QTabWidget *m_sideTabs = nullptr; // inspector, review, jobs, now / next
    QMenu *m_viewMenu = nullptr;
    QMenu *m_modelMenu = nullptr;
    QMenu *m_splitMenu = nullptr;
    QMenu *m_recentMenu = nullptr;
    QLabel *m_modelLabel = nullptr; // the active model, always in view
    void showActiveModel();
    QScrollBar *m_timelineScroll = nullptr; // shown while the timeline is zoomed in
    void syncTimelineScroll();
    bool m_recordSession = true;
    void rebuildRecentMenu();
    void saveSettings();
    ReviewPanel *m_reviewPanel = nullptr;
    std::shared_ptr<const TaskModel> m_task;         // shared with the Now / Next panel and live jobs
    QString m_taskPath;
    bool m_live = false;
    // Live mode, per stream, for the bundle and task model below (a job for an older one is dropped).
    QHash<QString, std::shared_ptr<const StreamTrace>> m_traces;
    QString m_tracesBundle;                          // the causal bundle Live mode runs
    NowNextPanel *m_nowNext = nullptr;
    QString m_comparisonDir;
    std::map<QString, QString> m_comparisonFiles; // stream -> file of the compared folder
    mutable Comparison m_comparisonCache;
};

} // namespace xtas
