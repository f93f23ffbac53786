// The transfer and the intention experiment through a real one-node Slurm cluster
// (docs/cluster.md): Debian's munged, slurmctld and slurmd started here as root without systemd,
// with a private munge key and socket and a slurm.conf in a temporary folder (SLURM_CONF), free
// ports, no accounting, no cgroups. A tiny experiment is submitted with `xtas experiment transfer
// --slurm DIR` (or `intention`; two job arrays, the fine-tuning one after the first with
// --dependency=afterok), waited for by polling squeue, collected with --collect DIR and compared
// with the same experiment run locally: the tables are equal. The daemons this test started are stopped at the end, also after a failure.
// Skips (with the reason) when not root, when a package is missing, or when a slurmctld it did
// not start is running.
#include "testutil.h"

#include <QDirIterator>
#include <QRegularExpression>
#include <QElapsedTimer>
#include <QHostInfo>
#include <QProcess>
#include <QStandardPaths>
#include <QTcpServer>
#include <QTemporaryDir>
#include <QtTest>

#include <memory>
#include <random>
#include <unistd.h>

using xtas::test::Run;
using xtas::test::runXtas;

namespace {

// A daemon run in the foreground as a child of the test, stopped by SIGTERM (then SIGKILL).
struct Daemon {
    QString name;
    std::unique_ptr<QProcess> process;
    void stop()
    {
        if (!process || process->state() == QProcess::NotRunning)
            return;
        process->terminate();
        if (!process->waitForFinished(10000)) {
            process->kill();
            process->waitForFinished(5000);
        }
    }
};

struct Tool {
    int code = -1;
    QString out, err;
};

Tool tool(const QString &program, const QStringList &args, int timeoutMs = 30000)
{
    QProcess p;
    p.start(program, args);
    if (!p.waitForFinished(timeoutMs)) {
        p.kill();
        p.waitForFinished(2000);
    }
    return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1, QString::fromUtf8(p.readAllStandardOutput()),
            QString::fromUtf8(p.readAllStandardError())};
}

int freePort()
{
    QTcpServer s;
    if (!s.listen(QHostAddress::Any, 0))
        return -1;
    return s.serverPort();
}

// A running process whose command name is `name` (from /proc), other than our children.
bool processRunning(const QString &name)
{
    QDirIterator it(QStringLiteral("/proc"), QDir::Dirs | QDir::NoDotAndDotDot);
    while (it.hasNext()) {
        it.next();
        bool isPid = false;
        it.fileName().toInt(&isPid);
        if (!isPid)
            continue;
        QFile comm(it.filePath() + QStringLiteral("/comm"));
        if (comm.open(QIODevice::ReadOnly) && QString::fromUtf8(comm.readAll()).trimmed() == name) {
            // A zombie is not running.
            QFile stat(it.filePath() + QStringLiteral("/stat"));
            if (stat.open(QIODevice::ReadOnly) && stat.readAll().contains(") Z "))
                continue;
            return true;
        }
    }
    return false;
}

} // namespace

class TestSlurm : public QObject {
    Q_OBJECT
public:
    ~TestSlurm() override { stopCluster(); }

private:
    QTemporaryDir m_dir;
    QString m_cluster, m_data, m_host;
    std::vector<Daemon> m_daemons;
    QString path(const QString &name) const { return m_dir.filePath(name); }

    void stopCluster()
    {
        // slurmd first, then the controller, then munge.
        for (auto it = m_daemons.rbegin(); it != m_daemons.rend(); ++it)
            it->stop();
        m_daemons.clear();
    }

    QString daemonLogs() const
    {
        QString s;
        for (const QString &f : {QStringLiteral("slurmctld.log"), QStringLiteral("slurmd.log"), QStringLiteral("munge/munged.log")})
            s += QStringLiteral("--- %1\n%2\n").arg(f, QString::fromUtf8(xtas::test::readFile(QDir(m_cluster).filePath(f))).right(3000));
        return s;
    }

