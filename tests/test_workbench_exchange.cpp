// The workbench's exchange with other tools: exporting what the window shows (unsaved edits
// included) to ELAN, CSV and Label Studio, importing a track as one undo step, bad files that
// leave the editor as it was, and another annotator's folder as a comparison track whose
// disagreement and agreement follow the edits.
#include "inspectorpanel.h"
#include "interchange/eaffile.h"
#include "mainwindow.h"
#include "testutil.h"
#include "timelinewidget.h"

#include <QStandardPaths>
#include <QTemporaryDir>
#include <QUndoStack>
#include <QtTest>

using namespace xtas;

namespace {

const QString kSample = QStringLiteral(XTAS_SOURCE_DIR "/samples/toycar");
const QString kStream = QStringLiteral("hand_001");

const TimelineTrack *trackNamed(const TimelineWidget *timeline, const QString &prefix)
{
    for (const TimelineTrack &t : timeline->tracks())
        if (t.name.startsWith(prefix))
            return &t;
    return nullptr;
}

} // namespace

class TestWorkbenchExchange : public QObject {
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QString m_dataset;

    // A window on a fresh copy of the sample with hand_001 open; `relabelled` is the label the
    // first segment got (unsaved).
    std::unique_ptr<MainWindow> openWindow(int *relabelled = nullptr)
    {
        auto window = std::make_unique<MainWindow>(QString());
        window->setPrompt([](const QString &, const QString &, QMessageBox::StandardButtons) { return QMessageBox::Discard; });
        QString error;
        if (!window->openDataset(m_dataset, &error, true) || !window->selectStream(kStream) || !window->currentEditor()) {
            qWarning("cannot open %s: %s", qPrintable(m_dataset), qPrintable(error));
            return nullptr;
        }
        if (relabelled) {
            AnnotationEditor *e = window->currentEditor();
            *relabelled = (e->document().segments[0].label + 1) % window->dataset().vocabulary.size();
            if (!e->relabel(0, *relabelled))
                return nullptr;
        }
        return window;
    }

private Q_SLOTS:
    void init()
    {
        QStandardPaths::setTestModeEnabled(true);
        m_dataset = m_dir.filePath(QStringLiteral("toycar-%1").arg(QTest::currentTestFunction()));
        QDir(m_dataset).removeRecursively();
        QVERIFY(test::copyTree(kSample, m_dataset));
    }

    void exportHoldsWhatTheWindowShows()
    {
        int label = -1;
        auto window = openWindow(&label);
        QVERIFY(window);
        const QString eaf = m_dir.filePath(QStringLiteral("shown.eaf"));
        QString error;
        QVERIFY2(window->exportAnnotation(eaf, &error), qPrintable(error));
        QFile f(eaf);
        QVERIFY(f.open(QIODevice::ReadOnly));
        auto tiers = parseEaf(f.readAll(), eaf);
        QVERIFY2(tiers, qPrintable(tiers.error()));
        QCOMPARE(tiers->front().id, QStringLiteral("ground truth"));
        QCOMPARE(tiers->front().annotations.front().value, window->dataset().vocabulary.name(label)); // the unsaved edit
        QVERIFY(!window->exportAnnotation(m_dir.filePath(QStringLiteral("shown.srt")), &error));
        QVERIFY2(error.contains(QStringLiteral("unknown format")), qPrintable(error));
    }

    void importIsOneUndoStep_data()
    {
        QTest::addColumn<QString>("suffix");
        QTest::newRow("eaf") << QStringLiteral("eaf");
        QTest::newRow("csv") << QStringLiteral("csv");
        QTest::newRow("labelstudio") << QStringLiteral("json");
    }
    void importIsOneUndoStep()
    {
        QFETCH(QString, suffix);
        int label = -1;
        auto window = openWindow(&label);
        QVERIFY(window);
        AnnotationEditor *e = window->currentEditor();
        const FrameLabels edited = e->document().labels();
        const QString file = m_dir.filePath(QStringLiteral("track.") + suffix);
        QString error;
        QVERIFY2(window->exportAnnotation(file, &error), qPrintable(error));
        e->undoStack()->undo(); // back to the file's labels
        QVERIFY(e->document().labels() != edited);
        const int steps = e->undoStack()->index();
        QVERIFY2(window->importAnnotation(file, QStringLiteral("ground truth"), &error), qPrintable(error));
        QCOMPARE(e->document().labels(), edited);
        QCOMPARE(e->document().segments.front().source, Provenance::Import);
        QCOMPARE(e->undoStack()->index(), steps + 1);
        QVERIFY(e->isModified());
        e->undoStack()->undo();
        QVERIFY(e->document().labels() != edited);
    }

