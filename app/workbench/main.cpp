// xtas-workbench: the desktop workbench. Opens DATASET (default: the bundled sample).
#include "mainwindow.h"
#include "timelinewidget.h"

#include "settings/workbenchsettings.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QLibraryInfo>
#include <QLocale>
#include <QScreen>
#include <QSettings>
#include <QTranslator>
#include <QDir>
#include <QFileInfo>
#include <QMessageBox>
#include <QTimer>

namespace {

// The bundled sample: next to an installed binary (../share/xtas/samples/toycar), else the
// source tree's copy the build was configured with.
QString findSample()
{
    const QString installed = QDir(QCoreApplication::applicationDirPath()).filePath(QStringLiteral("../share/xtas/samples/toycar"));
    if (QFileInfo::exists(installed))
        return QDir::cleanPath(installed);
    return QStringLiteral(XTAS_SAMPLE_DIR);
}

// The interface language: the settings' choice, else the system's; English needs nothing.
void installTranslators(QApplication &app, const QString &override)
{
    QSettings settings;
    QString language = override.isEmpty() ? xtas::WorkbenchSettings::load(settings).language : override;
    if (language.isEmpty())
        language = QLocale::system().name();
    if (language.startsWith(QLatin1String("en")))
        return;
    auto *ours = new QTranslator(&app);
    if (ours->load(QStringLiteral("xtas_%1").arg(language), QStringLiteral(":/i18n")) ||
        ours->load(QStringLiteral("xtas_%1").arg(language.section(QLatin1Char('_'), 0, 0)), QStringLiteral(":/i18n")))
        QApplication::installTranslator(ours);
    auto *qt = new QTranslator(&app); // Qt's own dialogs (qt6-translations-l10n), when installed
    if (qt->load(QStringLiteral("qtbase_%1").arg(language), QLibraryInfo::path(QLibraryInfo::TranslationsPath)))
        QApplication::installTranslator(qt);
}

// The command line, shared by the display-less --help / --version path and the program.
void describeOptions(QCommandLineParser &parser)
{
    parser.setApplicationDescription(QStringLiteral("Annotate, audit and correct action segmentations of assembly demonstrations."));
    parser.addHelpOption();
    parser.addVersionOption();
    parser.addPositionalArgument(QStringLiteral("DATASET"), QStringLiteral("Dataset folder (default: the bundled sample)."));
    parser.addOption({QStringLiteral("stream"), QStringLiteral("Select this stream after opening."), QStringLiteral("NAME")});
    parser.addOption({QStringLiteral("screenshot"), QStringLiteral("Render the window to FILE (PNG) and exit."), QStringLiteral("FILE")});
    parser.addOption({QStringLiteral("live"), QStringLiteral("With --screenshot: Live mode at the playhead (needs a causal model and a task model).")});
    parser.addOption({QStringLiteral("compare"), QStringLiteral("Compare with another annotator's folder (label files or annotations/)."),
                      QStringLiteral("DIR")});
    parser.addOption({QStringLiteral("language"), QStringLiteral("Interface language for this run: en, de or zh_CN."), QStringLiteral("CODE")});
}

} // namespace

int main(int argc, char **argv)
{
    // --help and --version print and exit before a QApplication needs a display (without one
    // the platform plugin aborts).
    for (int i = 1; i < argc; ++i) {
        const QByteArray arg(argv[i]);
        if (arg == "-h" || arg == "--help" || arg == "--help-all" || arg == "-v" || arg == "--version") {
            QCoreApplication core(argc, argv);
            QCoreApplication::setApplicationName(QStringLiteral("XTAS Workbench"));
            QCoreApplication::setApplicationVersion(QStringLiteral(XTAS_VERSION));
            QCommandLineParser parser;
            describeOptions(parser);
            parser.process(core); // prints and exits
            return 0;
        }
    }
    QApplication app(argc, argv);
    QApplication::setApplicationName(QStringLiteral("XTAS Workbench"));
    QApplication::setOrganizationName(QStringLiteral("XTAS"));
    // Ties the window to its menu entry (Wayland shells take the icon and name from it).
    QGuiApplication::setDesktopFileName(QStringLiteral("xtas-workbench"));
    QApplication::setApplicationVersion(QStringLiteral(XTAS_VERSION));

    QCommandLineParser parser;
    describeOptions(parser);
    parser.process(app);
    installTranslators(app, parser.value(QStringLiteral("language")));

    const QString sample = findSample();
    const QString folder = parser.positionalArguments().value(0, sample);
    xtas::MainWindow window(sample);
    QString error;
    const bool screenshot = parser.isSet(QStringLiteral("screenshot"));
    // A screenshot is no session of the user's: it neither reopens nor records one.
    window.setSessionRecorded(!screenshot);
    // Without a dataset named: where the last session stopped, else the sample's first stream.
    const bool restored = !screenshot && parser.positionalArguments().isEmpty() && !parser.isSet(QStringLiteral("stream")) &&
                          window.restoreSession();
    if (!restored && !window.openDataset(folder, &error, screenshot)) {
        if (screenshot) {
            fprintf(stderr, "xtas-workbench: %s\n", qPrintable(error));
            return 1;
        }
    }
    if (parser.isSet(QStringLiteral("stream")) && !window.selectStream(parser.value(QStringLiteral("stream")))) {
        fprintf(stderr, "xtas-workbench: no stream named \"%s\" in %s\n", qPrintable(parser.value(QStringLiteral("stream"))), qPrintable(folder));
        if (screenshot)
            return 1;
    }
    if (!screenshot && !restored && window.currentStream().isEmpty() && window.selectFirstStream())
        window.showFirstSteps();
    if (parser.isSet(QStringLiteral("compare")) && !window.loadComparison(parser.value(QStringLiteral("compare")), &error, screenshot)) {
        fprintf(stderr, "xtas-workbench: %s\n", qPrintable(error));
        if (screenshot)
            return 1;
    }
    if (screenshot) {
        window.resize(1600, 900);
        window.show();
        QApplication::processEvents();
        // With a model (the sample ships one), its tracks are part of the picture.
        if (!window.modelBundle().isEmpty() && !window.runInferenceNow(window.currentDemonstrationStreams(), &error))
            fprintf(stderr, "xtas-workbench: inference failed: %s\n", qPrintable(error));
        if (parser.isSet(QStringLiteral("live")) && !window.setLiveNow(true, &error))
            fprintf(stderr, "xtas-workbench: live mode: %s\n", qPrintable(error));
        // A third into the demonstration: every view has a frame there.
        window.seek(window.timeline()->length() / 3);
        QApplication::processEvents();
        const QString file = parser.value(QStringLiteral("screenshot"));
        if (!window.grab().save(file, "PNG")) {
            fprintf(stderr, "xtas-workbench: cannot write %s\n", qPrintable(file));
            return 1;
        }
        return 0;
    }
    // 1600x900 with its frame does not fit a laptop screen (1366x768): fill the screen instead.
    const QSize screen = window.screen() ? window.screen()->availableGeometry().size() : QSize();
    if (screen.isValid() && (screen.width() < 1700 || screen.height() < 1000))
        window.showMaximized();
    else
        window.show();
    return app.exec();
}
