// xtas experiment architectures (Table 1, docs/cluster.md) on a tiny synthetic dataset, 1 epoch,
// rows tcn and mstcnpp10 (whatever architectures this build has): the rows and their configs,
// the plan (rows x seeds runs in one wave), the Slurm script, the table (rows in table order,
// mean and std over the seeds' records, parameter counts), a rerun skipping finished runs, local
// == by index + collect byte for byte, collect naming what is missing (exit 1), --archs errors and
// Ctrl-C. Every test function runs alone too: the local run is made by whichever needs it first.
#include "data/dataset.h"
#include "eval/seedstats.h"
#include "experiments/architectureexperiment.h"
#include "testutil.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLocale>
#include <QTemporaryDir>
#include <QtTest>

#include <algorithm>

using xtas::test::Run;
using xtas::test::runXtas;

namespace {

QJsonObject readJson(const QString &path) { return QJsonDocument::fromJson(xtas::test::readFile(path)).object(); }

QString names(const xtas::ExperimentPlan &plan)
{
    QStringList n;
    for (const xtas::PlannedRun &r : plan.runs)
        n << r.name;
    return n.join(QLatin1Char(' '));
}

} // namespace

class TestArchitectureExperiment : public QObject {
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QString m_data;
    QString path(const QString &name) const { return m_dir.filePath(name); }
    QString local() const { return path(QStringLiteral("local")); }
    // The rows given out of table order on purpose: the plan and the table keep the table's.
    QStringList args(const QString &epochs = QStringLiteral("1")) const
    {
        return {QStringLiteral("experiment"), QStringLiteral("architectures"), QStringLiteral("--data"), m_data, QStringLiteral("--seeds"),
                QStringLiteral("1,2"), QStringLiteral("--epochs"), epochs, QStringLiteral("--threads"), QStringLiteral("1"),
                QStringLiteral("--archs"), QStringLiteral("mstcnpp10,tcn")};
    }
    // The local run (every index, then collect), made once by the first test that needs it.
    void makeLocal()
    {
        if (QFileInfo::exists(QDir(local()).filePath(QStringLiteral("table.json"))))
            return;
        const Run r = runXtas(args() << QStringLiteral("--out") << local());
        QVERIFY2(r.code == 0, qPrintable(r.err));
        QVERIFY2(r.err.contains(QLatin1String("2 rows x 2 seeds, 1 epoch, 1 thread on cpu")), qPrintable(r.err));
        QVERIFY2(r.out.startsWith(QLatin1String("# Architecture selection (hand validation split)")), qPrintable(r.out));
    }

private Q_SLOTS:
    void initTestCase()
    {
        QVERIFY(m_dir.isValid());
        m_data = path(QStringLiteral("ds"));
        const Run r = xtas::test::synthTinyStudyDataset(m_data);
        QVERIFY2(r.code == 0, qPrintable(r.err));
    }

