// The shipped translations are complete: no unfinished or empty entries, the same placeholders
// as the English source, nothing in the sources that the .ts files lack (lupdate is run on the
// sources into a copy), and the compiled .qm files translate the real window.
#include "mainwindow.h"
#include "testutil.h"

#include <QMenuBar>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QTranslator>
#include <QXmlStreamReader>
#include <QtTest>

using namespace xtas;

namespace {

struct TsProblem {
    int messages = 0;
    QStringList problems;
};

QStringList placeholders(const QString &text)
{
    QStringList out;
    static const QRegularExpression re(QStringLiteral("%(\\d|n)"));
    for (auto it = re.globalMatch(text); it.hasNext();)
        out << it.next().captured(0);
    out.sort();
    return out;
}

TsProblem checkTs(const QString &path)
{
    TsProblem result;
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) {
        result.problems << QStringLiteral("%1: cannot be read").arg(path);
        return result;
    }
    QXmlStreamReader xml(&f);
    QString context, source;
    while (!xml.atEnd()) {
        xml.readNext();
        if (!xml.isStartElement())
            continue;
        if (xml.name() == QLatin1String("name")) {
            context = xml.readElementText();
        } else if (xml.name() == QLatin1String("source")) {
            source = xml.readElementText();
        } else if (xml.name() == QLatin1String("translation")) {
            ++result.messages;
            const QString where = QStringLiteral("%1: %2 \"%3\"").arg(QFileInfo(path).fileName(), context, source.left(60));
            if (xml.attributes().value(QStringLiteral("type")) == QLatin1String("unfinished"))
                result.problems << where + QStringLiteral(": unfinished");
            QStringList forms;
            QString text;
            while (!(xml.isEndElement() && xml.name() == QLatin1String("translation")) && !xml.atEnd()) {
                xml.readNext();
                if (xml.isStartElement() && xml.name() == QLatin1String("numerusform"))
                    forms << xml.readElementText();
                else if (xml.isCharacters())
                    text += xml.text();
            }
            if (forms.isEmpty())
                forms << text;
            for (const QString &form : forms) {
                if (form.trimmed().isEmpty())
                    result.problems << where + QStringLiteral(": empty translation");
                else if (placeholders(form) != placeholders(source))
                    result.problems << where + QStringLiteral(": placeholders %1, source has %2")
                                                   .arg(placeholders(form).join(QLatin1Char(' ')), placeholders(source).join(QLatin1Char(' ')));
            }
        }
    }
    if (xml.hasError())
        result.problems << QStringLiteral("%1: line %2: %3").arg(path).arg(xml.lineNumber()).arg(xml.errorString());
    return result;
}

const QStringList kLanguages{QStringLiteral("de"), QStringLiteral("zh_CN")};

} // namespace

class TestTranslations : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void shippedFilesAreComplete()
    {
        for (const QString &lang : kLanguages) {
            const TsProblem r = checkTs(QStringLiteral(XTAS_SOURCE_DIR "/translations/xtas_%1.ts").arg(lang));
            QVERIFY2(r.messages > 300, qPrintable(QString::number(r.messages)));
            QVERIFY2(r.problems.isEmpty(), qPrintable(r.problems.mid(0, 20).join(QLatin1Char('\n'))));
        }
    }

    // A tr() string added to the sources without a translation shows up here as unfinished.
    void sourcesHaveNoUntranslatedStrings()
    {
        QTemporaryDir dir;
        for (const QString &lang : kLanguages) {
            const QString copy = dir.filePath(QStringLiteral("xtas_%1.ts").arg(lang));
            QVERIFY(QFile::copy(QStringLiteral(XTAS_SOURCE_DIR "/translations/xtas_%1.ts").arg(lang), copy));
            QFile::setPermissions(copy, QFile::ReadOwner | QFile::WriteOwner);
            QProcess lupdate;
            lupdate.setWorkingDirectory(QStringLiteral(XTAS_SOURCE_DIR));
            lupdate.start(QStringLiteral(XTAS_LUPDATE), {QStringLiteral("-I"), QStringLiteral("core"), QStringLiteral("-I"), QStringLiteral("ui"),
                                                          QStringLiteral("-no-obsolete"), QStringLiteral("-locations"), QStringLiteral("none"),
                                                          QStringLiteral("ui"), QStringLiteral("core/annotation"), QStringLiteral("core/jobs"),
                                                          QStringLiteral("app/workbench"), QStringLiteral("-ts"), copy});
            QVERIFY(lupdate.waitForFinished(120000));
            QCOMPARE(lupdate.exitCode(), 0);
            const TsProblem r = checkTs(copy);
            QVERIFY2(r.problems.isEmpty(), qPrintable(QStringLiteral("run `cmake --build build/release --target update_translations` and translate:\n")
                                                       + r.problems.mid(0, 20).join(QLatin1Char('\n'))));
        }
    }

    void compiledTranslationsChangeTheWindow()
    {
        for (const QString &lang : kLanguages) {
            QTranslator translator;
            QVERIFY2(translator.load(QStringLiteral(XTAS_QM_DIR "/xtas_%1.qm").arg(lang)), qPrintable(lang));
            QVERIFY(QCoreApplication::installTranslator(&translator));
            {
                MainWindow window{QString()};
                const QString file = window.menuBar()->actions().front()->text();
                QVERIFY2(file != QStringLiteral("&File") && !file.isEmpty(), qPrintable(file));
                if (lang == QLatin1String("de"))
                    QCOMPARE(file, QStringLiteral("&Datei"));
                QVERIFY(window.action(QStringLiteral("split"))->text() != QStringLiteral("&Split at Playhead"));
            }
            QCoreApplication::removeTranslator(&translator);
        }
    }
};

QTEST_MAIN(TestTranslations)
#include "test_translations.moc"
