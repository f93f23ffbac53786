// Experiments as plans of runs (docs/cluster.md) without a cluster: the Slurm scripts that
// --slurm --no-submit writes (arrays, dependency wiring, --run-index, threads), --run-index runs
// and --collect (a missing run is named, exit 1; the collected table equals a local run's), for
// the transfer and the intention experiment (its plan's waves and dependencies too),
// --jobs N (the runs as child processes, the same table as in process; a failed run stops the
// launching; usage errors), --dropout-masks as a run option (not reused, refused by collect, in the
// commands), a fine-tuning run made stale by its source trained again (trained again, refused by
// collect), xtas extract --shard i/n (every stream in exactly one shard, deterministic; usage
// errors), and --device (cpu works; cuda is refused on a LibTorch without CUDA).
#include "data/dataset.h"
#include "experiments/intentionexperiment.h"
#include "ml/device.h"
#include "ml/featureextractor.h"
#include "testutil.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QtTest>

#include <set>

using xtas::test::Run;
using xtas::test::runXtas;

class TestExperimentPlan : public QObject {
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QString m_data;
    QString path(const QString &name) const { return m_dir.filePath(name); }
    QStringList transferArgs() const
    {
        return {QStringLiteral("experiment"), QStringLiteral("transfer"), QStringLiteral("--data"), m_data, QStringLiteral("--seeds"),
                QStringLiteral("1,2"), QStringLiteral("--epochs"), QStringLiteral("1"), QStringLiteral("--threads"), QStringLiteral("1")};
    }
    QStringList intentionArgs() const
    {
        QStringList a = transferArgs();
        a[1] = QStringLiteral("intention");
        return a;
    }
    // For the dropout-masks tests: run I of an experiment in `dir`, a JSON file there, a bundle's masks.
    static Run runIndexIn(const QString &dir, const QStringList &args, int i)
    {
        return runXtas(QStringList(args) << QStringLiteral("--out") << dir << QStringLiteral("--run-index") << QString::number(i));
    }
    static QJsonObject jsonIn(const QString &dir, const QString &file)
    {
        return QJsonDocument::fromJson(xtas::test::readFile(QDir(dir).filePath(file))).object();
    }
    static QString masksIn(const QString &dir, const QString &bundle)
    {
        return jsonIn(dir, QStringLiteral("bundles/%1/model.json").arg(bundle)).value(QStringLiteral("config")).toObject().value(QStringLiteral("dropout_masks")).toString();
    }

private Q_SLOTS:
    void initTestCase()
    {
        QVERIFY(m_dir.isValid());
        m_data = path(QStringLiteral("ds"));
        const Run r = xtas::test::synthTinyStudyDataset(m_data);
        QVERIFY2(r.code == 0, qPrintable(r.err));
    }

    void sbatchScripts()
    {
        const QString dir = path(QStringLiteral("slurm-scripts"));
        const Run r = runXtas(transferArgs() << QStringLiteral("--slurm") << dir << QStringLiteral("--no-submit")
                                             << QStringLiteral("--sbatch-option") << QStringLiteral("--partition=gpu"));
        QVERIFY2(r.code == 0, qPrintable(r.err));
        QVERIFY2(r.out.contains(QLatin1String("not submitted")), qPrintable(r.out));
        QVERIFY2(r.out.contains(QStringLiteral("--dependency=afterok:<job id of wave 1>")), qPrintable(r.out));
        QVERIFY2(r.out.contains(QStringLiteral("--collect %1").arg(dir)), qPrintable(r.out));
        // Wave 1: Hand-Only and Robot-Only of both seeds (runs 0-3); wave 2: Human-to-Robot (4-5).
        const QString first = QString::fromUtf8(xtas::test::readFile(QDir(dir).filePath(QStringLiteral("submit.sbatch"))));
        const QString second = QString::fromUtf8(xtas::test::readFile(QDir(dir).filePath(QStringLiteral("submit_2.sbatch"))));
        QVERIFY2(first.contains(QLatin1String("#SBATCH --array=0-3\n")), qPrintable(first));
        QVERIFY2(second.contains(QLatin1String("#SBATCH --array=4-5\n")), qPrintable(second));
        for (const QString &s : {first, second}) {
            QVERIFY2(s.startsWith(QLatin1String("#!/bin/bash\n")), qPrintable(s));
            QVERIFY2(s.contains(QLatin1String("#SBATCH --cpus-per-task=1\n")), qPrintable(s));
            QVERIFY2(s.contains(QStringLiteral("#SBATCH --output=%1/logs/%A_%a.out\n").arg(dir)), qPrintable(s));
            QVERIFY2(s.contains(QLatin1String("#SBATCH --partition=gpu\n")), qPrintable(s));
            const QString exec = QStringLiteral("exec %1 experiment transfer --data %2 --seeds 1,2 --epochs 1 --batch 1 --validate-every 10 --arch mstcnpp "
                                                "--threads 1 "
                                                "--device cpu --out %3 --run-index \"$SLURM_ARRAY_TASK_ID\"\n")
                                     .arg(QFileInfo(QStringLiteral(XTAS_BIN)).absoluteFilePath(), m_data, dir);
            QVERIFY2(s.contains(exec), qPrintable(s + QLatin1String("\nexpected: ") + exec));
        }
        QVERIFY(first.contains(QLatin1String("0=hand_only_s1 1=robot_only_s1 2=hand_only_s2 3=robot_only_s2")));
        QVERIFY(second.contains(QLatin1String("4=human_to_robot_s1 5=human_to_robot_s2")));
        const QString wrapper = QString::fromUtf8(xtas::test::readFile(QDir(dir).filePath(QStringLiteral("submit.sh"))));
        QVERIFY2(wrapper.contains(QLatin1String("--dependency=afterok:$j1 --kill-on-invalid-dep=yes")), qPrintable(wrapper));
        const QJsonObject plan = QJsonDocument::fromJson(xtas::test::readFile(QDir(dir).filePath(QStringLiteral("plan.json")))).object();
        QCOMPARE(plan.value(QStringLiteral("runs")).toArray().size(), 6);
        QCOMPARE(plan.value(QStringLiteral("runs")).toArray()[4].toObject().value(QStringLiteral("after")).toArray(), QJsonArray{0});
        QVERIFY(QFileInfo(QDir(dir).filePath(QStringLiteral("logs"))).isDir());

        // --slurm without --threads, --no-submit without --slurm, --run-index with --collect: usage.
        QStringList noThreads = transferArgs().mid(0, 8);
        QCOMPARE(runXtas(noThreads << QStringLiteral("--slurm") << dir).code, 2);
        QCOMPARE(runXtas(transferArgs() << QStringLiteral("--out") << dir << QStringLiteral("--no-submit")).code, 2);
        QCOMPARE(runXtas(transferArgs() << QStringLiteral("--collect") << dir << QStringLiteral("--run-index") << QStringLiteral("0")).code, 2);
    }