    bool start(const QString &name, const QString &program, const QStringList &args)
    {
        Daemon d{name, std::make_unique<QProcess>()};
        d.process->setProcessChannelMode(QProcess::MergedChannels);
        d.process->setStandardOutputFile(QDir(m_cluster).filePath(name + QStringLiteral(".out")));
        d.process->start(program, args);
        const bool ok = d.process->waitForStarted(10000);
        m_daemons.push_back(std::move(d));
        return ok;
    }

    QStringList experimentArgs(const QString &which) const
    {
        return {QStringLiteral("experiment"), which, QStringLiteral("--data"), m_data, QStringLiteral("--seeds"),
                QStringLiteral("1,2"), QStringLiteral("--epochs"), QStringLiteral("1"), QStringLiteral("--threads"), QStringLiteral("1")};
    }

    // `which` run locally and through the cluster (its two arrays, `runs` tasks): the same table.
    void throughSlurm(const QString &which, int runs, const QString &table)
    {
        const QString local = path(which + QStringLiteral("-local")), onCluster = path(which + QStringLiteral("-on-cluster"));
        const QStringList args = experimentArgs(which);
        Run r = runXtas(QStringList(args) << QStringLiteral("--out") << local);
        QVERIFY2(r.code == 0, qPrintable(r.err));

        QElapsedTimer timer;
        timer.start();
        r = runXtas(QStringList(args) << QStringLiteral("--slurm") << onCluster);
        QVERIFY2(r.code == 0, qPrintable(r.err + r.out));
        const QRegularExpressionMatch ids = QRegularExpression(QStringLiteral("submitted jobs: (\\d+) (\\d+)")).match(r.out);
        QVERIFY2(ids.hasMatch(), qPrintable(r.out));
        // The fine-tuning array waits for the first one.
        const Tool dep = tool(QStringLiteral("squeue"), {QStringLiteral("-h"), QStringLiteral("-j"), ids.captured(2), QStringLiteral("-o"), QStringLiteral("%E")});
        QVERIFY2(dep.out.isEmpty() || dep.out.contains(QStringLiteral("afterok:%1").arg(ids.captured(1))), qPrintable(dep.out + dep.err));
        // Wait for both arrays (bounded: 10 minutes). Not squeue -j: it fails once a job is purged.
        const QStringList ours{ids.captured(1), ids.captured(2)};
        int left = -1;
        for (int i = 0; i < 1200; ++i) {
            const Tool q = tool(QStringLiteral("squeue"), {QStringLiteral("-h"), QStringLiteral("-o"), QStringLiteral("%i %T %r")});
            if (q.code == 0) {
                left = 0;
                for (const QString &line : q.out.split(QLatin1Char('\n'), Qt::SkipEmptyParts))
                    left += int(ours.contains(line.section(QLatin1Char(' '), 0, 0).section(QLatin1Char('_'), 0, 0)));
                if (left == 0)
                    break;
            }
            QTest::qWait(500);
        }
        QVERIFY2(left == 0, qPrintable(QStringLiteral("jobs still queued:\n") + tool(QStringLiteral("squeue"), {}).out + daemonLogs()));
        qInfo("%s: %d runs in 2 job arrays finished %.1f s after submission", qPrintable(which), runs, timer.elapsed() / 1000.0);

        r = runXtas(QStringList(args) << QStringLiteral("--collect") << onCluster);
        QString logs;
        for (const QFileInfo &f : QDir(onCluster + QStringLiteral("/logs")).entryInfoList(QDir::Files))
            logs += QStringLiteral("--- %1\n%2\n").arg(f.fileName(), QString::fromUtf8(xtas::test::readFile(f.filePath())).right(1500));
        QVERIFY2(r.code == 0, qPrintable(r.err + logs));
        QCOMPARE(QDir(onCluster + QStringLiteral("/logs")).entryList(QDir::Files).size(), runs);
        const QString a = QString::fromUtf8(xtas::test::readFile(local + QLatin1Char('/') + table));
        const QString b = QString::fromUtf8(xtas::test::readFile(onCluster + QLatin1Char('/') + table));
        QVERIFY(!a.isEmpty());
        // The same table; only the folder differs.
        QCOMPARE(QString(a).replace(local, onCluster), b);
    }

private Q_SLOTS:
    void initTestCase()
    {
        if (::geteuid() != 0)
            QSKIP("not root: starting slurmctld, slurmd and munged needs root (CI runs this as root)");
        QStringList missing;
        for (const QString &p : {QStringLiteral("munged"), QStringLiteral("slurmctld"), QStringLiteral("slurmd"), QStringLiteral("sbatch"),
                                 QStringLiteral("squeue"), QStringLiteral("sinfo"), QStringLiteral("setpriv")})
            if (QStandardPaths::findExecutable(p).isEmpty() &&
                QStandardPaths::findExecutable(p, {QStringLiteral("/usr/sbin"), QStringLiteral("/sbin")}).isEmpty())
                missing << p;
        if (!missing.isEmpty())
            QSKIP(qPrintable(QStringLiteral("%1 not installed: apt-get install slurmctld slurmd slurm-client munge (scripts/bootstrap.sh does)")
                                 .arg(missing.join(QStringLiteral(", ")))));
        if (tool(QStringLiteral("id"), {QStringLiteral("-u"), QStringLiteral("munge")}).code != 0)
            QSKIP("no munge user (the munge package creates it)");
        if (processRunning(QStringLiteral("slurmctld")) || processRunning(QStringLiteral("slurmd")))
            QSKIP("a slurmctld or slurmd this test did not start is running: not touching someone else's cluster");
        QVERIFY(m_dir.isValid());
        m_host = QHostInfo::localHostName().section(QLatin1Char('.'), 0, 0);
        const Tool hn = tool(QStringLiteral("hostname"), {QStringLiteral("-s")});
        if (hn.code == 0 && !hn.out.trimmed().isEmpty())
            m_host = hn.out.trimmed();

        // The cluster's folder: readable by munge (the socket's folder needs x for all).
        m_cluster = path(QStringLiteral("cluster"));
        QVERIFY(QDir().mkpath(m_cluster + QStringLiteral("/munge")) && QDir().mkpath(m_cluster + QStringLiteral("/state")) &&
                QDir().mkpath(m_cluster + QStringLiteral("/spool")));
        const auto open = QFileDevice::ReadOwner | QFileDevice::WriteOwner | QFileDevice::ExeOwner | QFileDevice::ReadGroup | QFileDevice::ExeGroup |
                          QFileDevice::ReadOther | QFileDevice::ExeOther;
        QVERIFY(QFile::setPermissions(m_dir.path(), open) && QFile::setPermissions(m_cluster, open) &&
                QFile::setPermissions(m_cluster + QStringLiteral("/munge"), open));
        const QString key = m_cluster + QStringLiteral("/munge/munge.key");
        {
            QByteArray bytes(128, '\0');
            std::random_device rd;
            for (char &c : bytes)
                c = char(rd());
            xtas::test::writeFile(key, bytes);
        }
        QVERIFY(QFile::setPermissions(key, QFileDevice::ReadOwner));
        const Tool chown = tool(QStringLiteral("chown"), {QStringLiteral("-R"), QStringLiteral("munge:munge"), m_cluster + QStringLiteral("/munge")});
        QVERIFY2(chown.code == 0, qPrintable(chown.err));
        const QString socket = m_cluster + QStringLiteral("/munge/munge.socket");
        const int ctldPort = freePort(), slurmdPort = freePort();
        QVERIFY(ctldPort > 0 && slurmdPort > 0 && ctldPort != slurmdPort);
        const QString conf = QStringLiteral(
            "ClusterName=xtastest\nSlurmctldHost=%1\nSlurmctldPort=%2\nSlurmdPort=%3\nSlurmUser=root\nSlurmdUser=root\n"
            "AuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket=%4\n"
            "StateSaveLocation=%5/state\nSlurmdSpoolDir=%5/spool\nSlurmctldPidFile=%5/slurmctld.pid\nSlurmdPidFile=%5/slurmd.pid\n"
            "SlurmctldLogFile=%5/slurmctld.log\nSlurmdLogFile=%5/slurmd.log\n"
            "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\nSchedulerType=sched/backfill\nSelectType=select/cons_tres\n"
            "SelectTypeParameters=CR_CPU\nSlurmdParameters=config_overrides\nReturnToService=2\nMpiDefault=none\nMailProg=/bin/true\n"
            "JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n"
            "NodeName=%1 CPUs=2 State=UNKNOWN\nPartitionName=debug Nodes=%1 Default=YES MaxTime=INFINITE State=UP\n")
                                 .arg(m_host).arg(ctldPort).arg(slurmdPort).arg(socket, m_cluster);
        const QString confPath = m_cluster + QStringLiteral("/slurm.conf");
        xtas::test::writeFile(confPath, conf.toUtf8());
        // The daemons, the client commands and the jobs (sbatch exports the environment) read it.
        qputenv("SLURM_CONF", confPath.toLocal8Bit());

        QElapsedTimer up;
        up.start();
        QVERIFY(start(QStringLiteral("munged"), QStringLiteral("setpriv"),
                      {QStringLiteral("--reuid=munge"), QStringLiteral("--regid=munge"), QStringLiteral("--clear-groups"), QStringLiteral("munged"),
                       QStringLiteral("-F"), QStringLiteral("--key-file=") + key, QStringLiteral("--socket=") + socket,
                       QStringLiteral("--pid-file=") + m_cluster + QStringLiteral("/munge/munged.pid"),
                       QStringLiteral("--log-file=") + m_cluster + QStringLiteral("/munge/munged.log"),
                       QStringLiteral("--seed-file=") + m_cluster + QStringLiteral("/munge/munged.seed")}));
        for (int i = 0; i < 100 && !QFileInfo::exists(socket) && m_daemons.back().process->state() == QProcess::Running; ++i)
            QTest::qWait(100);
        QVERIFY2(QFileInfo::exists(socket), qPrintable(QStringLiteral("munged did not create its socket:\n") + daemonLogs() +
                                                       QString::fromUtf8(xtas::test::readFile(m_cluster + QStringLiteral("/munged.out")))));
        QVERIFY(start(QStringLiteral("slurmctld"), QStringLiteral("slurmctld"), {QStringLiteral("-D"), QStringLiteral("-c")}));
        QVERIFY(start(QStringLiteral("slurmd"), QStringLiteral("slurmd"), {QStringLiteral("-D")}));
        // The node registers within a second or so; poll sinfo (bounded: 60 s).
        QString state;
        for (int i = 0; i < 240 && state != QLatin1String("idle"); ++i) {
            const Tool t = tool(QStringLiteral("sinfo"), {QStringLiteral("-h"), QStringLiteral("-o"), QStringLiteral("%T")});
            state = t.out.trimmed();
            if (state != QLatin1String("idle"))
                QTest::qWait(250);
        }
        QVERIFY2(state == QLatin1String("idle"), qPrintable(QStringLiteral("the node is \"%1\", not idle:\n").arg(state) + daemonLogs()));
        qInfo("one-node cluster on %s idle after %.1f s", qPrintable(m_host), up.elapsed() / 1000.0);

        m_data = path(QStringLiteral("ds"));
        const Run r = xtas::test::synthTinyStudyDataset(m_data);
        QVERIFY2(r.code == 0, qPrintable(r.err));
    }

    void cleanupTestCase() { stopCluster(); }

    void transferThroughSlurm() { throughSlurm(QStringLiteral("transfer"), 6, QStringLiteral("transfer.json")); }

    // Hand pretraining (offline and causal) in the first array, fine-tuning and scoring in the second.
    void intentionThroughSlurm() { throughSlurm(QStringLiteral("intention"), 8, QStringLiteral("intention.json")); }
};

QTEST_GUILESS_MAIN(TestSlurm)
#include "test_slurm.moc"
