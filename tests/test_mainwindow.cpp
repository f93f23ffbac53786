// The workbench's first window: opens a dataset, lists demonstrations by domain and split.
#include "datasettreemodel.h"
#include "mainwindow.h"
#include "synth/synthesizer.h"
#include "videopanel.h"
#include "testutil.h"

#include <QAbstractItemModelTester>
#include <QLabel>
#include <QTemporaryDir>
#include <QTextBrowser>
#include <QTreeView>
#include <QtTest>

using namespace xtas;

class TestMainWindow : public QObject {
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QString m_dataset;

private Q_SLOTS:
    void initTestCase()
    {
        QStandardPaths::setTestModeEnabled(true); // no recovery files in the real user folder
        SynthConfig c;
        c.handTrain = 2;
        c.handVal = 1;
        c.robotTrain = 2;
        c.robotVal = 1;
        c.robotTest = 1;
        c.robotCal = 0;
        c.lengthScale = 0.2;
        c.videos = false;
        m_dataset = m_dir.filePath(QStringLiteral("ds"));
        QVERIFY(Synthesizer(c).run(m_dataset).ok());
    }

    void modelIsAValidTree()
    {
        DatasetTreeModel model;
        QAbstractItemModelTester tester(&model, QAbstractItemModelTester::FailureReportingMode::QtTest);
        auto ds = Dataset::open(m_dataset);
        QVERIFY(ds.ok());
        model.setDataset(*ds);
        QCOMPARE(model.rowCount(), 2); // hand, robot
        QVERIFY(model.index(0, 0).data().toString().startsWith(QStringLiteral("Hand demonstrations (3)")));
        const QModelIndex robot = model.index(1, 0);
        QVERIFY(robot.data().toString().startsWith(QStringLiteral("Robot demonstrations (4)")));
        QCOMPARE(model.rowCount(robot), 3); // robot_test, robot_train, robot_val
        const QModelIndex train = model.index(1, 0, robot);
        QCOMPARE(train.data().toString(), QStringLiteral("robot_train (2)"));
        const QModelIndex demo = model.index(0, 0, train);
        QCOMPARE(model.rowCount(demo), 2); // left and right
        QCOMPARE(model.index(0, DatasetTreeModel::StatusColumn, demo).data().toString(), QStringLiteral("ground truth"));
        QCOMPARE(model.index(0, DatasetTreeModel::StatusColumn, train).data().toString(), QStringLiteral("2 of 2 views annotated"));
        model.setDataset(*ds); // rebuilding keeps the tester happy
    }

    void windowOpensAndShowsAStream()
    {
        MainWindow window{QString()};
        QString error;
        QVERIFY2(window.openDataset(m_dataset, &error, true), qPrintable(error));
        QCOMPARE(window.dataset().streamCount(), 11);
        QVERIFY(window.selectStream(QStringLiteral("robot_002_right")));
        auto *details = window.findChild<QTextBrowser *>();
        QVERIFY(details);
        QVERIFY2(details->toPlainText().contains(QStringLiteral("robot_002_right")), qPrintable(details->toPlainText()));
        QVERIFY(details->toPlainText().contains(QStringLiteral("features/robot_002_right.npy")));
        QVERIFY(!window.selectStream(QStringLiteral("nope")));
        window.resize(1000, 600);
        const QImage shot = window.grab().toImage();
        QCOMPARE(shot.size(), QSize(1000, 600));
    }

    void badFolderKeepsTheCurrentDataset()
    {
        MainWindow window{QString()};
        QVERIFY(window.openDataset(m_dataset, nullptr, true));
        QString error;
        QVERIFY(!window.openDataset(m_dir.filePath(QStringLiteral("missing")), &error, true));
        QVERIFY(error.contains(QStringLiteral("no such folder")));
        QCOMPARE(window.dataset().streamCount(), 11);
    }

    void opensTheBundledSample()
    {
        const QString sample = QStringLiteral(XTAS_SOURCE_DIR "/samples/toycar");
        QTemporaryDir recovery;
        MainWindow window(sample, nullptr, RecoveryStore(recovery.path()));
        QString error;
        QVERIFY2(window.openDataset(sample, &error, true), qPrintable(error));
        QVERIFY(window.dataset().streamCount() > 0);
        QVERIFY(window.browser()->model()->rowCount() == 2);
        // Selecting a robot view draws both wrist views from the real videos.
        QVERIFY(window.selectStream(QStringLiteral("robot_001_right")));
        window.seek(300);
        VideoPanel *panel = window.videoPanel();
        QCOMPARE(panel->viewCount(), 2);
        const QImage left = panel->view(0)->image(), right = panel->view(1)->image();
        const auto distinctColours = [](const QImage &img) {
            QSet<QRgb> seen;
            for (int y = 0; y < img.height(); y += 5)
                for (int x = 0; x < img.width(); x += 5)
                    seen.insert(img.pixel(x, y));
            return seen.size();
        };
        QVERIFY(distinctColours(left) > 50);
        QVERIFY(distinctColours(right) > 50);
        QVERIFY(left != right);
    }
};

QTEST_MAIN(TestMainWindow)
#include "test_mainwindow.moc"
