// MainWindow: picking up where the last session stopped, the recently opened datasets, and the
// first screen's hint.
#include "mainwindow.h"

#include "timelinewidget.h"

#include <QDir>
#include <QFileInfo>
#include <QLabel>
#include <QMenu>
#include <QSettings>

namespace xtas {

void MainWindow::saveSettings()
{
    QSettings store;
    m_settings.save(store);
}

bool MainWindow::restoreSession()
{
    const QString folder = m_settings.recentDatasets.value(0);
    if (folder.isEmpty() || !QFileInfo(folder).isDir())
        return false;
    // Copied: opening the dataset records it again.
    const QString stream = m_settings.lastStream;
    const int frame = m_settings.lastFrame;
    const double first = m_settings.lastFirstFrame, framesPerPixel = m_settings.lastFramesPerPixel;
    QString error;
    if (!openDataset(folder, &error, true)) {
        m_status->setText(tr("Could not reopen %1: %2").arg(QDir::toNativeSeparators(folder), error));
        return false;
    }
    if (stream.isEmpty() || !selectStream(stream))
        selectFirstStream();
    else {
        seek(frame);
        m_timeline->setView(first, framesPerPixel); // after the seek, which may scroll to the playhead
    }
    m_status->setText(withOpenProblem(tr("Reopened %1 where you left it").arg(QDir::toNativeSeparators(m_session->dataset().root))));
    return true;
}

bool MainWindow::selectFirstStream()
{
    const std::vector<StreamRef> all = m_session->dataset().allStreams();
    return !all.empty() && selectStream(m_session->dataset().stream(all.front()).name);
}

void MainWindow::showFirstSteps()
{
    m_status->setText(withOpenProblem(tr("Space plays, S splits at the playhead, a digit relabels, Ctrl+S saves; every stream is in the "
                                         "browser on the left.")));
}

void MainWindow::rebuildRecentMenu()
{
    if (!m_recentMenu)
        return;
    m_recentMenu->clear();
    for (const QString &folder : m_settings.recentDatasets) {
        QAction *a = m_recentMenu->addAction(QDir::toNativeSeparators(folder), this, [this, folder] { openDataset(folder); });
        if (!QFileInfo(folder).isDir()) {
            a->setEnabled(false);
            a->setToolTip(tr("The folder no longer exists"));
        }
    }
    m_recentMenu->addSeparator();
    QAction *clear = m_recentMenu->addAction(tr("Clear Recent Datasets"), this, [this] {
        m_settings.recentDatasets.clear();
        saveSettings();
        rebuildRecentMenu();
    });
    clear->setObjectName(QStringLiteral("clearRecent"));
    clear->setEnabled(!m_settings.recentDatasets.isEmpty());
}

} // namespace xtas
