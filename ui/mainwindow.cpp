#include "mainwindow.h"

#include "datasettreemodel.h"

#include "media/videoframereader.h"

#include <QAction>
#include <QApplication>
#include <QDir>
#include <QFileDialog>
#include <QHeaderView>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPainter>
#include <QSplitter>
#include <QStatusBar>
#include <QTextBrowser>
#include <QTreeView>
#include <QVBoxLayout>

namespace xtas {

MainWindow::MainWindow(QString sampleFolder, QWidget *parent)
    : QMainWindow(parent), m_sampleFolder(std::move(sampleFolder)), m_model(new DatasetTreeModel(this))
{
    setWindowTitle(tr("XTAS Workbench"));
    setWindowIcon(QIcon(QStringLiteral(":/xtas/icons/xtas.png")));
    m_tree = new QTreeView;
    m_tree->setModel(m_model);
    m_tree->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_tree->setUniformRowHeights(true);
    m_tree->header()->setStretchLastSection(true);
    m_tree->header()->setSectionResizeMode(DatasetTreeModel::NameColumn, QHeaderView::ResizeToContents);
    m_tree->setAccessibleName(tr("Dataset browser"));
    m_details = new QTextBrowser;
    m_details->setAccessibleName(tr("Stream details"));
    m_preview = new QLabel;
    m_preview->setAlignment(Qt::AlignCenter);
    m_preview->setMinimumHeight(260);
    m_preview->setAccessibleName(tr("Synchronised views"));
    auto *right = new QWidget;
    auto *rightLayout = new QVBoxLayout(right);
    rightLayout->setContentsMargins(0, 0, 0, 0);
    rightLayout->addWidget(m_preview);
    rightLayout->addWidget(m_details, 1);
    auto *splitter = new QSplitter;
    splitter->addWidget(m_tree);
    splitter->addWidget(right);
    splitter->setStretchFactor(0, 0);
    splitter->setStretchFactor(1, 1);
    splitter->setSizes({480, 720});
    setCentralWidget(splitter);
    m_status = new QLabel;
    statusBar()->addWidget(m_status, 1);
    createActions();
    connect(m_tree->selectionModel(), &QItemSelectionModel::currentChanged, this, &MainWindow::showSelection);
    resize(1200, 760);
}

void MainWindow::createActions()
{
    QMenu *file = menuBar()->addMenu(tr("&File"));
    QAction *open = file->addAction(tr("&Open Dataset..."), this, &MainWindow::openDialog);
    open->setShortcut(QKeySequence::Open);
    QAction *sample = file->addAction(tr("Open &Sample"), this, [this] { openDataset(m_sampleFolder); });
    sample->setEnabled(!m_sampleFolder.isEmpty());
    file->addSeparator();
    QAction *quit = file->addAction(tr("&Quit"), qApp, &QApplication::closeAllWindows);
    quit->setShortcut(QKeySequence::Quit);
    QMenu *help = menuBar()->addMenu(tr("&Help"));
    help->addAction(tr("&About XTAS Workbench"), this, [this] {
        QMessageBox::about(this, tr("About XTAS Workbench"),
                           tr("XTAS Workbench %1\nUncertainty-aware action segmentation of assembly demonstrations.")
                               .arg(QApplication::applicationVersion()));
    });
}

void MainWindow::openDialog()
{
    const QString folder = QFileDialog::getExistingDirectory(this, tr("Open Dataset Folder"), m_dataset.root);
    if (!folder.isEmpty())
        openDataset(folder);
}

bool MainWindow::openDataset(const QString &folder, QString *error, bool quiet)
{
    Expected<Dataset> ds = Dataset::open(folder);
    if (!ds) {
        if (error)
            *error = ds.error();
        if (!quiet)
            QMessageBox::warning(this, tr("Cannot open the dataset"), ds.error());
        return false;
    }
    m_dataset = std::move(*ds);
    m_model->setDataset(m_dataset);
    m_tree->expandToDepth(1);
    m_tree->resizeColumnToContents(DatasetTreeModel::FramesColumn);
    setWindowTitle(tr("%1 - XTAS Workbench").arg(QDir::toNativeSeparators(m_dataset.root)));
    m_status->setText(tr("%1 demonstrations, %2 streams, %3 classes")
                          .arg(m_dataset.demonstrations.size()).arg(m_dataset.streamCount()).arg(m_dataset.vocabulary.size()));
    m_details->clear();
    m_preview->clear();
    return true;
}

bool MainWindow::selectStream(const QString &name)
{
    const QModelIndexList hits = m_model->match(m_model->index(0, 0), DatasetTreeModel::StreamNameRole, name, 1,
                                                Qt::MatchExactly | Qt::MatchRecursive);
    if (hits.isEmpty())
        return false;
    m_tree->scrollTo(hits.front());
    m_tree->setCurrentIndex(hits.front());
    return true;
}

void MainWindow::showSelection()
{
    const QModelIndex current = m_tree->currentIndex().siblingAtColumn(0);
    QString name = current.data(DatasetTreeModel::StreamNameRole).toString();
    if (name.isEmpty()) { // a demonstration row: show its first view
        for (const Demonstration &d : m_dataset.demonstrations)
            if (d.id == current.data(DatasetTreeModel::DemonstrationRole).toString())
                name = d.streams.front().name;
    }
    const StreamRef ref = m_dataset.find(name);
    if (!ref.isValid()) {
        m_details->clear();
        m_preview->clear();
        return;
    }
    const Demonstration &demo = m_dataset.demonstration(ref);
    const StreamInfo &s = m_dataset.stream(ref);
    const auto file = [](const QString &rel) { return rel.isEmpty() ? tr("(none)") : rel.toHtmlEscaped(); };
    QString html = QStringLiteral("<h3>%1</h3><table>").arg(s.name.toHtmlEscaped());
    const auto row = [&html](const QString &key, const QString &value) {
        html += QStringLiteral("<tr><td><b>%1</b>&nbsp;&nbsp;</td><td>%2</td></tr>").arg(key, value);
    };
    row(tr("Demonstration"), QStringLiteral("%1 (%2)").arg(demo.id.toHtmlEscaped(), domainName(demo.domain)));
    row(tr("View"), s.view.isEmpty() ? tr("single") : s.view);
    row(tr("Splits"), s.splits.join(QStringLiteral(", ")).toHtmlEscaped());
    row(tr("Frames"), s.frames >= 0 ? QString::number(s.frames) : tr("unknown"));
    row(tr("Frame rate"), QStringLiteral("%1 fps (%2)").arg(s.fps.value(), 0, 'f', 3).arg(s.fps.toString()));
    row(tr("Frame offset"), QString::number(s.frameOffset));
    row(tr("Video"), file(s.video));
    row(tr("Features"), file(s.features));
    row(tr("Labels"), file(s.labels));
    row(tr("Annotation"), DatasetTreeModel::statusText(m_dataset.annotationStatus(ref)));
    html += QStringLiteral("</table>");
    m_details->setHtml(html);
    showPreview(demo, s.name);
}

void MainWindow::showPreview(const Demonstration &demo, const QString &current)
{
    // The middle of the demonstration timeline, shown in every view at its own frame
    // (stream frame = demonstration frame - the stream's offset).
    int timeline = 0;
    for (const StreamInfo &s : demo.streams)
        timeline = std::max(timeline, s.frameOffset + std::max(s.frames, 0));
    const int middle = timeline / 2;
    const int tile = 300;
    QPixmap strip(int(demo.streams.size()) * (tile + 8) + 8, tile * 3 / 4 + 30);
    strip.fill(palette().color(QPalette::Window));
    QPainter p(&strip);
    for (int i = 0; i < int(demo.streams.size()); ++i) {
        const StreamInfo &s = demo.streams[std::size_t(i)];
        const QRect box(8 + i * (tile + 8), 4, tile, tile * 3 / 4);
        const int frame = middle - s.frameOffset;
        QString caption = s.view.isEmpty() ? s.name : s.view;
        VideoFrameReader reader;
        if (s.video.isEmpty()) {
            caption += tr(": no video");
        } else if (auto opened = reader.open(m_dataset.absolutePath(s.video)); !opened) {
            caption += tr(": video cannot be opened");
        } else if (auto image = reader.frame(frame); !image) {
            caption += tr(": frame %1 cannot be read").arg(frame);
        } else {
            p.drawImage(box, image->scaled(box.size(), Qt::KeepAspectRatio, Qt::SmoothTransformation));
            caption += tr(" - frame %1").arg(frame);
        }
        p.setPen(s.name == current ? palette().color(QPalette::Highlight) : palette().color(QPalette::Mid));
        p.drawRect(box.adjusted(0, 0, -1, -1));
        p.setPen(palette().color(QPalette::WindowText));
        p.drawText(QRect(box.left(), box.bottom() + 4, tile, 20), Qt::AlignHCenter, caption);
    }
    p.end();
    m_preview->setPixmap(strip);
}

} // namespace xtas
