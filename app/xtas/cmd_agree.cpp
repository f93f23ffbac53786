#include "cliutil.h"
#include "commands.h"

#include "eval/agreement.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

namespace xtas::cli {

namespace {

QString kappaText(const AgreementScores &s) { return s.kappa ? QString::number(*s.kappa, 'f', 4) : QStringLiteral("n/a"); }

} // namespace

int runAgree(const QStringList &args)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "xtas agree --a DIR --b DIR [--mapping FILE] [--bg LABELS] [--json]\n"
        "How well two label folders of the same streams agree (two annotators, or an annotator and a model): frame\n"
        "accuracy, Cohen's kappa over all frames pooled (a fraction in [-1, 1]; n/a when both used one class\n"
        "throughout), Edit and F1@{10,25,50} of b against a (as xtas score: Edit averaged over streams, F1 counts\n"
        "summed), per class the frames each gave it and their Dice (2 x both / (a + b)), and the same per stream.\n"
        "Files: one label per line or MS-TCN's results form (x or x.txt), or annotation documents (x.json, as in a\n"
        "dataset's annotations/), which need every frame labelled. Streams only one folder has are named on stderr."));
    parser.addHelpOption();
    parser.addOptions({
        {QStringLiteral("a"), QStringLiteral("The reference folder."), QStringLiteral("DIR")},
        {QStringLiteral("b"), QStringLiteral("The folder compared with it."), QStringLiteral("DIR")},
        {QStringLiteral("mapping"), QStringLiteral("mapping.txt (default: beside a or b, else the labels met in the files)."), QStringLiteral("FILE")},
        {QStringLiteral("bg"), QStringLiteral("Labels left out of Edit and F1, comma-separated (default: none)."), QStringLiteral("LABELS")},
        {QStringLiteral("json"), QStringLiteral("Print one JSON object.")},
    });
    const QString cmd = QStringLiteral("agree");
    if (auto code = parseArguments(parser, args, cmd))
        return *code;
    if (auto code = requireOptions(parser, cmd, {QStringLiteral("a"), QStringLiteral("b")}))
        return *code;
    AgreementOptions options;
    options.dirA = parser.value(QStringLiteral("a"));
    options.dirB = parser.value(QStringLiteral("b"));
    options.mappingFile = parser.value(QStringLiteral("mapping"));
    options.background = parser.value(QStringLiteral("bg")).split(QLatin1Char(','), Qt::SkipEmptyParts);
    auto result = measureAgreement(options);
    if (!result) {
        err() << "xtas agree: " << result.error() << "\n";
        err().flush();
        return 1;
    }
    for (const QString &note : result->notes)
        err() << "xtas agree: " << note << "\n";
    err().flush();
    const Vocabulary &v = result->vocabulary;
    if (parser.isSet(QStringLiteral("json"))) {
        QJsonObject root = result->total.toJson(v);
        QJsonObject streams;
        for (const StreamAgreement &s : result->streams)
            streams.insert(s.name, s.scores.toJson(v));
        root.insert(QStringLiteral("streams"), streams);
        out() << QString::fromUtf8(QJsonDocument(root).toJson(QJsonDocument::Compact)) << "\n";
        out().flush();
        return 0;
    }
    const auto row = [](const QString &name, const AgreementScores &s) {
        return QStringLiteral("%1 %2 %3 %4 %5 %6 %7\n").arg(name, -28).arg(s.accuracy, 8, 'f', 2).arg(kappaText(s), 7)
            .arg(s.edit, 8, 'f', 2).arg(s.f1[0], 8, 'f', 2).arg(s.f1[1], 8, 'f', 2).arg(s.f1[2], 8, 'f', 2);
    };
    out() << QStringLiteral("%1 %2 %3 %4 %5 %6 %7\n").arg(QStringLiteral("stream"), -28).arg(QStringLiteral("Acc"), 8)
                 .arg(QStringLiteral("kappa"), 7).arg(QStringLiteral("Edit"), 8).arg(QStringLiteral("F1@10"), 8)
                 .arg(QStringLiteral("F1@25"), 8).arg(QStringLiteral("F1@50"), 8);
    for (const StreamAgreement &s : result->streams)
        out() << row(s.name, s.scores);
    const AgreementScores &t = result->total;
    out() << row(QStringLiteral("all (%1 streams, %2 frames)").arg(t.streams).arg(t.frames), t);
    out() << QStringLiteral("\n%1 %2 %3 %4 %5\n").arg(QStringLiteral("class"), -28).arg(QStringLiteral("frames a"), 10)
                 .arg(QStringLiteral("frames b"), 10).arg(QStringLiteral("both"), 10).arg(QStringLiteral("Dice"), 7);
    for (const ClassAgreement &c : t.perClass)
        out() << QStringLiteral("%1 %2 %3 %4 %5\n").arg(v.name(c.label), -28).arg(c.framesA, 10).arg(c.framesB, 10).arg(c.both, 10)
                     .arg(c.dice(), 7, 'f', 3);
    out().flush();
    return 0;
}

} // namespace xtas::cli
