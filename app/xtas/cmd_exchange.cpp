// xtas export / xtas import eaf|csv|labelstudio: one stream's label tracks to and from the
// formats of other annotation tools (ELAN, spreadsheets, Label Studio).
#include "cliutil.h"
#include "commands.h"

#include "common/atomicfile.h"
#include "interchange/streamtracks.h"

#include <QDateTime>
#include <QDir>
#include <QFileInfo>
#include <QUrl>

namespace xtas::cli {

namespace {

struct OpenedStream {
    Dataset dataset;
    StreamRef ref;
};

// Prints the error and returns nothing when the dataset or the stream is not there.
std::optional<OpenedStream> openStream(const QString &cmd, const QString &folder, const QString &stream)
{
    auto dataset = Dataset::open(folder);
    if (!dataset) {
        err() << "xtas " << cmd << ": " << dataset.error() << "\n";
        err().flush();
        return std::nullopt;
    }
    const StreamRef ref = dataset->find(stream);
    if (!ref.isValid()) {
        err() << "xtas " << cmd << ": " << dataset->root << " has no stream named \"" << stream << "\"\n";
        err().flush();
        return std::nullopt;
    }
    return OpenedStream{std::move(*dataset), ref};
}

int failed(const QString &cmd, const QString &message)
{
    err() << "xtas " << cmd << ": " << message << "\n";
    err().flush();
    return 1;
}

QString userName()
{
    const QString user = qEnvironmentVariable("USER");
    return user.isEmpty() ? QStringLiteral("xtas") : user;
}

} // namespace

int runExport(const QStringList &args)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "xtas export eaf|csv|labelstudio --data DS --stream NAME --out FILE [options]\n"
        "Writes one stream's label tracks for another annotation tool:\n"
        "  eaf          ELAN 3.0: one tier per track (--tracks), times in milliseconds through the stream's fps, the\n"
        "               video as the media file and the classes as a controlled vocabulary;\n"
        "  csv          start_frame,end_frame,label (frames from 0, end exclusive) of one track (--track);\n"
        "  labelstudio  a Label Studio task with the track as TimelineLabels (frames from 1, end inclusive).\n"
        "Tracks: gt (the annotation document when saved, else groundTruth), pred (--pred DIR of xtas predict),\n"
        "vlm (suggestions.json in --pred DIR), mistakes (the demonstration's truth; detections of xtas mistakes in\n"
        "--pred DIR too)."));
    parser.addHelpOption();
    parser.addPositionalArgument(QStringLiteral("format"), QStringLiteral("eaf, csv or labelstudio."));
    parser.addOptions({
        {QStringLiteral("data"), QStringLiteral("Dataset folder."), QStringLiteral("DS")},
        {QStringLiteral("stream"), QStringLiteral("Stream to export."), QStringLiteral("NAME")},
        {QStringLiteral("tracks"), QStringLiteral("eaf: tracks as tiers, comma-separated (default: gt, and pred,vlm with --pred)."),
         QStringLiteral("LIST")},
        {QStringLiteral("track"), QStringLiteral("csv, labelstudio: the track to write (default: gt)."), QStringLiteral("NAME")},
        {QStringLiteral("pred"), QStringLiteral("Prediction folder (xtas predict, xtas vlm, xtas mistakes)."), QStringLiteral("DIR")},
        {QStringLiteral("author"), QStringLiteral("eaf: the document's author (default: $USER)."), QStringLiteral("NAME")},
        {QStringLiteral("out"), QStringLiteral("File to write."), QStringLiteral("FILE")},
    });
    const QString cmd = QStringLiteral("export");
    if (auto code = parseArguments(parser, args, cmd))
        return *code;
    const QString format = parser.positionalArguments().value(0);
    if (!trackFormatNamed(format))
        return usageError(parser, cmd, QStringLiteral("expected the format eaf, csv or labelstudio, got \"%1\"").arg(format));
    if (auto code = requireOptions(parser, cmd, {QStringLiteral("data"), QStringLiteral("stream"), QStringLiteral("out")}))
        return *code;
    const QString predDir = parser.value(QStringLiteral("pred"));
    QStringList kinds;
    if (format == QLatin1String("eaf")) {
        if (parser.isSet(QStringLiteral("track")))
            return usageError(parser, cmd, QStringLiteral("eaf takes --tracks (several); --track is for csv and labelstudio"));
        kinds = parser.isSet(QStringLiteral("tracks"))
                    ? parser.value(QStringLiteral("tracks")).split(QLatin1Char(','), Qt::SkipEmptyParts)
                    : (predDir.isEmpty() ? QStringList{QStringLiteral("gt")}
                                         : QStringList{QStringLiteral("gt"), QStringLiteral("pred")});
        if (!parser.isSet(QStringLiteral("tracks")) && !predDir.isEmpty() &&
            QFileInfo::exists(QDir(predDir).filePath(QStringLiteral("suggestions.json"))))
            kinds.append(QStringLiteral("vlm"));
        for (QString &k : kinds)
            k = k.trimmed();
    } else {
        if (parser.isSet(QStringLiteral("tracks")))
            return usageError(parser, cmd, QStringLiteral("%1 holds one track: use --track").arg(format));
        kinds = {parser.isSet(QStringLiteral("track")) ? parser.value(QStringLiteral("track")).trimmed() : QStringLiteral("gt")};
    }
    for (const QString &k : kinds)
        if (!exportTrackKinds().contains(k))
            return usageError(parser, cmd, QStringLiteral("unknown track \"%1\"; the tracks are %2").arg(k, exportTrackKinds().join(QLatin1Char(','))));
    if (kinds.isEmpty())
        return usageError(parser, cmd, QStringLiteral("--tracks: no track named"));
    if ((kinds.contains(QStringLiteral("pred")) || kinds.contains(QStringLiteral("vlm"))) && predDir.isEmpty())
        return usageError(parser, cmd, QStringLiteral("the pred and vlm tracks need --pred DIR"));

    auto opened = openStream(cmd, parser.value(QStringLiteral("data")), parser.value(QStringLiteral("stream")));
    if (!opened)
        return 1;
    const Dataset &ds = opened->dataset;
    const StreamInfo &info = ds.stream(opened->ref);
    auto tracks = collectStreamTracks(ds, opened->ref, kinds, predDir);
    if (!tracks)
        return failed(cmd, tracks.error());

    const QString outPath = parser.value(QStringLiteral("out"));
    TrackFileOptions fileOptions;
    fileOptions.author = parser.isSet(QStringLiteral("author")) ? parser.value(QStringLiteral("author")) : userName();
    fileOptions.date = QDateTime::currentDateTimeUtc();
    const QByteArray bytes = formatStreamTracks(ds, opened->ref, *tracks, *trackFormatNamed(format), outPath, fileOptions);
    if (auto written = writeFileAtomically(outPath, bytes); !written)
        return failed(cmd, written.error());
    int spans = 0;
    for (const auto *list : {&tracks->classTiers, &tracks->noteTiers})
        for (const LabelTrack &t : *list)
            spans += int(t.spans.size());
    out() << QStringLiteral("%1: stream %2, %3 (%4 spans)\n").arg(outPath, info.name, kinds.join(QLatin1Char(','))).arg(spans);
    out().flush();
    return 0;
}

