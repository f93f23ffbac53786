#include "cliutil.h"
#include "commands.h"

#include "data/validator.h"

#include <QJsonDocument>

namespace xtas::cli {

int runValidate(const QStringList &args)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Checks a dataset folder (dataset.json or MS-TCN layout) and lists every problem with its file and place:\n"
        "frame counts of features, labels and videos that disagree, unknown labels, NaN/Inf features, missing or\n"
        "truncated files, paths outside the folder, and demonstrations whose views are in different splits.\n"
        "Exit status: 0 when there is no error (warnings allowed), 1 when there are errors."));
    parser.addHelpOption();
    parser.addPositionalArgument(QStringLiteral("DIR"), QStringLiteral("the dataset folder"));
    parser.addOption({QStringLiteral("json"), QStringLiteral("Print the report as one JSON object.")});
    parser.addOption({QStringLiteral("decode-videos"), QStringLiteral("Count video frames by decoding (slow, exact).")});
    if (auto code = parseArguments(parser, args, QStringLiteral("validate")))
        return *code;
    if (parser.positionalArguments().size() != 1)
        return usageError(parser, QStringLiteral("validate"), QStringLiteral("expected one dataset folder"));

    ValidateOptions options;
    options.decodeVideos = parser.isSet(QStringLiteral("decode-videos"));
    const ValidationReport report = validateDataset(parser.positionalArguments().front(), options);
    if (parser.isSet(QStringLiteral("json")))
        out() << QString::fromUtf8(QJsonDocument(report.toJson()).toJson(QJsonDocument::Indented));
    else
        out() << report.toText();
    out().flush();
    return report.errorCount() == 0 ? 0 : 1;
}

} // namespace xtas::cli
