#pragma once
// An experiment's plan (experimentplan.h) run on one machine with several runs at a time
// (`xtas experiment ... --jobs N`): every run is a process of its own (normally `xtas experiment
// ... --run-index I`), at most N at once, a run started only once every run in its `after` list
// has finished, in index order otherwise (with N = 1: the order of a local run). A failed run
// stops the launching: the running ones finish, then the error names the run with the last lines
// of its output. On cancel the running ones are asked to stop (SIGTERM: a training saves its last
// epoch and exits 130), waited for, and the error says so. Finished runs are the runs' own
// business: an `xtas ... --run-index I` that finds its record skips or reuses it, so rerunning resumes.
//
// The processes come from an injectable starter, so the scheduling is tested without training;
// processStarter() is the real one (QProcess). Headless: no torch, needs a QCoreApplication.

#include "common/expected.h"
#include "experiments/experimentplan.h"

#include <QProcessEnvironment>
#include <QString>
#include <QStringList>

#include <atomic>
#include <functional>
#include <memory>
#include <vector>

namespace xtas {

// Which runs may start, as runs start and finish; no processes.
class PlanScheduler {
public:
    PlanScheduler(const ExperimentPlan &plan, int jobs);

    // The runs to start now, in index order: not started yet, every run of `after` succeeded, as
    // many as the limit leaves; none once stopped.
    std::vector<int> next() const;
    void started(int index);
    void finished(int index, bool ok); // a failure stops the launching
    void stop();                       // launch nothing more (cancel)

    bool stopped() const { return m_stopped; }
    int running() const { return m_running; }
    // Nothing runs and nothing will start: every run finished, or stopped (or failed) and the
    // running ones are done.
    bool done() const;
    bool succeeded() const; // every run finished successfully

private:
    enum class State { Waiting, Running, Succeeded, Failed };
    std::vector<std::vector<int>> m_after;
    std::vector<State> m_state;
    int m_jobs = 1;
    int m_running = 0;
    bool m_stopped = false;
};

// A started run as the runner sees it.
class PlanRunProcess {
public:
    virtual ~PlanRunProcess() = default;
    // Asks it to stop (SIGTERM); it reports `finished` as usual when it has.
    virtual void terminate() = 0;
};

// What a started run reports, from the event loop (or from within the starter).
struct PlanRunEvents {
    std::function<void(const QString &line)> line; // a line of its output
    // Once: the exit code (0: success), and what went wrong besides an exit code ("crashed",
    // "could not start: ...") or empty.
    std::function<void(int exitCode, const QString &problem)> finished;
};

// Starts run `index`; reports through `events`. Null: it could not be started at all.
using PlanRunStarter = std::function<std::unique_ptr<PlanRunProcess>(int index, const PlanRunEvents &events)>;

struct ParallelPlanOptions {
    int jobs = 2;
    PlanRunStarter start;
    // The runner's lines ("run 2 of 6 (human_to_robot_s1): started") and every line of every run,
    // as "[<run name>] <line>".
    std::function<void(const QString &)> log;
    const std::atomic<bool> *cancel = nullptr; // looked at every pollMs
    int pollMs = 100;
    int tailLines = 20; // of a failed run's output, in the error
};

// Runs the plan in a local event loop and returns when nothing runs any more. An error when a
// run failed (the first one, with its exit code and last lines; any other failures named), when
// cancelled ("interrupted"), or for a plan whose dependencies do not point to earlier runs.
Expected<void> runPlanInParallel(const ExperimentPlan &plan, const ParallelPlanOptions &options);

// The real starter: `program` with arguments(index), stdout and stderr merged and read line by
// line; terminate() is SIGTERM, then SIGKILL after killAfterMs if it has not ended. On Linux a
// run also gets SIGTERM when the thread that started it dies, however it dies (SIGKILL included),
// so start runs from a thread that lives as long as the plan (the runner's own does).
PlanRunStarter processStarter(const QString &program, std::function<QStringList(int index)> arguments,
                              const QProcessEnvironment &environment = QProcessEnvironment::systemEnvironment(), int killAfterMs = 30000);

} // namespace xtas