    void rowsAndPlan()
    {
        // Table 1's rows in order, each ModelConfig::defaults of its architecture.
        QCOMPARE(xtas::architectureRowIds(), (QStringList{QStringLiteral("bilstm"), QStringLiteral("tcn"), QStringLiteral("asformer"),
                                                          QStringLiteral("mstcnpp10"), QStringLiteral("mstcnpp12"), QStringLiteral("mstcnpp14")}));
        const auto &rows = xtas::architectureRows();
        for (const QString &arch : {QStringLiteral("bilstm"), QStringLiteral("tcn"), QStringLiteral("asformer")}) {
            const auto it = std::find_if(rows.begin(), rows.end(), [&](const xtas::ArchitectureRow &r) { return r.id == arch; });
            QVERIFY(it != rows.end());
            QCOMPARE(it->config.toJson(), xtas::ModelConfig::defaults(arch).toJson());
        }
        QCOMPARE(rows[1].config.stages, 1);
        for (int k = 0; k < 3; ++k) {
            xtas::ModelConfig c = xtas::ModelConfig::defaults(QStringLiteral("mstcnpp"));
            c.layersPG = c.layersR = 10 + 2 * k;
            QCOMPARE(rows[std::size_t(3 + k)].config.toJson(), c.toJson());
        }

        // One run per (row, seed), row by row in table order, all in wave 1 without dependencies.
        xtas::ArchitectureOptions o;
        o.dataset = m_data;
        o.seeds = {1, 2};
        o.rows = {QStringLiteral("mstcnpp10"), QStringLiteral("tcn")};
        xtas::ExperimentPlan plan = xtas::architecturePlan(o);
        QCOMPARE(plan.experiment, QStringLiteral("architectures"));
        QCOMPARE(plan.check(), QString());
        QCOMPARE(names(plan), QStringLiteral("tcn_s1 tcn_s2 mstcnpp10_s1 mstcnpp10_s2"));
        QCOMPARE(plan.waves(), (std::vector<int>{0, 0, 0, 0}));
        for (const xtas::PlannedRun &r : plan.runs)
            QVERIFY(r.after.empty());
        QCOMPARE(plan.runs[2].what, QStringLiteral("MS-TCN++ (10 layers), seed 1"));
        // The default: every row, 6 x 3 = 18 runs, one wave.
        xtas::ArchitectureOptions all;
        plan = xtas::architecturePlan(all);
        QCOMPARE(int(plan.runs.size()), 18);
        QCOMPARE(plan.waves(), std::vector<int>(18, 0));
        QCOMPARE(plan.runs.front().name, QStringLiteral("bilstm_s42"));
        QCOMPARE(plan.runs.back().name, QStringLiteral("mstcnpp14_s456"));

        // Selections: unknown ids and duplicates named; a row whose architecture the build lacks is
        // refused only when selected.
        QCOMPARE(xtas::checkArchitectureSelection({QStringLiteral("tcn"), QStringLiteral("mstcnpp12")}), QString());
        const QString bad = xtas::checkArchitectureSelection({QStringLiteral("tcn"), QStringLiteral("lstm"), QStringLiteral("tcn")});
        QVERIFY2(bad.contains(QLatin1String("unknown row \"lstm\"")) && bad.contains(QLatin1String("tcn given twice")), qPrintable(bad));
        QVERIFY(!xtas::checkArchitectureSelection({}).isEmpty());
        const QStringList without{QStringLiteral("mstcnpp"), QStringLiteral("mstcn"), QStringLiteral("tcn")};
        QCOMPARE(xtas::unavailableArchitectures({QStringLiteral("tcn"), QStringLiteral("mstcnpp10")}, without), QString());
        const QString missing = xtas::unavailableArchitectures(xtas::architectureRowIds(), without);
        QVERIFY2(missing.contains(QLatin1String("bilstm (architecture \"bilstm\")")) && missing.contains(QLatin1String("asformer (architecture \"asformer\")")) &&
                     !missing.contains(QLatin1String("tcn (")) && missing.contains(QLatin1String("mstcnpp, mstcn, tcn")),
                 qPrintable(missing));
    }