    void badFilesLeaveTheEditorAsItWas()
    {
        auto window = openWindow();
        QVERIFY(window);
        AnnotationEditor *e = window->currentEditor();
        const FrameLabels before = e->document().labels();
        const QString csv = m_dir.filePath(QStringLiteral("bad.csv"));
        test::writeFile(csv, "start_frame,end_frame,label\n0,50,pick_wheel\n50,80,juggle\n");
        QString error;
        QVERIFY(!window->importAnnotation(csv, QString(), &error));
        QVERIFY2(error.contains(csv) && error.contains(QStringLiteral("\"juggle\"")), qPrintable(error));
        const QString eaf = m_dir.filePath(QStringLiteral("x.eaf"));
        QVERIFY(window->exportAnnotation(eaf, &error));
        QVERIFY(!window->importAnnotation(eaf, QStringLiteral("no such tier"), &error));
        QVERIFY2(error.contains(QStringLiteral("no tier \"no such tier\"")), qPrintable(error));
        QCOMPARE(e->document().labels(), before);
        QCOMPARE(e->undoStack()->count(), 0);
        QVERIFY(!e->isModified());
    }

    void comparisonFollowsTheEdits()
    {
        // Another annotator: the same ground truth with the first 60 frames of hand_001 as "adjust_part".
        const QString other = m_dir.filePath(QStringLiteral("annotator2"));
        QVERIFY(test::copyTree(m_dataset + QStringLiteral("/groundTruth"), other));
        QFile f(other + QStringLiteral("/hand_001.txt"));
        QVERIFY(f.open(QIODevice::ReadOnly));
        QByteArrayList lines = f.readAll().split('\n');
        f.close();
        for (int i = 0; i < 60; ++i)
            lines[i] = "adjust_part";
        test::writeFile(other + QStringLiteral("/hand_001.txt"), lines.join('\n'));

        auto window = openWindow();
        QVERIFY(window);
        QString error;
        QVERIFY2(window->loadComparison(other, &error, true), qPrintable(error));
        QVERIFY(window->action(QStringLiteral("closeComparison"))->isEnabled());
        const TimelineTrack *compared = trackNamed(window->timeline(), QStringLiteral("Compared (annotator2)"));
        QVERIFY(compared);
        QCOMPARE(compared->segments.front().end, 60);
        const TimelineTrack *disagreement = trackNamed(window->timeline(), QStringLiteral("Disagreement"));
        QVERIFY(disagreement);
        QCOMPARE(disagreement->segments.size(), size_t(1));
        QCOMPARE(disagreement->segments[0].start, 0);
        QCOMPARE(disagreement->segments[0].end, 60);
        QString summary = window->comparisonSummary();
        QVERIFY2(summary.contains(QStringLiteral("Agreement with annotator2")) && summary.contains(QStringLiteral("kappa")), qPrintable(summary));
        QVERIFY2(!summary.contains(QStringLiteral("Acc 100.00")), qPrintable(summary));
        QVERIFY(window->inspector()->summaryText().contains(QStringLiteral("Agreement with annotator2")));

        // Agreeing with the other annotator.
        AnnotationEditor *e = window->currentEditor();
        QVERIFY(e->assign(0, 60, window->dataset().vocabulary.id(QStringLiteral("adjust_part")), Provenance::Human, QStringLiteral("agree")));
        disagreement = trackNamed(window->timeline(), QStringLiteral("Disagreement"));
        QVERIFY(disagreement);
        QVERIFY(disagreement->segments.empty());
        summary = window->comparisonSummary();
        QVERIFY2(summary.contains(QStringLiteral("Acc 100.00")) && summary.contains(QStringLiteral("kappa 1.000")), qPrintable(summary));

        window->closeComparison();
        QVERIFY(!trackNamed(window->timeline(), QStringLiteral("Compared")));
        QVERIFY(window->comparisonSummary().isEmpty());
        QVERIFY(!window->loadComparison(m_dir.filePath(QStringLiteral("nowhere")), &error, true));
    }
};

QTEST_MAIN(TestWorkbenchExchange)
#include "test_workbench_exchange.moc"
