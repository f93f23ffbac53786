// Experiments as plans of runs (docs/cluster.md) without a cluster: the Slurm scripts that
// --slurm --no-submit writes (arrays, dependency wiring, --run-index, threads), --run-index runs
// and --collect (a missing run is named, exit 1; the collected table equals a local run's),
// xtas extract --shard i/n (every stream in exactly one shard, deterministic; usage errors), and
// --device (cpu works; cuda is refused on a LibTorch without CUDA).
#include "data/dataset.h"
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

private Q_SLOTS:
    void initTestCase()
    {
        QVERIFY(m_dir.isValid());
        m_data = path(QStringLiteral("ds"));
        const Run r = runXtas({QStringLiteral("synth"), QStringLiteral("--out"), m_data, QStringLiteral("--no-video"), QStringLiteral("--hand-train"),
                               QStringLiteral("3"), QStringLiteral("--hand-val"), QStringLiteral("2"), QStringLiteral("--robot-train"), QStringLiteral("2"),
                               QStringLiteral("--robot-val"), QStringLiteral("2"), QStringLiteral("--robot-test"), QStringLiteral("2"),
                               QStringLiteral("--robot-cal"), QStringLiteral("2"), QStringLiteral("--feature-dim"), QStringLiteral("16"),
                               QStringLiteral("--length-scale"), QStringLiteral("0.3")});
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
            const QString exec = QStringLiteral("exec %1 experiment transfer --data %2 --seeds 1,2 --epochs 1 --batch 1 --arch mstcnpp --threads 1 "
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
        QVERIFY2(r.err.contains(QLatin1String("threads on cpu")), qPrintable(r.err));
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
