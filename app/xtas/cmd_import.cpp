#include "cliutil.h"
#include "commands.h"

#include "data/segmentcsvimport.h"

namespace xtas::cli {

namespace {

QStringList commaList(const QString &text)
{
    QStringList out;
    for (const QString &part : text.split(QLatin1Char(',')))
        out.append(part.trimmed());
    return out;
}

} // namespace

int runImport(const QStringList &args)
{
    // One stream's track from another annotation tool: its own options (cmd_exchange.cpp).
    const QString kind = args.value(1);
    if (kind == QLatin1String("eaf") || kind == QLatin1String("csv") || kind == QLatin1String("labelstudio"))
        return runImportTrack(args);
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "xtas import segments --csv FILE... --fps F --label COL[,COL...] --split NAME --out DS [options]\n"
        "(xtas import eaf|csv|labelstudio --help: one stream's track from ELAN, a CSV or Label Studio.)\n"
        "Imports CSV files of segments, one demonstration (one stream, named after the file) per file, into a dataset\n"
        "folder: groundTruth/<stream>.txt (one label per frame), mapping.txt of every label met and dataset.json with the\n"
        "split. Frames no segment covers get the background label. Rows whose --mistake column holds one of\n"
        "--mistake-values become truth mistakes (notes.mistakes: frame, end, type, label). An existing dataset folder is\n"
        "extended: its streams stay, new labels go at the end of the mapping. 0-frame segments are skipped, a segment\n"
        "starting before the previous one's end is clipped to it (skipped when nothing is left), and a row missing its\n"
        "trailing columns reads them as empty; each is counted in the summary on stderr.\n"
        "Assembly101 mistake annotations: --columns start,end,verb,this,that,label,remark --label label\n"
        "--mistake remark --mistake-values mistake,correction --fps 30."));
    parser.addHelpOption();
    parser.addPositionalArgument(QStringLiteral("segments"), QStringLiteral("What to import (segments)."));
    parser.addOptions({
        {QStringLiteral("csv"), QStringLiteral("CSV files of segments; more files may follow it."), QStringLiteral("FILE")},
        {QStringLiteral("fps"), QStringLiteral("Frames per second of the recordings (30 or 30000/1001)."), QStringLiteral("F")},
        {QStringLiteral("columns"), QStringLiteral("Column names of header-less files, comma-separated (default: line 1 is the header)."),
         QStringLiteral("NAMES")},
        {QStringLiteral("start"), QStringLiteral("Column of the start frame (start)."), QStringLiteral("COL")},
        {QStringLiteral("end"), QStringLiteral("Column of the exclusive end frame (end)."), QStringLiteral("COL")},
        {QStringLiteral("label"), QStringLiteral("Label columns, comma-separated; their values are joined with '_'."), QStringLiteral("COLS")},
        {QStringLiteral("mistake"), QStringLiteral("Column that marks mistakes."), QStringLiteral("COL")},
        {QStringLiteral("mistake-values"), QStringLiteral("Values of --mistake that make a row a truth mistake, comma-separated."),
         QStringLiteral("V1,V2")},
        {QStringLiteral("background"), QStringLiteral("Label of frames no segment covers (background)."), QStringLiteral("NAME")},
        {QStringLiteral("split"), QStringLiteral("Split the imported streams go to."), QStringLiteral("NAME")},
        {QStringLiteral("out"), QStringLiteral("Dataset folder: new, empty, or an earlier import to extend."), QStringLiteral("DS")},
    });
    const QString cmd = QStringLiteral("import");
    if (auto code = parseArguments(parser, args, cmd))
        return *code;
    const QStringList positional = parser.positionalArguments();
    if (positional.isEmpty() || positional.front() != QLatin1String("segments"))
        return usageError(parser, cmd, QStringLiteral("expected the kind segments, eaf, csv or labelstudio"));
    if (auto code = requireOptions(parser, cmd, {QStringLiteral("csv"), QStringLiteral("fps"), QStringLiteral("label"),
                                                 QStringLiteral("split"), QStringLiteral("out")}))
        return *code;

    SegmentImportRequest request;
    // `--csv a.csv b.csv` leaves b.csv as a positional argument: it is a file too.
    request.files = parser.values(QStringLiteral("csv")) + positional.mid(1);
    request.outDir = parser.value(QStringLiteral("out"));
    request.split = parser.value(QStringLiteral("split"));
    if (!Rational::parse(parser.value(QStringLiteral("fps")), &request.fps))
        return usageError(parser, cmd, QStringLiteral("--fps: expected a positive integer or fraction such as 30 or 30000/1001, got \"%1\"")
                                           .arg(parser.value(QStringLiteral("fps"))));
    if (request.split.isEmpty() || request.split.contains(QLatin1Char(',')) || request.split.contains(QLatin1Char('/')) ||
        request.split.simplified() != request.split || request.split.contains(QLatin1Char(' ')))
        return usageError(parser, cmd, QStringLiteral("--split: expected one split name without spaces, commas or slashes"));

    SegmentCsvOptions &csv = request.csv;
    if (parser.isSet(QStringLiteral("columns"))) {
        csv.columns = commaList(parser.value(QStringLiteral("columns")));
        for (int i = 0; i < csv.columns.size(); ++i) {
            if (csv.columns[i].isEmpty())
                return usageError(parser, cmd, QStringLiteral("--columns: column %1 has no name").arg(i + 1));
            if (csv.columns.indexOf(csv.columns[i]) != i)
                return usageError(parser, cmd, QStringLiteral("--columns: \"%1\" is named twice").arg(csv.columns[i]));
        }
    }
    if (parser.isSet(QStringLiteral("start")))
        csv.startColumn = parser.value(QStringLiteral("start")).trimmed();
    if (parser.isSet(QStringLiteral("end")))
        csv.endColumn = parser.value(QStringLiteral("end")).trimmed();
    csv.labelColumns = commaList(parser.value(QStringLiteral("label")));
    if (csv.labelColumns.contains(QString()))
        return usageError(parser, cmd, QStringLiteral("--label: expected column names separated by commas"));
    if (parser.isSet(QStringLiteral("mistake")) != parser.isSet(QStringLiteral("mistake-values")))
        return usageError(parser, cmd, QStringLiteral("--mistake and --mistake-values go together"));
    if (parser.isSet(QStringLiteral("mistake"))) {
        csv.mistakeColumn = parser.value(QStringLiteral("mistake")).trimmed();
        csv.mistakeValues = commaList(parser.value(QStringLiteral("mistake-values")));
        csv.mistakeValues.removeAll(QString());
        if (csv.mistakeColumn.isEmpty() || csv.mistakeValues.isEmpty())
            return usageError(parser, cmd, QStringLiteral("--mistake needs a column and --mistake-values at least one value"));
    }
    if (parser.isSet(QStringLiteral("background")))
        csv.background = parser.value(QStringLiteral("background"));
    if (csv.background.isEmpty() || csv.background.simplified() != csv.background || csv.background.contains(QLatin1Char(' ')))
        return usageError(parser, cmd, QStringLiteral("--background: expected one word, got \"%1\"").arg(csv.background));
    // Named columns of header-less files are checked here: the mistake is on the command line, not in a file.
    if (!csv.columns.isEmpty()) {
        QStringList used{csv.startColumn, csv.endColumn};
        used += csv.labelColumns;
        if (!csv.mistakeColumn.isEmpty())
            used.append(csv.mistakeColumn);
        for (const QString &c : used)
            if (!csv.columns.contains(c))
                return usageError(parser, cmd, QStringLiteral("the column \"%1\" is not among --columns (%2)")
                                                   .arg(c, csv.columns.join(QLatin1Char(','))));
    }

    auto import = importSegments(request);
    if (!import) {
        err() << "xtas import: " << import.error() << "\n";
        err().flush();
        return 1;
    }
    SegmentImportCounts total;
    for (const ImportedStream &s : import->streams) {
        err() << "xtas import: " << s.file << " (stream " << s.name << "): " << s.counts.toText() << "\n";
        total.add(s.counts);
    }
    err() << "xtas import: total, " << total.files << " files: " << total.toText() << "\n";
    err().flush();
    const Dataset &ds = import->dataset;
    out() << QStringLiteral("%1: %2 streams added to split %3; the dataset has %4 demonstrations and %5 labels (%6 new)\n")
                 .arg(ds.root).arg(import->streams.size()).arg(request.split).arg(ds.demonstrations.size())
                 .arg(ds.vocabulary.size()).arg(import->newLabels.size());
    out().flush();
    return 0;
}

} // namespace xtas::cli