    void sbatchScript()
    {
        const QString dir = path(QStringLiteral("slurm"));
        const Run r = runXtas(args() << QStringLiteral("--slurm") << dir << QStringLiteral("--no-submit"));
        QVERIFY2(r.code == 0, qPrintable(r.err));
        const QString canonical = QStringLiteral("experiment architectures --data %1 --seeds 1,2 --epochs 1 --archs tcn,mstcnpp10 --threads 1 --device cpu")
                                      .arg(m_data);
        QVERIFY2(r.out.contains(QStringLiteral("xtas %1 --collect %2").arg(canonical, dir)), qPrintable(r.out));
        const QString script = QString::fromUtf8(xtas::test::readFile(QDir(dir).filePath(QStringLiteral("submit.sbatch"))));
        QVERIFY2(script.contains(QLatin1String("#SBATCH --array=0-3\n")), qPrintable(script));
        QVERIFY2(script.contains(QLatin1String("0=tcn_s1 1=tcn_s2 2=mstcnpp10_s1 3=mstcnpp10_s2")), qPrintable(script));
        const QString exec = QStringLiteral("exec %1 %2 --out %3 --run-index \"$SLURM_ARRAY_TASK_ID\"\n")
                                 .arg(QFileInfo(QStringLiteral(XTAS_BIN)).absoluteFilePath(), canonical, dir);
        QVERIFY2(script.contains(exec), qPrintable(script + QLatin1String("\nexpected: ") + exec));
        // One wave: one array, nothing after it.
        QVERIFY(!QFileInfo::exists(QDir(dir).filePath(QStringLiteral("submit_2.sbatch"))));
        const QString wrapper = QString::fromUtf8(xtas::test::readFile(QDir(dir).filePath(QStringLiteral("submit.sh"))));
        QVERIFY2(!wrapper.contains(QLatin1String("--dependency")), qPrintable(wrapper));
        const QJsonArray runs = readJson(QDir(dir).filePath(QStringLiteral("plan.json"))).value(QStringLiteral("runs")).toArray();
        QCOMPARE(runs.size(), 4);
        for (const QJsonValue &v : runs)
            QCOMPARE(v.toObject().value(QStringLiteral("wave")).toInt(), 1);

        // --dropout-masks fast goes into the canonical command (the default is left out above).
        const QString fastDir = path(QStringLiteral("slurm-fast"));
        const Run fast = runXtas(args() << QStringLiteral("--dropout-masks") << QStringLiteral("fast") << QStringLiteral("--slurm") << fastDir
                                        << QStringLiteral("--no-submit"));
        QVERIFY2(fast.code == 0, qPrintable(fast.err));
        QVERIFY2(xtas::test::readFile(QDir(fastDir).filePath(QStringLiteral("submit.sbatch"))).contains("--archs tcn,mstcnpp10 --dropout-masks fast --threads 1"),
                 qPrintable(fastDir));
    }

    void dropoutMasksOfTheRows()
    {
        // --dropout-masks reaches the rows with TCN layers; bilstm and asformer have none, so their
        // configs (and run options) stay as they are and their runs are shared.
        xtas::ArchitectureOptions o;
        o.dropoutMasks = QStringLiteral("fast");
        const std::vector<xtas::ArchitectureRow> rows = xtas::selectedArchitectureRows(o);
        QCOMPARE(int(rows.size()), 6);
        for (const xtas::ArchitectureRow &row : rows) {
            const bool tcn = row.config.arch != QLatin1String("bilstm") && row.config.arch != QLatin1String("asformer");
            QCOMPARE(row.config.dropoutMasks, tcn ? QStringLiteral("fast") : QStringLiteral("torch"));
        }
        QCOMPARE(xtas::architectureRows()[1].config.dropoutMasks, QStringLiteral("torch")); // the table's rows are unchanged
    }

