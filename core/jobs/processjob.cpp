#include "jobs/processjob.h"

#include <QCoreApplication>
#include <QFileInfo>
#include <QTimer>

namespace xtas {

ProcessJob::ProcessJob(QString title, QString program, QStringList arguments, QObject *parent)
    : Job(std::move(title), Lane::Process, parent), m_program(std::move(program)), m_arguments(std::move(arguments))
{
}

QString ProcessJob::commandLine() const
{
    QStringList parts{m_program};
    for (const QString &a : m_arguments)
        parts << (a.contains(QLatin1Char(' ')) ? QStringLiteral("\"%1\"").arg(a) : a);
    return parts.join(QLatin1Char(' '));
}

void ProcessJob::run()
{
    m_process = new QProcess(this);
    appendLog(QStringLiteral("$ %1").arg(commandLine()));
    connect(m_process, &QProcess::readyReadStandardOutput, this, [this] { readLines(QProcess::StandardOutput); });
    connect(m_process, &QProcess::readyReadStandardError, this, [this] { readLines(QProcess::StandardError); });
    connect(m_process, &QProcess::errorOccurred, this, [this](QProcess::ProcessError e) {
        if (e == QProcess::FailedToStart)
            finish(State::Failed, tr("%1 could not be started: %2").arg(m_program, m_process->errorString()));
    });
    connect(m_process, &QProcess::finished, this, [this](int code, QProcess::ExitStatus status) {
        readLines(QProcess::StandardOutput);
        readLines(QProcess::StandardError);
        flushPartialLines();
        m_exitCode = status == QProcess::NormalExit ? code : -1;
        // A cancel counts only when the child ended because of it (xtas exits 130 on SIGTERM; a
        // kill after the grace period is a crash); a run that finished or failed meanwhile says so.
        if (m_cancelRequested && (code == 130 || status == QProcess::CrashExit))
            finish(State::Cancelled);
        else if (status == QProcess::CrashExit)
            finish(State::Failed, tr("%1 crashed%2").arg(QFileInfo(m_program).fileName(), m_lastError.isEmpty() ? QString() : QStringLiteral(": ") + m_lastError));
        else if (code != 0)
            finish(State::Failed, m_lastError.isEmpty() ? tr("%1 exited with code %2").arg(QFileInfo(m_program).fileName()).arg(code) : m_lastError);
        else
            finish(State::Succeeded);
    });
    setProgress(-1, tr("running"));
    m_process->start(m_program, m_arguments);
}

void ProcessJob::readLines(QProcess::ProcessChannel channel)
{
    if (!m_process)
        return;
    m_process->setReadChannel(channel);
    QByteArray &partial = m_partial[channel == QProcess::StandardError ? 1 : 0];
    partial += m_process->readAll();
    int newline;
    while ((newline = partial.indexOf('\n')) >= 0) {
        const QString line = QString::fromUtf8(partial.left(newline)).trimmed();
        partial.remove(0, newline + 1);
        if (line.isEmpty())
            continue;
        // xtas prints its errors as "xtas COMMAND: message".
        if (channel == QProcess::StandardError && line.startsWith(QLatin1String("xtas ")) && line.contains(QLatin1String(": ")))
            m_lastError = line;
        appendLog(onLine(line));
    }
}

void ProcessJob::flushPartialLines()
{
    // A last line without a newline (an error printed just before exiting) still counts.
    for (int c = 0; c < 2; ++c) {
        const QString line = QString::fromUtf8(m_partial[c]).trimmed();
        m_partial[c].clear();
        if (line.isEmpty())
            continue;
        if (c == 1 && line.startsWith(QLatin1String("xtas ")) && line.contains(QLatin1String(": ")))
            m_lastError = line;
        appendLog(onLine(line));
    }
}

void ProcessJob::cancel()
{
    if (state() == State::Queued) {
        finish(State::Cancelled);
        return;
    }
    if (!m_process || m_process->state() == QProcess::NotRunning)
        return;
    m_cancelRequested = true;
    setProgress(progress(), tr("cancelling"));
    terminateChild();
}

void ProcessJob::terminateChild()
{
    m_process->terminate(); // xtas saves and exits 130
    QTimer::singleShot(m_killAfterMs, m_process, [p = m_process] {
        if (p->state() != QProcess::NotRunning)
            p->kill();
    });
}

ProcessJob::~ProcessJob()
{
    if (!m_process || m_process->state() == QProcess::NotRunning)
        return; // deleted with this object; a QProcess that runs nothing never waits
    // ~QProcess would kill the child and wait for it: the QProcess is let go instead, to end the
    // way a cancel ends it (a cancelled one has its SIGTERM and kill timer already) and delete
    // itself once the child has been reaped. Its output is read and dropped meanwhile, so the
    // child never blocks on a full pipe. It stays with the application, whose end kills what is
    // still running then.
    m_process->disconnect(this);
    if (!m_cancelRequested)
        terminateChild();
    QProcess *p = m_process;
    m_process = nullptr;
    QCoreApplication *app = QCoreApplication::instance();
    p->setParent(app && app->thread() == p->thread() ? app : nullptr);
    connect(p, &QProcess::readyReadStandardOutput, p, [p] { p->readAllStandardOutput(); });
    connect(p, &QProcess::readyReadStandardError, p, [p] { p->readAllStandardError(); });
    connect(p, &QProcess::finished, p, &QObject::deleteLater);
    connect(p, &QProcess::errorOccurred, p, [p](QProcess::ProcessError e) {
        if (e == QProcess::FailedToStart)
            p->deleteLater();
    });
}

namespace {
// The job reads the JSON progress lines (jobs/trainprogress.h), so it asks for them.
QStringList withJsonProgress(QStringList arguments)
{
    if (!arguments.contains(QStringLiteral("--progress")))
        arguments << QStringLiteral("--progress") << QStringLiteral("json");
    return arguments;
}
} // namespace

TrainJob::TrainJob(QString title, QString program, QStringList arguments, QString outBundle, QObject *parent)
    : ProcessJob(std::move(title), std::move(program), withJsonProgress(std::move(arguments)), parent), m_outBundle(std::move(outBundle))
{
}

QString TrainJob::onLine(const QString &line)
{
    const std::optional<TrainEpochLine> e = parseTrainProgress(line);
    if (!e)
        return line;
    m_history.push_back(*e);
    const int eta = int(e->etaSeconds);
    setProgress(e->epochs > 0 ? double(e->epoch) / e->epochs : -1,
                tr("epoch %1/%2, loss %3, %4 left").arg(e->epoch).arg(e->epochs).arg(e->loss, 0, 'f', 3)
                    .arg(eta >= 60 ? tr("%1 min").arg(eta / 60) : tr("%1 s").arg(eta)));
    Q_EMIT epochFinished(*e);
    return trainProgressText(*e);
}

} // namespace xtas
