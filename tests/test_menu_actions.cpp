// Every action of the workbench fired once, the way a user would reach it (menus, shortcuts,
// buttons all end in QAction::trigger), on a copy of the sample: none may crash or leave a modal
// dialog behind, and Quit still closes the window at the end. Each dialog an action opens is
// rejected as soon as it shows, each question answered Yes. The Live action once aborted the
// workbench (an empty slot) while every test called setLive() directly; this walk finds such slots.
#include "jobs/jobqueue.h"
#include "mainwindow.h"
#include "testutil.h"

#include <QAction>
#include <QApplication>
#include <QDialog>
#include <QMenu>
#include <QPointer>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest>

using namespace xtas;

class TestMenuActions : public QObject {
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QString m_sample;

private Q_SLOTS:
    void initTestCase()
    {
        QStandardPaths::setTestModeEnabled(true);
        m_sample = m_dir.filePath(QStringLiteral("sample"));
        QVERIFY(xtas::test::copyTree(QStringLiteral(XTAS_SOURCE_DIR "/samples/toycar"), m_sample));
    }

    void everyActionRunsAndQuitCloses()
    {
        auto w = std::make_unique<MainWindow>(QString(), nullptr, RecoveryStore(m_dir.filePath(QStringLiteral("recovery"))));
        QStringList prompts;
        w->setPrompt([&](const QString &title, const QString &, QMessageBox::StandardButtons) {
            prompts << title;
            return QMessageBox::Yes;
        });
        QString error;
        QVERIFY2(w->openDataset(m_sample, &error, true), qPrintable(error));
        QVERIFY(w->selectStream(QStringLiteral("robot_001_left")));
        w->resize(1400, 800);
        w->show();

        // Whatever dialog an action opens (file dialogs, the fine-tune and settings dialogs, About) is
        // rejected from inside its own event loop.
        QStringList dialogs;
        QTimer closer;
        closer.setInterval(20);
        connect(&closer, &QTimer::timeout, [&] {
            if (QWidget *modal = QApplication::activeModalWidget()) {
                dialogs << modal->metaObject()->className();
                if (auto *dialog = qobject_cast<QDialog *>(modal))
                    dialog->reject();
                else
                    modal->close();
            }
        });
        closer.start();

        QList<QPointer<QAction>> actions;
        QPointer<QAction> quit;
        for (QAction *a : w->findChildren<QAction *>()) {
            if (a->isSeparator() || a->menu())
                continue; // a separator, or the entry that opens a submenu
            if (a->objectName() == QLatin1String("quit"))
                quit = a;
            else
                actions << a;
        }
        QVERIFY(quit);
        QVERIFY2(actions.size() >= 40, qPrintable(QString::number(actions.size())));

        // Two rounds: the first one's edits enable what had nothing to act on (undo, redo, save). An
        // action that reopens the dataset leaves no stream selected; the next one gets it back.
        QSet<QString> fired;
        QStringList disabled;
        for (int round = 0; round < 2; ++round) {
            disabled.clear();
            for (const QPointer<QAction> &a : actions) {
                if (!a)
                    continue; // a dynamic menu rebuilt on the way
                if (w->currentStream().isEmpty()) {
                    QVERIFY(w->selectStream(QStringLiteral("robot_001_left")));
                    w->seek(300);
                }
                const QString name = a->objectName().isEmpty() ? a->text() : a->objectName();
                if (!a->isEnabled()) {
                    disabled << name; // nothing to act on right now
                    continue;
                }
                a->trigger();
                QCoreApplication::processEvents();
                QVERIFY2(w->isVisible(), qPrintable(name + QStringLiteral(" closed the window")));
                QVERIFY2(!QApplication::activeModalWidget(), qPrintable(name + QStringLiteral(" left a dialog open")));
                fired << name;
            }
        }
        // The walk reached the actions that open dialogs and the Live action of the crash.
        for (const char *name : {"live", "fineTune", "settings", "open", "inferStream", "split", "undo", "redo", "save"})
            QVERIFY2(fired.contains(QLatin1String(name)), qPrintable(QStringList(fired.begin(), fired.end()).join(QLatin1Char(' ')) + QStringLiteral("\ndisabled: ") + disabled.join(QLatin1Char(' '))));
        QVERIFY2(dialogs.contains(QLatin1String("xtas::FineTuneDialog")) && dialogs.contains(QLatin1String("xtas::SettingsDialog")),
                 qPrintable(dialogs.join(QLatin1Char(' '))));

        // The inference and live jobs the walk started finish; then Quit closes the window.
        closer.stop();
        QTRY_VERIFY_WITH_TIMEOUT(w->jobs()->unfinished().empty(), 600000);
        quit->trigger();
        QTRY_VERIFY(!w->isVisible());
    }
};

QTEST_MAIN(TestMenuActions)
#include "test_menu_actions.moc"
