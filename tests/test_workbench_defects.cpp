// Defects an annotator hit in a day of use (issue 16), each pinned by a test that failed before
// its fix: the Settings key, the details panel after saving, VLM suggestions that belong to
// another model's prediction, and --help without a display.
#include "inspectorpanel.h"
#include "mainwindow.h"
#include "testutil.h"
#include "timelinewidget.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTextBrowser>
#include <QtTest>

using namespace xtas;

namespace {

const QString kSample = QStringLiteral(XTAS_SOURCE_DIR "/samples/toycar");

const TimelineTrack *trackNamed(const TimelineWidget *timeline, const QString &name)
{
    for (const TimelineTrack &t : timeline->tracks())
        if (t.name == name)
            return &t;
    return nullptr;
}

QJsonObject suggestion(const Segment &s, const Vocabulary &v, const QString &suggested)
{
    return QJsonObject{{QStringLiteral("start"), s.start}, {QStringLiteral("end"), s.end}, {QStringLiteral("current"), v.name(s.label)},
                       {QStringLiteral("suggested"), suggested}, {QStringLiteral("accepted"), false}, {QStringLiteral("answer"), suggested}};
}

} // namespace

class TestWorkbenchDefects : public QObject {
    Q_OBJECT
private:
    QTemporaryDir m_dir;

    QString freshSample()
    {
        const QString ds = m_dir.filePath(QStringLiteral("toycar-%1").arg(QTest::currentTestFunction()));
        QDir(ds).removeRecursively();
        return test::copyTree(kSample, ds) ? ds : QString();
    }

private Q_SLOTS:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    // Defect 4: QKeySequence::Preferences has no key outside KDE and GNOME.
    void settingsHaveAKeyEverywhere()
    {
        MainWindow window{QString()};
        QVERIFY(window.action(QStringLiteral("settings"))->shortcuts().contains(QKeySequence(Qt::CTRL | Qt::Key_Comma)));
    }

    // Defect 3: on a view with a frame offset the inspector counted demonstration frames and the
    // table the stream's own, and their segment ends differed by one.
    void oneFrameNumbering()
    {
        const QString ds = freshSample();
        QVERIFY(!ds.isEmpty());
        MainWindow window{QString()};
        QString error;
        QVERIFY2(window.openDataset(ds, &error, true), qPrintable(error));
        const QString stream = QStringLiteral("robot_001_right");
        QVERIFY(window.selectStream(stream));
        const StreamRef ref = window.dataset().find(stream);
        const int offset = window.dataset().stream(ref).frameOffset;
        QCOMPARE(offset, 3);
        window.seek(20 + offset);
        const QString summary = window.inspector()->summaryText();
        QVERIFY2(summary.contains(QStringLiteral("Frame 20 of robot_001_right")), qPrintable(summary));
        QVERIFY2(summary.contains(QStringLiteral("demonstration frame 23")), qPrintable(summary));
        const AnnotationEditor *e = window.currentEditor();
        const int row = window.currentSegment();
        QVERIFY(row >= 0);
        const SegmentTrackModel *model = e->model();
        const int start = model->data(model->index(row, SegmentTrackModel::StartColumn)).toInt();
        const int end = model->data(model->index(row, SegmentTrackModel::EndColumn)).toInt();
        QVERIFY(start <= 20 && 20 < end);
        QVERIFY2(summary.contains(QStringLiteral("frames %1 to %2 (end excl.").arg(start).arg(end)), qPrintable(summary));
        QCOMPARE(model->headerData(SegmentTrackModel::EndColumn, Qt::Horizontal).toString(), QStringLiteral("End (excl.)"));
    }

