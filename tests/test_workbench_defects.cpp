// Defects an annotator hit in a day of use (issue 16), each pinned by a test that failed before
// its fix: one frame numbering, the Settings key, VLM suggestions that belong to another model's
// prediction, the details panel after saving, fine-tuned bundles without calibration, a broken
// label file that was a dead end, and --help without a display.
#include "finetunedialog.h"
#include "inspectorpanel.h"
#include "jobs/jobqueue.h"
#include "mainwindow.h"
#include "reviewpanel.h"
#include "synth/synthesizer.h"
#include "testutil.h"
#include "timelinewidget.h"

#include <QComboBox>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineEdit>
#include <QSignalSpy>
#include <QStandardItemModel>
#include <QStandardPaths>
#include <QStatusBar>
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

    // Defect 7: a fine-tuned bundle was not calibrated, its set-size track silently missing and
    // set-safe still chosen.
    void fineTuningCalibratesTheBundle()
    {
        QTemporaryDir dir;
        SynthConfig c;
        c.handTrain = 1;
        c.handVal = 1;
        c.robotTrain = 1;
        c.robotVal = 1;
        c.robotTest = 1;
        c.robotCal = 1;
        c.lengthScale = 0.2;
        c.videos = false;
        const QString ds = dir.filePath(QStringLiteral("ds"));
        QVERIFY(Synthesizer(c).run(ds).ok());
        auto dataset = Dataset::open(ds);
        QVERIFY(dataset);
        FineTuneDialog dialog(*dataset, dir.filePath(QStringLiteral("models/hand-ft-20261217-0930")), 0);
        QCOMPARE(dialog.calibrationBox()->currentData().toString(), QStringLiteral("robot_cal"));
        QVERIFY2(!QFileInfo(dialog.outputBundle()).fileName().contains(QStringLiteral("-ft-20261217-0930")), qPrintable(dialog.outputBundle()));
        QVERIFY(QFileInfo(dialog.outputBundle()).fileName().startsWith(QStringLiteral("hand-ft-")));
        const QStringList cal = dialog.calibrationArguments();
        QCOMPARE(cal.mid(0, 3), (QStringList{QStringLiteral("calibrate"), QStringLiteral("--model"), dialog.outputBundle()}));
        QCOMPARE(cal.mid(cal.indexOf(QStringLiteral("--cal")), 2), (QStringList{QStringLiteral("--cal"), QStringLiteral("robot_cal")}));
        QCOMPARE(cal.mid(cal.indexOf(QStringLiteral("--val")), 2), (QStringList{QStringLiteral("--val"), QStringLiteral("robot_val")}));
        dialog.calibrationBox()->setCurrentIndex(dialog.calibrationBox()->findData(QStringLiteral("robot_train")));
        QVERIFY(dialog.validate().contains(QStringLiteral("training split")));
        dialog.calibrationBox()->setCurrentIndex(0);
        QVERIFY(dialog.calibrationArguments().isEmpty());
        dialog.valBox()->setCurrentIndex(dialog.valBox()->findData(QStringLiteral("robot_train")));
        QVERIFY(dialog.validate().contains(QStringLiteral("validation split is the training split")));
        // The default dropout masks say what xtas train will do: the source's, or torch's without one.
        QCOMPARE(dialog.dropoutMasksBox()->itemText(0), QStringLiteral("as the source bundle"));
        dialog.sourceEdit()->clear();
        QCOMPARE(dialog.dropoutMasksBox()->itemText(0), QStringLiteral("torch (default)"));
        QVERIFY(!dialog.arguments().contains(QStringLiteral("--dropout-masks")));

        // After training succeeds the calibration runs on the new bundle, then inference is offered.
        // The "xtas" here records its arguments, so the test needs no real training.
        const QString fake = dir.filePath(QStringLiteral("fake-xtas.sh"));
        test::writeFile(fake, QStringLiteral("#!/bin/sh\necho \"$@\" >> '%1'\n").arg(dir.filePath(QStringLiteral("calls.txt"))).toUtf8());
        QFile::setPermissions(fake, QFileDevice::ReadOwner | QFileDevice::WriteOwner | QFileDevice::ExeOwner);
        qputenv("XTAS_CLI", fake.toUtf8());
        MainWindow window{QString()};
        QStringList asked;
        window.setPrompt([&asked](const QString &, const QString &text, QMessageBox::StandardButtons) {
            asked << text;
            return QMessageBox::No;
        });
        QString error;
        QVERIFY2(window.openDataset(ds, &error, true), qPrintable(error));
        QSignalSpy finished(window.jobs(), &JobQueue::jobFinished);
        window.startTraining({QStringLiteral("train"), QStringLiteral("--out"), dir.filePath(QStringLiteral("out"))}, dir.filePath(QStringLiteral("out")),
                             {QStringLiteral("calibrate"), QStringLiteral("--model"), dir.filePath(QStringLiteral("out"))});
        while (finished.size() < 2 && finished.wait(60000)) {
        }
        qunsetenv("XTAS_CLI");
        QCOMPARE(finished.size(), 2);
        QCoreApplication::processEvents(); // the offer is posted after the job ends
        const QStringList calls = QString::fromUtf8(test::readFile(dir.filePath(QStringLiteral("calls.txt")))).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
        QCOMPARE(calls.size(), 2);
        QVERIFY(calls[0].startsWith(QStringLiteral("train")));
        QVERIFY(calls[1].startsWith(QStringLiteral("calibrate --model")));
        QCOMPARE(asked.size(), 1);
        QVERIFY2(asked[0].contains(QStringLiteral("trained and calibrated")), qPrintable(asked.join(QLatin1Char('|'))));
    }

    void anUncalibratedBundleIsSaidAndDisablesSetSafe()
    {
        const QString ds = freshSample();
        QVERIFY(!ds.isEmpty());
        MainWindow window{QString()};
        QString error;
        QVERIFY2(window.openDataset(ds, &error, true), qPrintable(error));
        const QString calibrated = ds + QStringLiteral("/models/toycar-small");
        window.setModelBundle(calibrated);
        QVERIFY(window.modelIsCalibrated());
        auto *rule = window.reviewPanel()->findChild<QComboBox *>();
        QVERIFY(rule);
        const int setSafe = rule->findData(int(AcceptRule::SetSafe));
        QVERIFY(setSafe >= 0);
        rule->setCurrentIndex(setSafe);
        // The same bundle without its calibration.
        const QString plain = m_dir.filePath(QStringLiteral("uncalibrated"));
        QDir(plain).removeRecursively();
        QVERIFY(test::copyTree(calibrated, plain));
        QFile json(plain + QStringLiteral("/model.json"));
        QVERIFY(json.open(QIODevice::ReadOnly));
        QJsonObject model = QJsonDocument::fromJson(json.readAll()).object();
        json.close();
        model.remove(QStringLiteral("calibration"));
        test::writeFile(plain + QStringLiteral("/model.json"), QJsonDocument(model).toJson());
        window.setModelBundle(plain);
        QVERIFY(!window.modelIsCalibrated());
        QVERIFY(window.statusBar()->findChild<QLabel *>()); // the status line exists
        bool said = false;
        for (const QLabel *l : window.statusBar()->findChildren<QLabel *>())
            said = said || l->text().contains(QStringLiteral("not calibrated"));
        QVERIFY(said);
        QCOMPARE(rule->currentData().toInt(), int(AcceptRule::EditSafe));
        auto *items = qobject_cast<QStandardItemModel *>(rule->model());
        QVERIFY(items && !items->item(setSafe)->isEnabled());
        window.setModelBundle(calibrated);
        QVERIFY(items->item(setSafe)->isEnabled());
    }

    // Defect 8: a stream whose label file was broken was a dead end (no editing, import or export).
    void aBrokenLabelFileCanBeStartedOver_data()
    {
        QTest::addColumn<QString>("answer");
        QTest::newRow("readable part") << QStringLiteral("Start from the readable part");
        QTest::newRow("empty") << QStringLiteral("Start empty");
        QTest::newRow("declined") << QString();
    }
    void aBrokenLabelFileCanBeStartedOver()
    {
        QFETCH(QString, answer);
        const QString ds = freshSample();
        QVERIFY(!ds.isEmpty());
        // One unknown label (frame 9) and the last 5 frames missing (the dataset declares 609).
        const QString file = ds + QStringLiteral("/groundTruth/hand_001.txt");
        QByteArrayList lines = test::readFile(file).split('\n');
        lines.removeLast();
        QCOMPARE(lines.size(), 609);
        lines[9] = "dance";
        const QByteArray broken = lines.mid(0, 604).join('\n') + '\n';
        test::writeFile(file, broken);

        MainWindow window{QString()};
        QStringList offered;
        QString question;
        window.setChoice([&](const QString &, const QString &text, const QStringList &answers, const QString &) {
            offered = answers;
            question = text;
            for (int i = 0; i < answers.size(); ++i)
                if (!answer.isEmpty() && answers[i].startsWith(answer))
                    return i;
            return -1;
        });
        QString error;
        QVERIFY2(window.openDataset(ds, &error, true), qPrintable(error));
        QVERIFY(window.selectStream(QStringLiteral("hand_001")));
        QVERIFY2(question.contains(QStringLiteral("hand_001.txt")), qPrintable(question)); // says why
        QCOMPARE(offered.size(), 2); // no prediction is loaded
        QCOMPARE(offered[0], QStringLiteral("Start from the readable part (603 of 609 frames labelled)"));
        AnnotationEditor *e = window.currentEditor();
        QCOMPARE(test::readFile(file), broken); // the label file is never touched
        if (answer.isEmpty()) {
            QVERIFY(!e);
            QVERIFY(!window.action(QStringLiteral("importFrom"))->isEnabled());
            return;
        }
        QVERIFY(e);
        QCOMPARE(e->document().frameCount, 609);
        QVERIFY(window.action(QStringLiteral("importFrom"))->isEnabled());
        QVERIFY(window.action(QStringLiteral("save"))->isEnabled());
        if (answer.startsWith(QStringLiteral("Start empty"))) {
            QCOMPARE(e->document().unlabelledFrames(), 609);
            QVERIFY(!e->isModified());
            return;
        }
        const FrameLabels labels = e->document().labels();
        QCOMPARE(labels[9], kUnlabelled);
        QVERIFY(labels[8] >= 0 && labels[10] >= 0);
        for (int t = 604; t < 609; ++t)
            QCOMPARE(labels[std::size_t(t)], kUnlabelled);
        QCOMPARE(e->document().unlabelledFrames(), 6);
        QVERIFY(e->isModified()); // unsaved work until saved to annotations/
        e->undoStack()->undo();
        QCOMPARE(e->document().unlabelledFrames(), 609);
    }

    // Defect 9: a fine-tuning run that finished while the quit question was open stacked its own
    // question on it; now it waits for the answer, and is asked once the window stays open.
    void noQuestionStacksOnTheQuitQuestion()
    {
        QTemporaryDir dir;
        const QString go = dir.filePath(QStringLiteral("go"));
        const QString fake = dir.filePath(QStringLiteral("fake-xtas.sh"));
        // A "training" that ends when the test says so (the child polls; the test never sleeps).
        test::writeFile(fake, QStringLiteral("#!/bin/sh\nwhile [ ! -f '%1' ]; do sleep 0.02; done\n").arg(go).toUtf8());
        QFile::setPermissions(fake, QFileDevice::ReadOwner | QFileDevice::WriteOwner | QFileDevice::ExeOwner);
        qputenv("XTAS_CLI", fake.toUtf8());
        MainWindow window{QString()};
        QSignalSpy finished(window.jobs(), &JobQueue::jobFinished);
        int open = 0, deepest = 0;
        QStringList asked;
        window.setPrompt([&](const QString &title, const QString &, QMessageBox::StandardButtons) {
            ++open;
            deepest = std::max(deepest, open);
            asked << title;
            if (title == QLatin1String("Jobs are running")) {
                // The user reads the question while the run ends and its offer is posted.
                test::writeFile(go, "");
                finished.wait(60000);
                QCoreApplication::processEvents();
            }
            --open;
            return QMessageBox::No;
        });
        window.startTraining({QStringLiteral("train")}, dir.filePath(QStringLiteral("out")));
        QVERIFY(!window.jobs()->unfinished().isEmpty());
        QVERIFY(!window.close()); // "No": stay
        qunsetenv("XTAS_CLI");
        QCOMPARE(finished.size(), 1);
        QCOMPARE(deepest, 1);
        QCOMPARE(asked, (QStringList{QStringLiteral("Jobs are running"), QStringLiteral("Fine-tuning finished")}));
        asked.clear();
        QVERIFY(window.close()); // nothing runs any more: no question
        QVERIFY(asked.isEmpty());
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