    void table()
    {
        makeLocal();
        if (QTest::currentTestFailed())
            return;
        auto ds = xtas::Dataset::open(m_data);
        QVERIFY2(ds.ok(), qPrintable(ds.error()));
        const QJsonObject table = readJson(QDir(local()).filePath(QStringLiteral("table.json")));
        QCOMPARE(table.value(QStringLiteral("experiment")).toString(), QStringLiteral("architectures"));
        QCOMPARE(table.value(QStringLiteral("val_split")).toString(), QStringLiteral("hand_val"));
        QCOMPARE(table.value(QStringLiteral("seeds")).toVariant().toList(), (QVariantList{1.0, 2.0}));
        const QJsonArray rows = table.value(QStringLiteral("rows")).toArray();
        QCOMPARE(rows.size(), 2);
        const QStringList ids{QStringLiteral("tcn"), QStringLiteral("mstcnpp10")};
        const QString md = QString::fromUtf8(xtas::test::readFile(QDir(local()).filePath(QStringLiteral("table.md"))));
        QVERIFY2(md.indexOf(QLatin1String("| TCN (single stage) (`tcn`) |")) < md.indexOf(QLatin1String("| MS-TCN++ (10 layers) (`mstcnpp10`) |")) &&
                     md.contains(QLatin1String("(`tcn`)")),
                 qPrintable(md));
        const QStringList keys{QStringLiteral("edit"), QStringLiteral("f1_10"), QStringLiteral("f1_25"), QStringLiteral("f1_50"), QStringLiteral("acc")};
        for (int i = 0; i < 2; ++i) {
            const QJsonObject row = rows[i].toObject();
            QCOMPARE(row.value(QStringLiteral("row")).toString(), ids[i]);
            // The parameter count of the row's config for the data's features and classes, as the trained bundles have it.
            xtas::ModelConfig c = xtas::architectureRows()[i == 0 ? 1 : 3].config;
            c.featureDim = 16;
            c.classes = ds->vocabulary.size();
            const qint64 parameters = c.parameterCount();
            QCOMPARE(qint64(row.value(QStringLiteral("parameters")).toDouble()), parameters);
            QVERIFY2(md.contains(QStringLiteral("| %1 |").arg(QLocale(QLocale::English).toString(parameters))), qPrintable(md));
            const QJsonArray seeds = row.value(QStringLiteral("seeds")).toArray();
            QCOMPARE(seeds.size(), 2);
            std::vector<QJsonObject> records;
            for (int s = 0; s < 2; ++s) {
                const QString name = QStringLiteral("%1_s%2").arg(ids[i]).arg(s + 1);
                const QString bundle = QDir(local()).filePath(QStringLiteral("bundles/") + name);
                const QJsonObject model = readJson(bundle + QStringLiteral("/model.json"));
                QCOMPARE(qint64(model.value(QStringLiteral("parameters")).toDouble()), parameters);
                const QJsonObject record = readJson(QDir(local()).filePath(QStringLiteral("runs/%1.json").arg(name)));
                QCOMPARE(record.value(QStringLiteral("index")).toInt(), 2 * i + s);
                QCOMPARE(record.value(QStringLiteral("epochs")).toInt(), 1);
                QCOMPARE(record.value(QStringLiteral("arch")).toString(), c.arch);
                QCOMPARE(record.value(QStringLiteral("model_sha256")).toString(),
                         model.value(QStringLiteral("files")).toObject().value(QStringLiteral("model.pt")).toString());
                QVERIFY(record.value(QStringLiteral("model_sha256")).toString().size() == 64);
                QCOMPARE(qint64(record.value(QStringLiteral("parameters")).toDouble()), parameters);
                // Every epoch validated on hand_val, as xtas train --val val does.
                const QJsonArray history = model.value(QStringLiteral("history")).toArray();
                QCOMPARE(history.size(), 1);
                QVERIFY(history[0].toObject().value(QStringLiteral("val")).isObject());
                const QStringList commands = record.value(QStringLiteral("commands")).toVariant().toStringList();
                QCOMPARE(commands.size(), 2);
                const QString train = QStringLiteral("xtas train --data %1 --domain hand --split train --val val %2 --epochs 1 --seed %3 --out %4")
                                          .arg(m_data, i == 0 ? QStringLiteral("--arch tcn") : QStringLiteral("--arch mstcnpp --layers-pg 10 --layers-r 10"))
                                          .arg(s + 1).arg(bundle);
                QCOMPARE(commands[0], train);
                QCOMPARE(commands[1], QStringLiteral("xtas eval --model %1 --data %2 --split hand_val").arg(bundle, m_data));
                QVERIFY(md.contains(train));
                QCOMPARE(seeds[s].toObject().value(QStringLiteral("commands")).toVariant().toStringList(), commands);
                records.push_back(record.value(QStringLiteral("scores")).toObject());
            }
            // Mean and sample std over the seeds' records, per column.
            for (const QString &k : keys) {
                const xtas::MeanStd ms = xtas::meanStd({records[0].value(k).toDouble(), records[1].value(k).toDouble()});
                QCOMPARE(row.value(QStringLiteral("mean")).toObject().value(k).toDouble(), ms.mean);
                QCOMPARE(row.value(QStringLiteral("std")).toObject().value(k).toDouble(), ms.std);
                QCOMPARE(seeds[0].toObject().value(k).toDouble(), records[0].value(k).toDouble());
            }
            const xtas::MeanStd edit = xtas::meanStd({records[0].value(QStringLiteral("edit")).toDouble(), records[1].value(QStringLiteral("edit")).toDouble()});
            QVERIFY2(md.contains(QStringLiteral("(`%1`) | %2 | %3 +- %4 |").arg(ids[i], QLocale(QLocale::English).toString(parameters))
                                     .arg(edit.mean, 0, 'f', 2).arg(edit.std, 0, 'f', 2)),
                     qPrintable(md));
        }
    }