    // Defect 6: after saving, the details panel said "ground truth" while the browser said "draft".
    void detailsSayWhatTheBrowserSays()
    {
        const QString ds = freshSample();
        QVERIFY(!ds.isEmpty());
        MainWindow window{QString()};
        QString error;
        QVERIFY2(window.openDataset(ds, &error, true), qPrintable(error));
        QVERIFY(window.selectStream(QStringLiteral("hand_001")));
        auto *details = window.findChild<QTextBrowser *>();
        QVERIFY(details);
        QVERIFY2(details->toPlainText().simplified().contains(QStringLiteral("Annotation ground truth")), qPrintable(details->toPlainText()));
        AnnotationEditor *e = window.currentEditor();
        QVERIFY(e);
        QVERIFY(e->relabel(0, (e->document().segments[0].label + 1) % window.dataset().vocabulary.size()));
        window.action(QStringLiteral("save"))->trigger();
        QVERIFY(!e->isModified());
        QVERIFY2(details->toPlainText().simplified().contains(QStringLiteral("Annotation draft")), qPrintable(details->toPlainText()));
    }

    // Defect 5: suggestions are about segments of one prediction. Those of another model's stayed
    // on the timeline (the review queue had no item for them); after inference those that still
    // fit were lost.
    void suggestionsFollowThePrediction()
    {
        const QString ds = freshSample();
        QVERIFY(!ds.isEmpty());
        MainWindow window{QString()};
        QString error;
        QVERIFY2(window.openDataset(ds, &error, true), qPrintable(error));
        const QString stream = QStringLiteral("robot_001_left");
        QVERIFY(window.selectStream(stream));
        QVERIFY2(window.runInferenceNow({stream}, &error), qPrintable(error));
        const TimelineTrack *prediction = trackNamed(window.timeline(), QStringLiteral("Prediction (left)"));
        QVERIFY(prediction);
        const Vocabulary &v = window.dataset().vocabulary;
        const Segment predicted = prediction->segments.at(2);
        // One suggestion about a segment of this prediction, one about a segment it does not have.
        Segment other{predicted.start, predicted.end + 1, predicted.label};
        const QString file = m_dir.filePath(QStringLiteral("suggestions.json"));
        test::writeFile(file, QJsonDocument(QJsonObject{{QStringLiteral("streams"), QJsonArray{QJsonObject{
                                                {QStringLiteral("stream"), stream},
                                                {QStringLiteral("suggestions"), QJsonArray{suggestion(predicted, v, QStringLiteral("idle")),
                                                                                           suggestion(other, v, QStringLiteral("flip_car"))}}}}}})
                                  .toJson());
        QVERIFY2(window.loadSuggestions(file, &error, true), qPrintable(error));
        const TimelineTrack *shown = trackNamed(window.timeline(), QStringLiteral("VLM suggestions"));
        QVERIFY(shown);
        QCOMPARE(shown->segments.size(), size_t(1));
        QCOMPARE(shown->segments[0].start, predicted.start);
        QCOMPARE(shown->segments[0].end, predicted.end);
        // The same model again: its segment is still there, so is the suggestion about it.
        QVERIFY2(window.runInferenceNow({stream}, &error), qPrintable(error));
        shown = trackNamed(window.timeline(), QStringLiteral("VLM suggestions"));
        QVERIFY(shown);
        QCOMPARE(shown->segments.size(), size_t(1));
        QCOMPARE(window.reviewQueue().items().empty(), false);
    }

    // Defect 9: --help aborted without a display; it must print and exit.
    void helpNeedsNoDisplay()
    {
        QProcess p;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        for (const QString &name : {QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("DISPLAY"), QStringLiteral("WAYLAND_DISPLAY")})
            env.remove(name);
        p.setProcessEnvironment(env);
        for (const QString &arg : {QStringLiteral("--help"), QStringLiteral("--version")}) {
            p.start(QStringLiteral(XTAS_WORKBENCH_BIN), {arg});
            QVERIFY(p.waitForFinished(-1));
            const QString out = QString::fromUtf8(p.readAllStandardOutput());
            QVERIFY2(p.exitStatus() == QProcess::NormalExit && p.exitCode() == 0, qPrintable(QString::fromUtf8(p.readAllStandardError())));
            QVERIFY2(out.contains(arg == QLatin1String("--help") ? QStringLiteral("--compare") : QStringLiteral(XTAS_VERSION_TEXT)), qPrintable(out));
        }
    }
};

QTEST_MAIN(TestWorkbenchDefects)
#include "test_workbench_defects.moc"
