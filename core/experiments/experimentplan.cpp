#include "experiments/experimentplan.h"

#include "common/atomicfile.h"
#include "common/textio.h"

#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonParseError>
#include <QProcess>
#include <QRegularExpression>

#include <algorithm>

namespace xtas {

std::vector<int> ExperimentPlan::waves() const
{
    std::vector<int> w(runs.size(), 0);
    for (std::size_t i = 0; i < runs.size(); ++i)
        for (int d : runs[i].after)
            if (d >= 0 && std::size_t(d) < i)
                w[i] = std::max(w[i], w[std::size_t(d)] + 1);
    return w;
}

QString ExperimentPlan::check() const
{
    if (runs.empty())
        return QStringLiteral("the plan has no runs");
    const std::vector<int> w = waves();
    for (std::size_t i = 0; i < runs.size(); ++i) {
        for (int d : runs[i].after)
            if (d < 0 || std::size_t(d) >= i)
                return QStringLiteral("run %1 (%2) depends on run %3, which does not come before it").arg(i).arg(runs[i].name).arg(d);
        if (i > 0 && w[i] < w[i - 1])
            return QStringLiteral("run %1 (%2) is in wave %3 after a run of wave %4").arg(i).arg(runs[i].name).arg(w[i] + 1).arg(w[i - 1] + 1);
    }
    return QString();
}

QByteArray ExperimentPlan::toJson() const
{
    const std::vector<int> w = waves();
    QJsonArray list;
    for (std::size_t i = 0; i < runs.size(); ++i) {
        QJsonArray after;
        for (int d : runs[i].after)
            after.append(d);
        list.append(QJsonObject{{QStringLiteral("index"), int(i)},
                                {QStringLiteral("name"), runs[i].name},
                                {QStringLiteral("what"), runs[i].what},
                                {QStringLiteral("wave"), w[i] + 1},
                                {QStringLiteral("after"), after}});
    }
    return QJsonDocument(QJsonObject{{QStringLiteral("experiment"), experiment}, {QStringLiteral("runs"), list}}).toJson(QJsonDocument::Indented);
}

RunRecord readRunRecord(const QString &path, const QJsonObject &key, const QJsonObject &defaults)
{
    RunRecord r;
    auto bytes = readWholeFile(path, 16 << 20);
    if (!bytes) {
        r.problem = QStringLiteral("no %1").arg(path);
        r.absent = true;
        return r;
    }
    QJsonParseError error;
    r.json = QJsonDocument::fromJson(*bytes, &error).object();
    if (error.error != QJsonParseError::NoError) {
        r.problem = QStringLiteral("%1 at offset %2: %3").arg(path).arg(error.offset).arg(error.errorString());
        return r;
    }
    QStringList other;
    for (auto it = key.begin(); it != key.end(); ++it) {
        const QJsonValue have = r.json.contains(it.key()) ? r.json.value(it.key()) : defaults.value(it.key());
        if (have != it.value())
            other << QStringLiteral("%1 %2, not %3").arg(it.key(), have.toVariant().toString(), it.value().toVariant().toString());
    }
    if (!other.isEmpty())
        r.problem = QStringLiteral("%1 was made with other options: %2").arg(path, other.join(QStringLiteral("; ")));
    return r;
}

QString shellQuote(const QString &s)
{
    if (!s.isEmpty() && s.contains(QRegularExpression(QStringLiteral("^[A-Za-z0-9_./=:,+@%-]+$"))))
        return s;
    QString q = s;
    q.replace(QLatin1Char('\''), QStringLiteral("'\\''"));
    return QLatin1Char('\'') + q + QLatin1Char('\'');
}

Expected<SlurmScripts> writeSlurmScripts(const ExperimentPlan &plan, const SlurmOptions &options)
{
    if (const QString bad = plan.check(); !bad.isEmpty())
        return makeError(QStringLiteral("%1 experiment: %2").arg(plan.experiment, bad));
    const QDir dir(options.dir);
    if (!QDir().mkpath(dir.filePath(QStringLiteral("logs"))))
        return makeError(QStringLiteral("%1: cannot create the folder").arg(dir.filePath(QStringLiteral("logs"))));
    const std::vector<int> w = plan.waves();
    const int waves = w.back() + 1;
    SlurmScripts out;
    QStringList command{shellQuote(options.program)};
    for (const QString &a : options.arguments)
        command << shellQuote(a);
    command << QStringLiteral("--run-index") << QStringLiteral("\"$SLURM_ARRAY_TASK_ID\"");
    QString wrapper = QStringLiteral("#!/bin/bash\n# Submits the %1 experiment's job arrays in %2 (written by xtas; docs/cluster.md).\nset -euo pipefail\n")
                          .arg(plan.experiment, dir.path());
    for (int k = 0; k < waves; ++k) {
        SlurmArray a;
        a.first = int(std::find(w.begin(), w.end(), k) - w.begin());
        a.last = int(w.rend() - std::find(w.rbegin(), w.rend(), k)) - 1;
        a.script = dir.filePath(k == 0 ? QStringLiteral("submit.sbatch") : QStringLiteral("submit_%1.sbatch").arg(k + 1));
        QStringList names;
        for (int i = a.first; i <= a.last; ++i)
            names << QStringLiteral("%1=%2").arg(i).arg(plan.runs[std::size_t(i)].name);
        QString s = QStringLiteral("#!/bin/bash\n");
        s += QStringLiteral("#SBATCH --job-name=xtas-%1-%2\n").arg(plan.experiment).arg(k + 1);
        s += QStringLiteral("#SBATCH --array=%1-%2\n").arg(a.first).arg(a.last);
        s += QStringLiteral("#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=%1\n").arg(options.threads);
        s += QStringLiteral("#SBATCH --output=%1/%A_%a.out\n").arg(dir.filePath(QStringLiteral("logs")));
        for (const QString &o : options.sbatchOptions)
            s += QStringLiteral("#SBATCH %1\n").arg(o);
        s += QStringLiteral("# xtas experiment %1, wave %2 of %3: one task per run (task id = run index):\n#   %4\n")
                 .arg(plan.experiment).arg(k + 1).arg(waves).arg(names.join(QStringLiteral(" ")));
        if (k > 0)
            s += QStringLiteral("# Needs wave %1: submit.sh submits it with --dependency=afterok:<the job id of wave %1>.\n").arg(k);
        s += QStringLiteral("# --threads is fixed: torch is deterministic for a fixed thread count, so the table equals a local run's.\n");
        s += QStringLiteral("set -euo pipefail\nexport OMP_NUM_THREADS=%1\n").arg(options.threads);
        s += QStringLiteral("exec %1\n").arg(command.join(QLatin1Char(' ')));
        if (auto ok = writeFileAtomically(a.script, s.toUtf8()); !ok)
            return Error{ok.error()};
        QFile::setPermissions(a.script, QFile::permissions(a.script) | QFileDevice::ExeOwner | QFileDevice::ExeUser);
        if (k == 0) {
            out.commands << QStringLiteral("sbatch --parsable %1").arg(shellQuote(a.script));
            wrapper += QStringLiteral("j1=$(sbatch --parsable %1); j1=${j1%%;*}; echo \"wave 1: job $j1\"\n").arg(shellQuote(a.script));
        } else {
            out.commands << QStringLiteral("sbatch --parsable --dependency=afterok:<job id of wave %1> --kill-on-invalid-dep=yes %2").arg(k).arg(shellQuote(a.script));
            wrapper += QStringLiteral("j%1=$(sbatch --parsable --dependency=afterok:$j%2 --kill-on-invalid-dep=yes %3); j%1=${j%1%%;*}; echo \"wave %1: job $j%1\"\n")
                           .arg(k + 1).arg(k).arg(shellQuote(a.script));
        }
        out.arrays.push_back(a);
    }
    out.wrapper = dir.filePath(QStringLiteral("submit.sh"));
    if (auto ok = writeFileAtomically(out.wrapper, wrapper.toUtf8()); !ok)
        return Error{ok.error()};
    QFile::setPermissions(out.wrapper, QFile::permissions(out.wrapper) | QFileDevice::ExeOwner | QFileDevice::ExeUser);
    if (auto ok = writeFileAtomically(dir.filePath(QStringLiteral("plan.json")), plan.toJson()); !ok)
        return Error{ok.error()};
    return out;
}

Expected<QStringList> submitSlurmScripts(const SlurmScripts &scripts, const std::function<void(const QString &)> &log)
{
    QStringList ids;
    for (std::size_t k = 0; k < scripts.arrays.size(); ++k) {
        QStringList args{QStringLiteral("--parsable")};
        if (k > 0)
            args << QStringLiteral("--dependency=afterok:%1").arg(ids.back()) << QStringLiteral("--kill-on-invalid-dep=yes");
        args << scripts.arrays[k].script;
        QProcess p;
        p.start(QStringLiteral("sbatch"), args);
        if (!p.waitForStarted(30000))
            return makeError(QStringLiteral("sbatch: cannot start it (%1); is this a Slurm login node? The scripts are written: %2")
                                 .arg(p.errorString(), scripts.wrapper));
        p.waitForFinished(120000);
        const QString stdOut = QString::fromUtf8(p.readAllStandardOutput()).trimmed();
        const QString stdErr = QString::fromUtf8(p.readAllStandardError()).trimmed();
        if (p.exitStatus() != QProcess::NormalExit || p.exitCode() != 0)
            return makeError(QStringLiteral("sbatch %1 failed (exit %2): %3").arg(args.join(QLatin1Char(' '))).arg(p.exitCode()).arg(stdErr.isEmpty() ? stdOut : stdErr));
        const QString id = stdOut.section(QLatin1Char(';'), 0, 0).trimmed();
        bool ok = false;
        id.toLongLong(&ok);
        if (!ok)
            return makeError(QStringLiteral("sbatch %1: expected a job id from --parsable, got \"%2\"").arg(args.join(QLatin1Char(' ')), stdOut.left(60)));
        ids << id;
        if (log)
            log(QStringLiteral("submitted %1 (runs %2-%3) as job %4%5")
                    .arg(scripts.arrays[k].script).arg(scripts.arrays[k].first).arg(scripts.arrays[k].last).arg(id)
                    .arg(k > 0 ? QStringLiteral(", after job %1").arg(ids[ids.size() - 2]) : QString()));
    }
    return ids;
}

} // namespace xtas