    void rerunSkipsFinishedRuns()
    {
        makeLocal();
        if (QTest::currentTestFailed())
            return;
        const QString file = QDir(local()).filePath(QStringLiteral("table.json"));
        const QByteArray before = xtas::test::readFile(file);
        const QByteArray record = xtas::test::readFile(QDir(local()).filePath(QStringLiteral("runs/tcn_s2.json")));
        const Run r = runXtas(args() << QStringLiteral("--out") << local());
        QVERIFY2(r.code == 0, qPrintable(r.err));
        QCOMPARE(r.err.count(QLatin1String(": skipped, ")), 4);
        QVERIFY2(!r.err.contains(QLatin1String("training ->")), qPrintable(r.err));
        QCOMPARE(xtas::test::readFile(file), before);
        QCOMPARE(xtas::test::readFile(QDir(local()).filePath(QStringLiteral("runs/tcn_s2.json"))), record);
    }

    void localEqualsByIndexThenCollect()
    {
        makeLocal();
        if (QTest::currentTestFailed())
            return;
        const QString byIndex = path(QStringLiteral("by-index"));
        QDir(byIndex).removeRecursively();
        Run r = runXtas(args() << QStringLiteral("--out") << byIndex << QStringLiteral("--run-index") << QStringLiteral("4"));
        QCOMPARE(r.code, 2);
        for (int i : {3, 1, 0}) {
            r = runXtas(args() << QStringLiteral("--out") << byIndex << QStringLiteral("--run-index") << QString::number(i));
            QVERIFY2(r.code == 0, qPrintable(r.err));
        }
        // Run 2 (mstcnpp10_s1) is missing: named with its index, exit 1, no table.
        r = runXtas(args() << QStringLiteral("--collect") << byIndex);
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(QLatin1String("1 of 4 runs")) && r.err.contains(QLatin1String("mstcnpp10_s1 (run 2: no ")) &&
                     r.err.contains(QLatin1String("mstcnpp10_s1.json; no bundle)")),
                 qPrintable(r.err));
        QVERIFY2(!r.err.contains(QLatin1String("tcn_s1")), qPrintable(r.err));
        QVERIFY(!QFileInfo::exists(QDir(byIndex).filePath(QStringLiteral("table.json"))));
        r = runXtas(args() << QStringLiteral("--out") << byIndex << QStringLiteral("--run-index") << QStringLiteral("2"));
        QVERIFY2(r.code == 0, qPrintable(r.err));
        r = runXtas(args() << QStringLiteral("--collect") << byIndex);
        QVERIFY2(r.code == 0, qPrintable(r.err));
        for (const QString &file : {QStringLiteral("table.json"), QStringLiteral("table.md")}) {
            const QByteArray a = xtas::test::readFile(QDir(local()).filePath(file));
            const QByteArray b = xtas::test::readFile(QDir(byIndex).filePath(file));
            QVERIFY2(!a.isEmpty(), qPrintable(file));
            QCOMPARE(QString::fromUtf8(a).replace(local(), byIndex), QString::fromUtf8(b));
        }
        // A record that no longer describes its bundle's weights is named.
        const QString runFile = QDir(byIndex).filePath(QStringLiteral("runs/tcn_s2.json"));
        const QByteArray saved = xtas::test::readFile(runFile);
        QJsonObject edited = QJsonDocument::fromJson(saved).object();
        edited.insert(QStringLiteral("model_sha256"), QStringLiteral("0000"));
        xtas::test::writeFile(runFile, QJsonDocument(edited).toJson());
        r = runXtas(args() << QStringLiteral("--collect") << byIndex);
        xtas::test::writeFile(runFile, saved);
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(QLatin1String("tcn_s2 (run 1: ")) && r.err.contains(QLatin1String("does not describe the weights")), qPrintable(r.err));
        // Other options: every run named.
        r = runXtas(args(QStringLiteral("2")) << QStringLiteral("--collect") << byIndex);
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(QLatin1String("4 of 4 runs")) && r.err.contains(QLatin1String("epochs 1, not 2")), qPrintable(r.err));
    }

    void archsErrors()
    {
        const QString dir = path(QStringLiteral("bad-archs"));
        QStringList a = args();
        const auto withArchs = [&](const QString &archs) {
            QStringList l = a;
            l[11] = archs;
            return runXtas(l << QStringLiteral("--out") << dir);
        };
        Run r = withArchs(QStringLiteral("tcn,lstm,mstcnpp16"));
        QVERIFY2(r.code == 2 && r.err.contains(QLatin1String("--archs: unknown rows \"lstm\", \"mstcnpp16\"")), qPrintable(r.err));
        r = withArchs(QStringLiteral("tcn,mstcnpp10,tcn"));
        QVERIFY2(r.code == 2 && r.err.contains(QLatin1String("--archs: tcn given twice")), qPrintable(r.err));
        r = withArchs(QStringLiteral("x,tcn,tcn"));
        QVERIFY2(r.code == 2 && r.err.contains(QLatin1String("unknown row \"x\"")) && r.err.contains(QLatin1String("tcn given twice")), qPrintable(r.err));
        r = withArchs(QStringLiteral(","));
        QVERIFY2(r.code == 2 && r.err.contains(QLatin1String("--archs: no row given")), qPrintable(r.err));
        QVERIFY(!QFileInfo::exists(dir));
        // The cluster options as for the other experiments: --slurm needs --threads, --run-index not with --collect.
        QCOMPARE(runXtas(a.mid(0, 8) << QStringLiteral("--slurm") << dir).code, 2);
        QCOMPARE(runXtas(a << QStringLiteral("--collect") << dir << QStringLiteral("--run-index") << QStringLiteral("0")).code, 2);
    }

    void rowSeedsTakeTheFirstSeeds()
    {
        // The plan: tcn on the first of the seeds only, the other rows on all of them.
        xtas::ArchitectureOptions o;
        o.dataset = m_data;
        o.seeds = {1, 2};
        o.rows = {QStringLiteral("tcn"), QStringLiteral("mstcnpp10")};
        o.rowSeeds = {{QStringLiteral("tcn"), 1}};
        QCOMPARE(xtas::checkRowSeeds(o), QString());
        QCOMPARE(names(xtas::architecturePlan(o)), QStringLiteral("tcn_s1 mstcnpp10_s1 mstcnpp10_s2"));
        o.rowSeeds = {{QStringLiteral("tcn"), 3}, {QStringLiteral("lstm"), 1}};
        const QString bad = xtas::checkRowSeeds(o);
        QVERIFY2(bad.contains(QLatin1String("tcn=3: a row takes 1 to 2 of the seeds")) && bad.contains(QLatin1String("unknown row \"lstm\"")),
                 qPrintable(bad));

        // The command: the usage errors, then a table whose one-seed row has no spread.
        const QString dir = path(QStringLiteral("row-seeds"));
        QStringList a = args();
        a[11] = QStringLiteral("tcn");
        for (const auto &[value, message] : {std::pair{QStringLiteral("tcn=3"), QStringLiteral("--row-seeds: tcn=3: a row takes 1 to 2 of the seeds")},
                                             {QStringLiteral("tcn"), QStringLiteral("--row-seeds: \"tcn\" is not ROW=N")},
                                             {QStringLiteral("tcn=1,tcn=1"), QStringLiteral("--row-seeds: tcn given twice")}}) {
            const Run r = runXtas(QStringList(a) << QStringLiteral("--row-seeds") << value << QStringLiteral("--out") << dir);
            QVERIFY2(r.code == 2 && r.err.contains(message), qPrintable(value + QLatin1String(": ") + r.err));
        }
        QVERIFY(!QFileInfo::exists(dir));
        const Run r = runXtas(QStringList(a) << QStringLiteral("--row-seeds") << QStringLiteral("tcn=1") << QStringLiteral("--out") << dir);
        QVERIFY2(r.code == 0, qPrintable(r.err));
        QVERIFY2(r.err.contains(QLatin1String("1 run of 1 row")), qPrintable(r.err));
        QVERIFY(QFileInfo::exists(QDir(dir).filePath(QStringLiteral("runs/tcn_s1.json"))));
        QVERIFY(!QFileInfo::exists(QDir(dir).filePath(QStringLiteral("runs/tcn_s2.json"))));
        const QJsonObject row = readJson(QDir(dir).filePath(QStringLiteral("table.json"))).value(QStringLiteral("rows")).toArray().at(0).toObject();
        QCOMPARE(row.value(QStringLiteral("seeds")).toArray().size(), 1);
        QVERIFY(row.value(QStringLiteral("std")).toObject().value(QStringLiteral("edit")).isNull());
        const QJsonObject record = readJson(QDir(dir).filePath(QStringLiteral("runs/tcn_s1.json")));
        const double edit = record.value(QStringLiteral("scores")).toObject().value(QStringLiteral("edit")).toDouble();
        QCOMPARE(row.value(QStringLiteral("mean")).toObject().value(QStringLiteral("edit")).toDouble(), edit);
        const QString md = QString::fromUtf8(xtas::test::readFile(QDir(dir).filePath(QStringLiteral("table.md"))));
        const qsizetype at = md.indexOf(QLatin1String("| TCN (single stage)"));
        const QString line = md.mid(at, md.indexOf(QLatin1Char('\n'), at) - at);
        QVERIFY2(at >= 0 && line.contains(QStringLiteral("| %1 |").arg(edit, 0, 'f', 2)) && line.endsWith(QLatin1String("| 1 |")) &&
                     !line.contains(QLatin1String("+-")),
                 qPrintable(md));
        QVERIFY2(md.contains(QLatin1String("--row-seeds tcn=1")), qPrintable(md));
    }

    void interrupted()
    {
        // SIGTERM (as Ctrl-C) during training: exit 130, the bundle interrupted and resumable, no
        // record and no table; collect names the run with its bundle's state.
        const QString dir = path(QStringLiteral("interrupted"));
        QStringList a = args(QStringLiteral("500"));
        a[11] = QStringLiteral("tcn");
        a[5] = QStringLiteral("1");
        QProcess p;
        p.start(QStringLiteral(XTAS_BIN), QStringList(a) << QStringLiteral("--out") << dir);
        QVERIFY(p.waitForStarted());
        QByteArray err;
        QElapsedTimer timer;
        timer.start();
        while (!err.contains("epoch 2/500") && timer.elapsed() < 60000 && p.state() == QProcess::Running) {
            p.waitForReadyRead(100);
            err += p.readAllStandardError();
        }
        QVERIFY2(err.contains("epoch 2/500"), err.constData());
        p.terminate();
        QVERIFY(p.waitForFinished(60000));
        err += p.readAllStandardError();
        QCOMPARE(p.exitStatus(), QProcess::NormalExit);
        QVERIFY2(p.exitCode() == 130, err.constData());
        QVERIFY(!QFileInfo::exists(QDir(dir).filePath(QStringLiteral("runs/tcn_s1.json"))));
        QVERIFY(!QFileInfo::exists(QDir(dir).filePath(QStringLiteral("table.md"))));
        const QJsonObject model = readJson(QDir(dir).filePath(QStringLiteral("bundles/tcn_s1/model.json")));
        QCOMPARE(model.value(QStringLiteral("state")).toString(), QStringLiteral("interrupted"));
        const Run r = runXtas(QStringList(a) << QStringLiteral("--collect") << dir);
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(QLatin1String("tcn_s1 (run 0: no ")) && r.err.contains(QLatin1String("; bundle interrupted after ")), qPrintable(r.err));
    }
};

QTEST_GUILESS_MAIN(TestArchitectureExperiment)
#include "test_architecture_experiment.moc"