int runImportTrack(const QStringList &args)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "xtas import eaf|csv|labelstudio --file FILE --data DS --stream NAME [options]\n"
        "Reads one label track from another annotation tool into the stream's annotation document\n"
        "(annotations/<stream>.json, provenance import; the workbench opens it). Labels must be classes of the\n"
        "dataset. Frames no span covers stay unlabelled unless --gap-label names a class; spans shorter than a frame\n"
        "are skipped and spans past the stream's end cut there; each is reported. Overlapping spans are an error.\n"
        "  eaf          the tier --tier of an ELAN file (milliseconds to frames through the stream's fps);\n"
        "  csv          start_frame,end_frame,label (frames from 0, end exclusive);\n"
        "  labelstudio  TimelineLabels of a Label Studio JSON export (frames from 1, end inclusive); --task and\n"
        "               --annotation choose when the file holds several."));
    parser.addHelpOption();
    parser.addPositionalArgument(QStringLiteral("format"), QStringLiteral("eaf, csv or labelstudio."));
    parser.addOptions({
        {QStringLiteral("file"), QStringLiteral("File to read."), QStringLiteral("FILE")},
        {QStringLiteral("tier"), QStringLiteral("eaf: the tier to import."), QStringLiteral("NAME")},
        {QStringLiteral("task"), QStringLiteral("labelstudio: index of the task (from 0)."), QStringLiteral("N")},
        {QStringLiteral("annotation"), QStringLiteral("labelstudio: index of the task's annotation (from 0)."), QStringLiteral("N")},
        {QStringLiteral("data"), QStringLiteral("Dataset folder."), QStringLiteral("DS")},
        {QStringLiteral("stream"), QStringLiteral("Stream the track belongs to."), QStringLiteral("NAME")},
        {QStringLiteral("gap-label"), QStringLiteral("Class for frames no span covers (default: they stay unlabelled)."), QStringLiteral("LABEL")},
        {QStringLiteral("replace"), QStringLiteral("Replace the stream's annotation document (its confirmed mistakes are kept).")},
        {QStringLiteral("author"), QStringLiteral("Author recorded on the imported segments (default: $USER)."), QStringLiteral("NAME")},
    });
    const QString cmd = QStringLiteral("import");
    if (auto code = parseArguments(parser, args, cmd))
        return *code;
    const QString format = parser.positionalArguments().value(0);
    if (auto code = requireOptions(parser, cmd, {QStringLiteral("file"), QStringLiteral("data"), QStringLiteral("stream")}))
        return *code;
    if (format == QLatin1String("eaf") && !parser.isSet(QStringLiteral("tier")))
        return usageError(parser, cmd, QStringLiteral("eaf needs --tier NAME"));
    if (format != QLatin1String("eaf") && parser.isSet(QStringLiteral("tier")))
        return usageError(parser, cmd, QStringLiteral("--tier is for eaf files"));
    LabelStudioChoice choice;
    if (parser.isSet(QStringLiteral("task")) && !intOption(parser, QStringLiteral("task"), 0, 1 << 30, &choice.task))
        return 2;
    if (parser.isSet(QStringLiteral("annotation")) && !intOption(parser, QStringLiteral("annotation"), 0, 1 << 30, &choice.annotation))
        return 2;

    auto opened = openStream(cmd, parser.value(QStringLiteral("data")), parser.value(QStringLiteral("stream")));
    if (!opened)
        return 1;
    const Dataset &ds = opened->dataset;
    const StreamInfo &info = ds.stream(opened->ref);

    TrackImportRequest request;
    request.fileName = parser.value(QStringLiteral("file"));
    request.replace = parser.isSet(QStringLiteral("replace"));
    request.options.author = parser.isSet(QStringLiteral("author")) ? parser.value(QStringLiteral("author")) : userName();
    request.options.time = QDateTime::currentDateTimeUtc();
    QString gapName = QStringLiteral("unlabelled frames");
    if (parser.isSet(QStringLiteral("gap-label"))) {
        gapName = parser.value(QStringLiteral("gap-label"));
        request.options.gapLabel = ds.vocabulary.id(gapName);
        if (request.options.gapLabel < 0)
            return usageError(parser, cmd, QStringLiteral("--gap-label: \"%1\" is not a class of %2").arg(gapName, ds.root));
    }
    TrackReadOptions readOptions;
    readOptions.tier = parser.value(QStringLiteral("tier"));
    readOptions.choice = choice;
    readOptions.choice.media = {QFileInfo(info.video).fileName(), info.name}; // the task of this stream in a project export
    auto track = readTrackFile(request.fileName, *trackFormatNamed(format), info.fps, readOptions);
    if (!track)
        return failed(cmd, track.error());
    request.track = std::move(*track);
    auto report = importStreamTrack(ds, opened->ref, request);
    if (!report)
        return failed(cmd, report.error());
    err() << "xtas import: " << request.fileName << " -> stream " << info.name << ": " << report->toText(gapName) << "\n";
    err().flush();
    out() << ds.annotationPath(opened->ref) << "\n";
    out().flush();
    return 0;
}

} // namespace xtas::cli