    void runIndexThenCollect()
    {
        // Every run by index (in the order a cluster may pick), then collect: the local table.
        const QString local = path(QStringLiteral("local")), byIndex = path(QStringLiteral("by-index"));
        Run r = runXtas(transferArgs() << QStringLiteral("--out") << local);
        QVERIFY2(r.code == 0, qPrintable(r.err));
        // A fine-tuning run before its pretraining is refused, naming what it needs.
        r = runXtas(transferArgs() << QStringLiteral("--out") << byIndex << QStringLiteral("--run-index") << QStringLiteral("4"));
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(QLatin1String("hand_only_s1")), qPrintable(r.err));
        QCOMPARE(runXtas(transferArgs() << QStringLiteral("--out") << byIndex << QStringLiteral("--run-index") << QStringLiteral("6")).code, 2);
        for (int i : {3, 2, 1, 0, 5}) {
            r = runXtas(transferArgs() << QStringLiteral("--out") << byIndex << QStringLiteral("--run-index") << QString::number(i));
            QVERIFY2(r.code == 0, qPrintable(r.err));
        }
        // Run 4 (human_to_robot_s1) is missing: named, exit 1.
        r = runXtas(transferArgs() << QStringLiteral("--collect") << byIndex);
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(QLatin1String("1 of 6 runs")) && r.err.contains(QLatin1String("human_to_robot_s1 (run 4")), qPrintable(r.err));
        QVERIFY2(!r.err.contains(QLatin1String("human_to_robot_s2")), qPrintable(r.err));
        r = runXtas(transferArgs() << QStringLiteral("--out") << byIndex << QStringLiteral("--run-index") << QStringLiteral("4"));
        QVERIFY2(r.code == 0, qPrintable(r.err));
        r = runXtas(transferArgs() << QStringLiteral("--collect") << byIndex);
        QVERIFY2(r.code == 0, qPrintable(r.err));
        const QByteArray a = xtas::test::readFile(QDir(local).filePath(QStringLiteral("transfer.json")));
        const QByteArray b = xtas::test::readFile(QDir(byIndex).filePath(QStringLiteral("transfer.json")));
        QVERIFY(!a.isEmpty());
        QCOMPARE(QString::fromUtf8(a).replace(local, byIndex), QString::fromUtf8(b));
        // Collecting with other options names every run as made with other options.
        QStringList other = transferArgs();
        other[7] = QStringLiteral("2"); // --epochs 2
        r = runXtas(other << QStringLiteral("--collect") << byIndex);
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(QLatin1String("6 of 6 runs")) && r.err.contains(QLatin1String("epochs 1, not 2")), qPrintable(r.err));
    }

    void jobsGiveTheLocalTable()
    {
        // --jobs 2: the runs as child processes (two at a time, fine-tuning after its pretraining),
        // the same table as --jobs 1 with the same --threads.
        QStringList oneSeed = transferArgs();
        oneSeed[5] = QStringLiteral("1");
        const QString one = path(QStringLiteral("jobs-1")), two = path(QStringLiteral("jobs-2"));
        Run r = runXtas(QStringList(oneSeed) << QStringLiteral("--jobs") << QStringLiteral("1") << QStringLiteral("--out") << one);
        QVERIFY2(r.code == 0, qPrintable(r.err));
        QVERIFY2(!r.err.contains(QLatin1String("[hand_only_s1]")), qPrintable(r.err)); // in process
        r = runXtas(QStringList(oneSeed) << QStringLiteral("--jobs") << QStringLiteral("2") << QStringLiteral("--out") << two);
        QVERIFY2(r.code == 0, qPrintable(r.err));
        QVERIFY2(r.err.contains(QLatin1String("1 seed x 3 runs, 1 epoch, 2 runs at a time with 1 thread each on cpu")), qPrintable(r.err));
        QVERIFY2(r.err.contains(QStringLiteral("[hand_only_s1] Hand-Only, seed 1: training -> %1/bundles/hand_only_s1").arg(two)), qPrintable(r.err));
        const qsizetype handDone = r.err.indexOf(QLatin1String("run 0 of 3 (hand_only_s1): done"));
        const qsizetype fineTuning = r.err.indexOf(QLatin1String("run 2 of 3 (human_to_robot_s1): started"));
        QVERIFY2(handDone >= 0 && fineTuning > handDone, qPrintable(r.err));
        QVERIFY2(r.out.startsWith(QLatin1String("# Human-to-robot transfer")), qPrintable(r.out));
        for (const QString &file : {QStringLiteral("transfer.json"), QStringLiteral("transfer.md"), QStringLiteral("transfer.csv")}) {
            const QByteArray a = xtas::test::readFile(QDir(one).filePath(file));
            QVERIFY2(!a.isEmpty(), qPrintable(file));
            QCOMPARE(QString::fromUtf8(a).replace(one, two), QString::fromUtf8(xtas::test::readFile(QDir(two).filePath(file))));
        }
        // Rerunning reuses every finished run.
        r = runXtas(QStringList(oneSeed) << QStringLiteral("--jobs") << QStringLiteral("2") << QStringLiteral("--out") << two);
        QVERIFY2(r.code == 0 && r.err.count(QLatin1String(": reusing the finished ")) == 3 && !r.err.contains(QLatin1String("training ->")), qPrintable(r.err));

        // A run that fails (no such dataset): the running ones end, nothing more starts, the failed
        // run is named with its last lines, exit 1.
        QStringList noData = oneSeed;
        noData[3] = path(QStringLiteral("no-such-dataset"));
        r = runXtas(noData << QStringLiteral("--jobs") << QStringLiteral("2") << QStringLiteral("--out") << path(QStringLiteral("jobs-fail")));
        QCOMPARE(r.code, 1);
        // Both runs of the first pair fail; whichever ended first is the error, the other is named.
        const bool handFirst = r.err.contains(QLatin1String("xtas experiment transfer: run 0 of 3 (hand_only_s1) failed (exit code 1); its last lines:\n"));
        QVERIFY2(handFirst || r.err.contains(QLatin1String("xtas experiment transfer: run 1 of 3 (robot_only_s1) failed (exit code 1); its last lines:\n")),
                 qPrintable(r.err));
        QVERIFY2(r.err.contains(handFirst ? QLatin1String("Also failed: robot_only_s1.") : QLatin1String("Also failed: hand_only_s1.")), qPrintable(r.err));
        QVERIFY2(r.err.contains(QLatin1String("no-such-dataset")) && r.err.contains(QLatin1String("0 of 3 runs finished; nothing more was started")), qPrintable(r.err));
        QVERIFY2(!r.err.contains(QLatin1String("(human_to_robot_s1): started")), qPrintable(r.err));
        QVERIFY(!QFileInfo::exists(path(QStringLiteral("jobs-fail/transfer.md"))));

        // Usage errors: --jobs below 1, or with --slurm, --collect or --run-index.
        const QStringList jobs2{QStringLiteral("--jobs"), QStringLiteral("2")};
        for (const QStringList &extra : {QStringList{QStringLiteral("--jobs"), QStringLiteral("0"), QStringLiteral("--out"), two},
                                         QStringList{QStringLiteral("--jobs"), QStringLiteral("x"), QStringLiteral("--out"), two},
                                         QStringList(jobs2) << QStringLiteral("--collect") << two,
                                         QStringList(jobs2) << QStringLiteral("--slurm") << path(QStringLiteral("jobs-slurm")) << QStringLiteral("--no-submit"),
                                         QStringList(jobs2) << QStringLiteral("--out") << two << QStringLiteral("--run-index") << QStringLiteral("0")}) {
            r = runXtas(QStringList(oneSeed) << extra);
            QVERIFY2(r.code == 2 && r.err.contains(QLatin1String("--jobs")), qPrintable(extra.join(QLatin1Char(' ')) + QLatin1String(": ") + r.err));
        }
        QVERIFY(!QFileInfo::exists(path(QStringLiteral("jobs-slurm"))));
    }

    void dropoutMasksAreARunOption()
    {
        // --dropout-masks is part of every run's options: a finished run made with torch masks is
        // trained again by a fast-masks experiment, collect refuses a run made with other masks
        // (a record from before the option counts as torch), and the commands say it.
        QStringList torch = transferArgs();
        torch[5] = QStringLiteral("1");
        const QStringList fast = QStringList(torch) << QStringLiteral("--dropout-masks") << QStringLiteral("fast");
        const QString dir = path(QStringLiteral("masks"));
        const auto runIndex = [&](const QStringList &args, int i) { return runIndexIn(dir, args, i); };
        const auto json = [&](const QString &file) { return jsonIn(dir, file); };
        const auto masksOf = [&](const QString &bundle) { return masksIn(dir, bundle); };
        Run r = runIndex(torch, 0);
        QVERIFY2(r.code == 0 && r.err.contains(QLatin1String("Hand-Only, seed 1: training ->")), qPrintable(r.err));
        QCOMPARE(masksOf(QStringLiteral("hand_only_s1")), QStringLiteral("torch"));
        QCOMPARE(json(QStringLiteral("runs/hand_only_s1.json")).value(QStringLiteral("dropout_masks")).toString(), QStringLiteral("torch"));
        QVERIFY(!json(QStringLiteral("runs/hand_only_s1.json")).value(QStringLiteral("command")).toString().contains(QLatin1String("--dropout-masks")));
        // Fine-tuning with fast masks from a source trained with torch's: the run's masks, not the source's.
        r = runIndex(fast, 2);
        QVERIFY2(r.code == 0, qPrintable(r.err));
        QCOMPARE(masksOf(QStringLiteral("human_to_robot_s1")), QStringLiteral("fast"));
        QVERIFY2(json(QStringLiteral("runs/human_to_robot_s1.json")).value(QStringLiteral("command")).toString().contains(QLatin1String(" --dropout-masks fast --init ")),
                 qPrintable(json(QStringLiteral("runs/human_to_robot_s1.json")).value(QStringLiteral("command")).toString()));
        // The finished torch-masks Hand-Only run is not reused with fast masks.
        r = runIndex(fast, 0);
        QVERIFY2(r.code == 0 && r.err.contains(QLatin1String("Hand-Only, seed 1: training ->")) && !r.err.contains(QLatin1String("reusing")), qPrintable(r.err));
        QCOMPARE(masksOf(QStringLiteral("hand_only_s1")), QStringLiteral("fast"));
        const QJsonObject record = json(QStringLiteral("runs/hand_only_s1.json"));
        QCOMPARE(record.value(QStringLiteral("dropout_masks")).toString(), QStringLiteral("fast"));
        QVERIFY(record.value(QStringLiteral("command")).toString().contains(QLatin1String("--dropout-masks fast --out ")));
        // ... and the same options again reuse it.
        r = runIndex(fast, 0);
        QVERIFY2(r.code == 0 && r.err.contains(QLatin1String("Hand-Only, seed 1: reusing the finished")), qPrintable(r.err));
        // Collect with torch masks refuses the fast runs.
        r = runXtas(QStringList(torch) << QStringLiteral("--collect") << dir);
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(QLatin1String("3 of 3 runs")) && r.err.contains(QLatin1String("hand_only_s1 (run 0: ")) &&
                     r.err.contains(QLatin1String("dropout_masks fast, not torch")),
                 qPrintable(r.err));
        // A record without the field (written before the option) counts as torch masks.
        QJsonObject old = record;
        old.remove(QStringLiteral("dropout_masks"));
        xtas::test::writeFile(QDir(dir).filePath(QStringLiteral("runs/hand_only_s1.json")), QJsonDocument(old).toJson());
        r = runXtas(QStringList(fast) << QStringLiteral("--collect") << dir);
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(QLatin1String("hand_only_s1 (run 0: ")) && r.err.contains(QLatin1String("dropout_masks torch, not fast")), qPrintable(r.err));
        r = runXtas(QStringList(torch) << QStringLiteral("--collect") << dir);
        QVERIFY2(r.code == 1 && !r.err.contains(QLatin1String("hand_only_s1 (run 0: ")) && r.err.contains(QLatin1String("2 of 3 runs")), qPrintable(r.err));
        // The reproduction command of the scripts (and reports) carries it; the default is left out.
        const QString scripts = path(QStringLiteral("masks-slurm"));
        r = runXtas(QStringList(fast) << QStringLiteral("--slurm") << scripts << QStringLiteral("--no-submit"));
        QVERIFY2(r.code == 0 && r.out.contains(QLatin1String("--arch mstcnpp --dropout-masks fast --threads 1 --device cpu --collect")), qPrintable(r.out));
        QVERIFY(xtas::test::readFile(QDir(scripts).filePath(QStringLiteral("submit.sbatch"))).contains("--dropout-masks fast --threads 1"));
        r = runXtas(QStringList(torch) << QStringLiteral("--dropout-masks") << QStringLiteral("bernoulli") << QStringLiteral("--out") << dir);
        QVERIFY2(r.code == 2 && r.err.contains(QLatin1String("--dropout-masks: expected torch or fast")), qPrintable(r.err));
    }

    void fineTuningFollowsItsSource()
    {
        // A fine-tuning run records the SHA-256 of the weights it started from: once its source
        // is trained again (here for 2 epochs instead of 1), collect refuses it, naming why, and
        // the same options train it again rather than reuse it.
        QStringList once = transferArgs();
        once[5] = QStringLiteral("1");
        QStringList twice = once;
        twice[7] = QStringLiteral("2");
        const QString dir = path(QStringLiteral("source"));
        for (int i : {0, 1, 2}) {
            const Run r = runIndexIn(dir, once, i);
            QVERIFY2(r.code == 0, qPrintable(r.err));
        }
        const auto shaOf = [&](const QString &bundle) {
            return jsonIn(dir, QStringLiteral("bundles/%1/model.json").arg(bundle)).value(QStringLiteral("files")).toObject().value(QStringLiteral("model.pt")).toString();
        };
        const auto initShaOf = [&] {
            return jsonIn(dir, QStringLiteral("bundles/human_to_robot_s1/model.json")).value(QStringLiteral("init_sha256")).toString();
        };
        const QString first = shaOf(QStringLiteral("hand_only_s1"));
        QCOMPARE(first.size(), 64);
        QCOMPARE(initShaOf(), first);
        Run r = runXtas(QStringList(once) << QStringLiteral("--collect") << dir);
        QVERIFY2(r.code == 0, qPrintable(r.err));
        r = runIndexIn(dir, once, 2);
        QVERIFY2(r.code == 0 && r.err.contains(QLatin1String("Human-to-Robot, seed 1: reusing the finished")), qPrintable(r.err));

        r = runIndexIn(dir, twice, 0);
        QVERIFY2(r.code == 0 && r.err.contains(QLatin1String("Hand-Only, seed 1: training ->")), qPrintable(r.err));
        QVERIFY(shaOf(QStringLiteral("hand_only_s1")) != first);
        r = runXtas(QStringList(once) << QStringLiteral("--collect") << dir);
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(QLatin1String("human_to_robot_s1 (run 2: ")) && r.err.contains(QLatin1String("which has been trained again since")),
                 qPrintable(r.err));
        r = runIndexIn(dir, once, 2);
        QVERIFY2(r.code == 0 && r.err.contains(QLatin1String("Human-to-Robot, seed 1: training ->")) && !r.err.contains(QLatin1String("reusing")),
                 qPrintable(r.err));
        QCOMPARE(initShaOf(), shaOf(QStringLiteral("hand_only_s1")));
    }

    void intentionPlanWaves()
    {
        xtas::IntentionOptions o;
        o.dataset = m_data;
        o.seeds = {1, 2};
        o.epochs = 1;
        o.outDir = path(QStringLiteral("intention-plan"));
        const auto names = [](const xtas::ExperimentPlan &plan) {
            QStringList n;
            for (const xtas::PlannedRun &r : plan.runs)
                n << r.name;
            return n.join(QLatin1Char(' '));
        };
        // Pretraining (hand, offline and causal) in wave 1, fine-tuning in wave 2 after its seed's pretraining.
        xtas::ExperimentPlan plan = xtas::intentionPlan(o);
        QCOMPARE(plan.experiment, QStringLiteral("intention"));
        QCOMPARE(plan.check(), QString());
        QCOMPARE(names(plan), QStringLiteral("hand_only_s1 causal_hand_s1 hand_only_s2 causal_hand_s2 "
                                             "human_to_robot_s1 causal_h2r_s1 human_to_robot_s2 causal_h2r_s2"));
        QCOMPARE(plan.waves(), (std::vector<int>{0, 0, 0, 0, 1, 1, 1, 1}));
        const std::vector<std::vector<int>> after{{}, {}, {}, {}, {0}, {1}, {2}, {3}};
        for (std::size_t i = 0; i < plan.runs.size(); ++i)
            QCOMPARE(plan.runs[i].after, after[i]);
        QCOMPARE(plan.runs[5].what, QStringLiteral("causal Human-to-Robot, seed 1"));
        // With --transfer the offline models come from there: only the causal runs.
        o.transferDir = path(QStringLiteral("some-transfer"));
        plan = xtas::intentionPlan(o);
        QCOMPARE(plan.check(), QString());
        QCOMPARE(names(plan), QStringLiteral("causal_hand_s1 causal_hand_s2 causal_h2r_s1 causal_h2r_s2"));
        QCOMPARE(plan.waves(), (std::vector<int>{0, 0, 1, 1}));
        QCOMPARE(plan.runs[2].after, std::vector<int>{0});
        QCOMPARE(plan.runs[3].after, std::vector<int>{1});
    }

    void intentionDropoutMasksAreARunOption()
    {
        // As for transfer: the masks of every run trained here (fine-tuning too, whatever its source
        // used), in its record and its command; a run made with other masks is trained again.
        QStringList torch = intentionArgs();
        torch[5] = QStringLiteral("1");
        const QStringList fast = QStringList(torch) << QStringLiteral("--dropout-masks") << QStringLiteral("fast");
        const QString dir = path(QStringLiteral("intention-masks"));
        const auto runIndex = [&](const QStringList &args, int i) { return runIndexIn(dir, args, i); };
        const auto json = [&](const QString &file) { return jsonIn(dir, file); };
        const auto masksOf = [&](const QString &bundle) { return masksIn(dir, bundle); };
        Run r = runIndex(torch, 0);
        QVERIFY2(r.code == 0 && r.err.contains(QLatin1String("Hand-Only, seed 1: training ->")), qPrintable(r.err));
        QCOMPARE(masksOf(QStringLiteral("hand_only_s1")), QStringLiteral("torch"));
        r = runIndex(fast, 2); // Human-to-Robot, fine-tuned from the torch-masks Hand-Only run
        QVERIFY2(r.code == 0, qPrintable(r.err));
        QCOMPARE(masksOf(QStringLiteral("human_to_robot_s1")), QStringLiteral("fast"));
        const QJsonObject record = json(QStringLiteral("runs/human_to_robot_s1.json"));
        QCOMPARE(record.value(QStringLiteral("dropout_masks")).toString(), QStringLiteral("fast"));
        const QString command = record.value(QStringLiteral("commands")).toArray().at(0).toString();
        QVERIFY2(command.contains(QLatin1String(" --dropout-masks fast --init ")), qPrintable(command));
        r = runIndex(fast, 0);
        QVERIFY2(r.code == 0 && r.err.contains(QLatin1String("Hand-Only, seed 1: training ->")) && !r.err.contains(QLatin1String("reusing")), qPrintable(r.err));
        QCOMPARE(masksOf(QStringLiteral("hand_only_s1")), QStringLiteral("fast"));
        r = runIndex(fast, 0);
        QVERIFY2(r.code == 0 && r.err.contains(QLatin1String("Hand-Only, seed 1: reusing the finished")), qPrintable(r.err));
        // Bad values are usage errors.
        r = runXtas(QStringList(torch) << QStringLiteral("--dropout-masks") << QStringLiteral("slow") << QStringLiteral("--out") << dir);
        QVERIFY2(r.code == 2 && r.err.contains(QLatin1String("--dropout-masks: expected torch or fast, got \"slow\"")), qPrintable(r.err));
    }

    void intentionSbatchScripts()
    {
        const QString dir = path(QStringLiteral("intention-scripts"));
        Run r = runXtas(intentionArgs() << QStringLiteral("--slurm") << dir << QStringLiteral("--no-submit")
                                        << QStringLiteral("--sbatch-option") << QStringLiteral("--time=00:10:00"));
        QVERIFY2(r.code == 0, qPrintable(r.err));
        QVERIFY2(r.out.contains(QLatin1String("not submitted")), qPrintable(r.out));
        QVERIFY2(r.out.contains(QStringLiteral("sbatch --parsable --dependency=afterok:<job id of wave 1> --kill-on-invalid-dep=yes %1/submit_2.sbatch").arg(dir)),
                 qPrintable(r.out));
        QVERIFY2(r.out.contains(QStringLiteral("xtas experiment intention --data %1 --seeds 1,2 --epochs 1 --threads 1 --device cpu --collect %2").arg(m_data, dir)),
                 qPrintable(r.out));
        const QString first = QString::fromUtf8(xtas::test::readFile(QDir(dir).filePath(QStringLiteral("submit.sbatch"))));
        const QString second = QString::fromUtf8(xtas::test::readFile(QDir(dir).filePath(QStringLiteral("submit_2.sbatch"))));
        QVERIFY2(first.contains(QLatin1String("#SBATCH --array=0-3\n")), qPrintable(first));
        QVERIFY2(second.contains(QLatin1String("#SBATCH --array=4-7\n")), qPrintable(second));
        const QString exec = QStringLiteral("exec %1 experiment intention --data %2 --seeds 1,2 --epochs 1 --threads 1 --device cpu --out %3 "
                                            "--run-index \"$SLURM_ARRAY_TASK_ID\"\n")
                                 .arg(QFileInfo(QStringLiteral(XTAS_BIN)).absoluteFilePath(), m_data, dir);
        for (const QString &s : {first, second}) {
            QVERIFY2(s.contains(QLatin1String("#SBATCH --cpus-per-task=1\n")) && s.contains(QLatin1String("export OMP_NUM_THREADS=1\n")), qPrintable(s));
            QVERIFY2(s.contains(QStringLiteral("#SBATCH --output=%1/logs/%A_%a.out\n").arg(dir)), qPrintable(s));
            QVERIFY2(s.contains(QLatin1String("#SBATCH --time=00:10:00\n")), qPrintable(s));
            QVERIFY2(s.contains(exec), qPrintable(s + QLatin1String("\nexpected: ") + exec));
        }
        QVERIFY2(first.contains(QLatin1String("0=hand_only_s1 1=causal_hand_s1 2=hand_only_s2 3=causal_hand_s2")), qPrintable(first));
        QVERIFY2(second.contains(QLatin1String("4=human_to_robot_s1 5=causal_h2r_s1 6=human_to_robot_s2 7=causal_h2r_s2")), qPrintable(second));
        QVERIFY(!QFileInfo::exists(QDir(dir).filePath(QStringLiteral("submit_3.sbatch"))));
        const QString wrapper = QString::fromUtf8(xtas::test::readFile(QDir(dir).filePath(QStringLiteral("submit.sh"))));
        QVERIFY2(wrapper.contains(QStringLiteral("j2=$(sbatch --parsable --dependency=afterok:$j1 --kill-on-invalid-dep=yes %1/submit_2.sbatch)").arg(dir)),
                 qPrintable(wrapper));
        const QJsonObject plan = QJsonDocument::fromJson(xtas::test::readFile(QDir(dir).filePath(QStringLiteral("plan.json")))).object();
        QCOMPARE(plan.value(QStringLiteral("experiment")).toString(), QStringLiteral("intention"));
        const QJsonArray runs = plan.value(QStringLiteral("runs")).toArray();
        QCOMPARE(runs.size(), 8);
        QCOMPARE(runs[5].toObject().value(QStringLiteral("after")).toArray(), QJsonArray{1});
        QCOMPARE(runs[5].toObject().value(QStringLiteral("wave")).toInt(), 2);

        // --transfer goes into every task's command; only the causal runs are planned.
        const QString withTransfer = path(QStringLiteral("intention-scripts-transfer"));
        r = runXtas(intentionArgs() << QStringLiteral("--transfer") << path(QStringLiteral("some-transfer")) << QStringLiteral("--slurm") << withTransfer
                                    << QStringLiteral("--no-submit"));
        QVERIFY2(r.code == 0, qPrintable(r.err));
        const QString t1 = QString::fromUtf8(xtas::test::readFile(QDir(withTransfer).filePath(QStringLiteral("submit.sbatch"))));
        const QString t2 = QString::fromUtf8(xtas::test::readFile(QDir(withTransfer).filePath(QStringLiteral("submit_2.sbatch"))));
        QVERIFY2(t1.contains(QLatin1String("#SBATCH --array=0-1\n")) && t2.contains(QLatin1String("#SBATCH --array=2-3\n")), qPrintable(t1 + t2));
        QVERIFY2(t2.contains(QStringLiteral("--epochs 1 --transfer %1 --threads 1 --device cpu --out %2 --run-index").arg(path(QStringLiteral("some-transfer")), withTransfer)),
                 qPrintable(t2));

        // Usage errors: --slurm without --threads, --no-submit without --slurm, --run-index with --collect, a seed twice.
        QCOMPARE(runXtas(intentionArgs().mid(0, 8) << QStringLiteral("--slurm") << dir).code, 2);
        QCOMPARE(runXtas(intentionArgs() << QStringLiteral("--out") << dir << QStringLiteral("--no-submit")).code, 2);
        QCOMPARE(runXtas(intentionArgs() << QStringLiteral("--collect") << dir << QStringLiteral("--run-index") << QStringLiteral("0")).code, 2);
        QStringList twice = intentionArgs();
        twice[5] = QStringLiteral("1,1");
        r = runXtas(twice << QStringLiteral("--out") << dir);
        QVERIFY2(r.code == 2 && r.err.contains(QLatin1String("--seeds: 1 is given twice")), qPrintable(r.err));
    }

    void intentionRunIndexThenCollect()
    {
        // A local run is every index in order, then collect; by index (any order within the
        // waves, as a cluster may run them) then collect gives the same table.
        const QString local = path(QStringLiteral("intention-local")), byIndex = path(QStringLiteral("intention-by-index"));
        Run r = runXtas(intentionArgs() << QStringLiteral("--out") << local);
        QVERIFY2(r.code == 0, qPrintable(r.err));
        QVERIFY2(r.out.contains(QLatin1String("## The price of going online")), qPrintable(r.out));
        // Fine-tuning before its pretraining is refused, naming the run it needs; an index past the plan is usage.
        r = runXtas(intentionArgs() << QStringLiteral("--out") << byIndex << QStringLiteral("--run-index") << QStringLiteral("5"));
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(QLatin1String("needs the finished causal Hand-Only run of seed 1 (causal_hand_s1, run 1)")), qPrintable(r.err));
        QCOMPARE(runXtas(intentionArgs() << QStringLiteral("--out") << byIndex << QStringLiteral("--run-index") << QStringLiteral("8")).code, 2);
        for (int i : {3, 2, 1, 0, 7, 4, 6}) {
            r = runXtas(intentionArgs() << QStringLiteral("--out") << byIndex << QStringLiteral("--run-index") << QString::number(i));
            QVERIFY2(r.code == 0, qPrintable(r.err));
        }
        // Run 5 (causal_h2r_s1) is missing: named with its index, exit 1, no table.
        r = runXtas(intentionArgs() << QStringLiteral("--collect") << byIndex);
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(QLatin1String("1 of 8 runs")) && r.err.contains(QLatin1String("causal_h2r_s1 (run 5: no ")), qPrintable(r.err));
        QVERIFY2(r.err.contains(QLatin1String("causal_h2r_s1.json; no bundle)")), qPrintable(r.err));
        QVERIFY2(!r.err.contains(QLatin1String("causal_h2r_s2")), qPrintable(r.err));
        QVERIFY(!QFileInfo::exists(QDir(byIndex).filePath(QStringLiteral("intention.json"))));
        r = runXtas(intentionArgs() << QStringLiteral("--out") << byIndex << QStringLiteral("--run-index") << QStringLiteral("5"));
        QVERIFY2(r.code == 0, qPrintable(r.err));
        r = runXtas(intentionArgs() << QStringLiteral("--collect") << byIndex);
        QVERIFY2(r.code == 0, qPrintable(r.err));
        for (const QString &file : {QStringLiteral("intention.json"), QStringLiteral("intention.md"), QStringLiteral("intention.csv")}) {
            const QByteArray a = xtas::test::readFile(QDir(local).filePath(file));
            const QByteArray b = xtas::test::readFile(QDir(byIndex).filePath(file));
            QVERIFY2(!a.isEmpty(), qPrintable(file));
            QCOMPARE(QString::fromUtf8(a).replace(local, byIndex), QString::fromUtf8(b));
        }
        const QJsonObject table = QJsonDocument::fromJson(xtas::test::readFile(QDir(byIndex).filePath(QStringLiteral("intention.json")))).object();
        QCOMPARE(table.value(QStringLiteral("seeds")).toArray().size(), 2);
        QVERIFY(QFileInfo::exists(QDir(byIndex).filePath(QStringLiteral("TASK.json"))));

        // A run file that does not describe its bundle's weights any more is named.
        const QString runFile = QDir(byIndex).filePath(QStringLiteral("runs/hand_only_s2.json"));
        const QByteArray saved = xtas::test::readFile(runFile);
        QJsonObject edited = QJsonDocument::fromJson(saved).object();
        edited.insert(QStringLiteral("model_sha256"), QStringLiteral("0000"));
        xtas::test::writeFile(runFile, QJsonDocument(edited).toJson());
        r = runXtas(intentionArgs() << QStringLiteral("--collect") << byIndex);
        xtas::test::writeFile(runFile, saved);
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(QLatin1String("hand_only_s2 (run 2: ")) && r.err.contains(QLatin1String("does not describe the weights")), qPrintable(r.err));
        // Collecting with other options names every run.
        QStringList other = intentionArgs();
        other[7] = QStringLiteral("2"); // --epochs 2
        r = runXtas(other << QStringLiteral("--collect") << byIndex);
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(QLatin1String("8 of 8 runs")) && r.err.contains(QLatin1String("epochs 1, not 2")), qPrintable(r.err));
    }

    void shards()
    {
        auto ds = xtas::Dataset::open(m_data);
        QVERIFY2(ds.ok(), qPrintable(ds.error()));
        const std::vector<xtas::StreamRef> all = ds->allStreams();
        QVERIFY(all.size() > 5);
        for (int n : {1, 2, 3, 7, int(all.size()) + 2}) {
            std::multiset<QString> seen;
            for (int i = 0; i < n; ++i) {
                const auto shard = xtas::shardStreams(*ds, all, i, n);
                // Deterministic, whatever the order of the input.
                std::vector<xtas::StreamRef> reversed(all.rbegin(), all.rend());
                const auto again = xtas::shardStreams(*ds, reversed, i, n);
                QCOMPARE(again.size(), shard.size());
                for (std::size_t k = 0; k < shard.size(); ++k) {
                    QCOMPARE(ds->stream(again[k]).name, ds->stream(shard[k]).name);
                    seen.insert(ds->stream(shard[k]).name);
                }
                QVERIFY(shard.size() <= all.size() / std::size_t(n) + 1);
            }
            QCOMPARE(seen.size(), all.size());
            for (const auto &ref : all)
                QCOMPARE(int(seen.count(ds->stream(ref).name)), 1);
        }
        // Usage errors before any backbone is opened.
        for (const QString &bad : {QStringLiteral("0/0"), QStringLiteral("3/2"), QStringLiteral("x"), QStringLiteral("-1/2"), QStringLiteral("1")}) {
            const Run r = runXtas({QStringLiteral("extract"), QStringLiteral("--backbone"), path(QStringLiteral("none.pt")), QStringLiteral("--data"), m_data,
                                   QStringLiteral("--shard"), bad});
            QVERIFY2(r.code == 2 && r.err.contains(QLatin1String("--shard")), qPrintable(bad + QLatin1String(": ") + r.err));
        }
        const Run one = runXtas({QStringLiteral("extract"), QStringLiteral("--backbone"), path(QStringLiteral("none.pt")), QStringLiteral("--video"),
                                 path(QStringLiteral("v.mp4")), QStringLiteral("--out"), path(QStringLiteral("v.npy")), QStringLiteral("--shard"), QStringLiteral("0/2")});
        QCOMPARE(one.code, 2);
    }

    void device()
    {
        const QStringList train{QStringLiteral("train"), QStringLiteral("--data"), m_data, QStringLiteral("--domain"), QStringLiteral("robot"),
                                QStringLiteral("--split"), QStringLiteral("train"), QStringLiteral("--stages"), QStringLiteral("1"), QStringLiteral("--layers"),
                                QStringLiteral("2"), QStringLiteral("--maps"), QStringLiteral("4"), QStringLiteral("--epochs"), QStringLiteral("1"),
                                QStringLiteral("--threads"), QStringLiteral("1")};
        Run r = runXtas(QStringList(train) << QStringLiteral("--out") << path(QStringLiteral("dev/bad")) << QStringLiteral("--device") << QStringLiteral("gpu"));
        QCOMPARE(r.code, 2);
        QVERIFY2(r.err.contains(QLatin1String("--device: expected cpu or cuda")), qPrintable(r.err));
        const QString cpu = path(QStringLiteral("dev/cpu"));
        r = runXtas(QStringList(train) << QStringLiteral("--out") << cpu << QStringLiteral("--device") << QStringLiteral("cpu"));
        QVERIFY2(r.code == 0, qPrintable(r.err));
        QVERIFY2(r.err.contains(QLatin1String("1 thread on cpu")), qPrintable(r.err));
        r = runXtas({QStringLiteral("eval"), QStringLiteral("--model"), cpu, QStringLiteral("--data"), m_data, QStringLiteral("--split"),
                     QStringLiteral("robot_test"), QStringLiteral("--device"), QStringLiteral("cpu")});
        QVERIFY2(r.code == 0, qPrintable(r.err));
        if (xtas::cudaAvailable())
            QSKIP("this LibTorch has CUDA: the refusal of --device cuda is not testable here");
        QCOMPARE(xtas::defaultComputeDevice(), QStringLiteral("cpu"));
        for (const QStringList &args :
             {QStringList(train) << QStringLiteral("--out") << path(QStringLiteral("dev/cuda")),
              QStringList{QStringLiteral("predict"), QStringLiteral("--model"), cpu, QStringLiteral("--data"), m_data, QStringLiteral("--split"),
                          QStringLiteral("robot_test"), QStringLiteral("--out"), path(QStringLiteral("dev/pred"))},
              QStringList{QStringLiteral("extract"), QStringLiteral("--backbone"), path(QStringLiteral("none.pt")), QStringLiteral("--data"), m_data},
              transferArgs() << QStringLiteral("--out") << path(QStringLiteral("dev/transfer"))}) {
            r = runXtas(QStringList(args) << QStringLiteral("--device") << QStringLiteral("cuda"));
            QVERIFY2(r.code == 1, qPrintable(args.join(QLatin1Char(' ')) + QLatin1String(": ") + r.err));
            QVERIFY2(r.err.contains(QLatin1String("built against a LibTorch without CUDA (torch::cuda::is_available() is false)")) &&
                         r.err.contains(QLatin1String("-DCMAKE_PREFIX_PATH=/path/to/libtorch")),
                     qPrintable(r.err));
        }
        QVERIFY(!QFileInfo::exists(path(QStringLiteral("dev/cuda"))));
    }
};

QTEST_GUILESS_MAIN(TestExperimentPlan)
#include "test_experiment_plan.moc"
