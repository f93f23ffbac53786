// The mistakes study stops when asked (Ctrl-C or SIGTERM in `xtas experiment mistakes`): an
// error that says it was interrupted, and no report written.
#include "experiments/mistakesexperiment.h"
#include "testutil.h"

#include <QFileInfo>
#include <QTemporaryDir>
#include <QtTest>

#include <atomic>

class TestMistakesExperiment : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void stopsWhenCancelledAndWritesNoReport()
    {
        QTemporaryDir dir;
        const QString data = dir.filePath(QStringLiteral("ds"));
        const xtas::test::Run synth = xtas::test::synthTinyStudyDataset(data);
        QVERIFY2(synth.code == 0, qPrintable(synth.err));
        std::atomic<bool> cancel{true};
        xtas::MistakesExperimentOptions o;
        o.dataset = data;
        o.transferDir = dir.filePath(QStringLiteral("transfer"));
        o.outDir = dir.filePath(QStringLiteral("out"));
        o.cancel = &cancel;
        const auto report = xtas::runMistakesExperiment(o, [](const QString &) {});
        QVERIFY(!report);
        QVERIFY2(report.error().startsWith(QStringLiteral("interrupted")), qPrintable(report.error()));
        QVERIFY(!QFileInfo::exists(o.outDir + QStringLiteral("/mistakes.md")));
        QVERIFY(!QFileInfo::exists(o.outDir + QStringLiteral("/mistakes.json")));
        // Not cancelled, the same options get past that point (to the missing transfer bundles).
        cancel = false;
        const auto run = xtas::runMistakesExperiment(o, [](const QString &) {});
        QVERIFY(!run);
        QVERIFY2(!run.error().contains(QStringLiteral("interrupted")) && run.error().contains(o.transferDir), qPrintable(run.error()));
    }
};

QTEST_GUILESS_MAIN(TestMistakesExperiment)
#include "test_mistakes_experiment.moc"
