#include "data/datasetmanifest.h"

#include "common/atomicfile.h"
#include "common/textio.h"
#include "data/splitbundle.h"

#include <QDir>
#include <QFileInfo>
#include <QHash>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonParseError>
#include <QRegularExpression>

#include <map>

namespace xtas {

namespace {

// Reads one manifest; every accessor reports the JSON path of the value it could not use.
class ManifestParser {
public:
    ManifestParser(QString path, QString root, ManifestReadOptions options)
        : m_path(std::move(path)), m_root(std::move(root)), m_options(options) {}

    QString error;

    bool fail(const QString &where, const QString &what)
    {
        if (error.isEmpty())
            error = QStringLiteral("%1: %2: %3").arg(m_path, where, what);
        return false;
    }

    bool string(const QJsonObject &o, const QString &key, const QString &where, QString *out, bool required)
    {
        const QJsonValue v = o.value(key);
        if (v.isUndefined() || v.isNull()) {
            if (required)
                return fail(where, QStringLiteral("the field \"%1\" is missing").arg(key));
            return true;
        }
        if (!v.isString())
            return fail(where + QLatin1Char('.') + key, QStringLiteral("expected a string"));
        *out = v.toString();
        return true;
    }

    bool path(const QJsonObject &o, const QString &key, const QString &where, QString *out, bool required)
    {
        if (!string(o, key, where, out, required))
            return false;
        if (!out->isEmpty() && !m_options.allowOutsidePaths)
            if (const QString why = whyOutsideFolder(m_root, *out); !why.isEmpty())
                return fail(where + QLatin1Char('.') + key, why + QStringLiteral(" (refused)"));
        return true;
    }

    bool stream(const QJsonValue &value, const QString &where, StreamInfo *s)
    {
        if (!value.isObject())
            return fail(where, QStringLiteral("expected an object"));
        const QJsonObject o = value.toObject();
        if (!string(o, QStringLiteral("name"), where, &s->name, true) ||
            !string(o, QStringLiteral("view"), where, &s->view, false) ||
            !path(o, QStringLiteral("video"), where, &s->video, false) ||
            !path(o, QStringLiteral("features"), where, &s->features, false) ||
            !path(o, QStringLiteral("labels"), where, &s->labels, false))
            return false;
        // Stream names become file names (NAME.logits.npy, NAME.txt): no separators, no dot names,
        // no control characters.
        static const QRegularExpression badName(QStringLiteral("[/\\\\\\s\\x00-\\x1f\\x7f]"));
        if (s->name.isEmpty() || s->name == QLatin1String(".") || s->name == QLatin1String("..") || s->name.contains(badName))
            return fail(where + QStringLiteral(".name"), QStringLiteral("\"%1\" is not a valid stream name (a file name without spaces, slashes "
                                                                        "or control characters)").arg(excerpt(s->name)));
        const QJsonValue fps = o.value(QStringLiteral("fps"));
        if (!fps.isUndefined()) {
            const QString text = fps.isDouble() ? QString::number(fps.toInt(-1)) : fps.toString();
            if (!Rational::parse(text, &s->fps))
                return fail(where + QStringLiteral(".fps"),
                            QStringLiteral("expected a positive fraction such as \"30000/1001\" or an integer"));
        }
        const QJsonValue offset = o.value(QStringLiteral("frame_offset"));
        if (!offset.isUndefined()) {
            if (!offset.isDouble() || offset.toDouble() != double(offset.toInt()))
                return fail(where + QStringLiteral(".frame_offset"), QStringLiteral("expected an integer"));
            s->frameOffset = offset.toInt();
        }
        const QJsonValue frames = o.value(QStringLiteral("frames"));
        if (!frames.isUndefined()) {
            if (!frames.isDouble() || frames.toInt(-1) < 0)
                return fail(where + QStringLiteral(".frames"), QStringLiteral("expected a non-negative integer"));
            s->frames = frames.toInt();
        }
        const QJsonValue clip = o.value(QStringLiteral("feature_clip"));
        if (!clip.isUndefined() && !clip.isObject())
            return fail(where + QStringLiteral(".feature_clip"), QStringLiteral("expected an object"));
        s->featureClip = clip.toObject();
        const QJsonValue split = o.value(QStringLiteral("split"));
        if (split.isString()) {
            s->splits = QStringList{split.toString()};
        } else if (split.isArray()) {
            for (const QJsonValue &v : split.toArray()) {
                if (!v.isString())
                    return fail(where + QStringLiteral(".split"), QStringLiteral("expected split names"));
                s->splits.append(v.toString());
            }
        } else if (!split.isUndefined() && !split.isNull()) {
            return fail(where + QStringLiteral(".split"), QStringLiteral("expected a split name or a list of them"));
        }
        return true;
    }

    bool vocabulary(const QJsonObject &root, Dataset *ds)
    {
        const QJsonObject v = root.value(QStringLiteral("vocabulary")).toObject();
        QString mapping = QStringLiteral("mapping.txt");
        if (!path(v, QStringLiteral("mapping"), QStringLiteral("vocabulary"), &mapping, false))
            return false;
        ds->mappingFile = mapping;
        // Read only inside the folder, even for the validator (which reports outside paths itself):
        // its errors would quote the file's first line.
        if (const QString why = whyOutsideFolder(m_root, mapping); !why.isEmpty())
            return fail(QStringLiteral("vocabulary.mapping"), why + QStringLiteral(" (refused)"));
        auto vocab = Vocabulary::readMapping(ds->absolutePath(mapping));
        if (!vocab) {
            error = vocab.error();
            return false;
        }
        ds->vocabulary = *vocab;
        QStringList background;
        for (const QJsonValue &b : v.value(QStringLiteral("background")).toArray()) {
            if (!ds->vocabulary.contains(b.toString()))
                return fail(QStringLiteral("vocabulary.background"),
                            QStringLiteral("\"%1\" is not a class of %2").arg(b.toString(), mapping));
            background.append(b.toString());
        }
        ds->vocabulary.setBackground(background);
        const QJsonObject display = v.value(QStringLiteral("display")).toObject();
        for (auto it = display.begin(); it != display.end(); ++it) {
            const int id = ds->vocabulary.id(it.key());
            if (id < 0)
                return fail(QStringLiteral("vocabulary.display"), QStringLiteral("unknown class \"%1\"").arg(it.key()));
            ds->vocabulary.setDisplayName(id, it.value().toString());
        }
        const QJsonObject colors = v.value(QStringLiteral("colors")).toObject();
        for (auto it = colors.begin(); it != colors.end(); ++it) {
            const int id = ds->vocabulary.id(it.key());
            const QColor c = QColor::fromString(it.value().toString());
            if (id < 0 || !c.isValid())
                return fail(QStringLiteral("vocabulary.colors.") + it.key(),
                            QStringLiteral("expected a known class and a colour such as \"#1f77b4\""));
            ds->vocabulary.setColor(id, c);
        }
        std::vector<TaskStep> steps;
        const QJsonArray stepArray = v.value(QStringLiteral("steps")).toArray();
        for (int i = 0; i < stepArray.size(); ++i) {
            const QJsonObject so = stepArray[i].toObject();
            TaskStep step{so.value(QStringLiteral("name")).toString(), {}};
            for (const QJsonValue &a : so.value(QStringLiteral("actions")).toArray()) {
                const int id = ds->vocabulary.id(a.toString());
                if (id < 0)
                    return fail(QStringLiteral("vocabulary.steps[%1].actions").arg(i),
                                QStringLiteral("unknown class \"%1\"").arg(a.toString()));
                step.actions.push_back(id);
            }
            steps.push_back(std::move(step));
        }
        ds->vocabulary.setSteps(std::move(steps));
        return true;
    }

private:
    QString m_path;
    QString m_root;
    ManifestReadOptions m_options;
};

QString lineColumnOf(const QByteArray &text, int offset)
{
    int line = 1, column = 1;
    for (int i = 0; i < offset && i < text.size(); ++i) {
        if (text[i] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
    return QStringLiteral("%1:%2").arg(line).arg(column);
}

} // namespace

QString whyOutsideFolder(const QString &root, const QString &relative)
{
    if (QDir::isAbsolutePath(relative))
        return QStringLiteral("the path \"%1\" is absolute: it leaves the dataset folder (paths are relative to it)").arg(relative);
    const QString cleanRoot = QDir::cleanPath(root);
    const QString full = QDir::cleanPath(cleanRoot + QLatin1Char('/') + relative);
    if (!full.startsWith(cleanRoot + QLatin1Char('/')))
        return QStringLiteral("the path \"%1\" leaves the dataset folder").arg(relative);
    // Symlinks count where they lead: a link to /etc/passwd inside the folder is outside it.
    // Labs that keep features on another disk and link them in set XTAS_ALLOW_EXTERNAL_LINKS=1
    // (a choice of the user, not of the dataset, which may come from anywhere).
    const QString canonical = QFileInfo(full).canonicalFilePath();
    if (canonical.isEmpty() || qEnvironmentVariableIntValue("XTAS_ALLOW_EXTERNAL_LINKS") == 1)
        return QString(); // not there yet (an output), or links allowed
    if (canonical.startsWith(QFileInfo(cleanRoot).canonicalFilePath() + QLatin1Char('/')))
        return QString();
    return QStringLiteral("the path \"%1\" is a symlink to a file outside the dataset folder (set XTAS_ALLOW_EXTERNAL_LINKS=1 to allow "
                          "links out of it)").arg(relative);
}

bool isInsideFolder(const QString &root, const QString &relative) { return whyOutsideFolder(root, relative).isEmpty(); }

Expected<Dataset> readManifest(const QString &path, const ManifestReadOptions &options)
{
    auto bytes = readWholeFile(path);
    if (!bytes)
        return Error{bytes.error()};
    return parseManifest(*bytes, path, options);
}

Expected<Dataset> parseManifest(const QByteArray &json, const QString &path, const ManifestReadOptions &options)
{
    QJsonParseError parseError;
    const QJsonDocument doc = QJsonDocument::fromJson(json, &parseError);
    if (parseError.error != QJsonParseError::NoError)
        return makeError(QStringLiteral("%1:%2: invalid JSON: %3")
                             .arg(path, lineColumnOf(json, parseError.offset), parseError.errorString()));
    if (!doc.isObject())
        return makeError(QStringLiteral("%1: expected a JSON object at the top").arg(path));
    const QJsonObject root = doc.object();
    // Another program's JSON (a model.json, a suggestions.json) is not a dataset with errors. A
    // hand-written dataset.json may leave the field out.
    if (const QJsonValue schema = root.value(QStringLiteral("schema")); !schema.isUndefined() && schema.toString() != QLatin1String("xtas-dataset"))
        return makeError(QStringLiteral("%1: schema must be \"xtas-dataset\", got \"%2\"").arg(path, excerpt(schema.toVariant().toString())));
    const int version = root.value(QStringLiteral("schema_version")).toInt(-1);
    if (version < 1)
        return makeError(QStringLiteral("%1: schema_version is missing or not a positive integer").arg(path));
    if (version > kManifestSchemaVersion)
        return makeError(QStringLiteral("%1: schema_version %2 is newer than this program reads (%3)")
                             .arg(path).arg(version).arg(kManifestSchemaVersion));

    Dataset ds;
    ds.source = Dataset::Source::Manifest;
    ds.root = QFileInfo(path).absolutePath();
    ds.metadata = root.value(QStringLiteral("metadata")).toObject();
    ManifestParser p(path, ds.root, options);
    if (!p.vocabulary(root, &ds))
        return makeError(p.error);

    QStringList seen;
    const QJsonArray demos = root.value(QStringLiteral("demonstrations")).toArray();
    for (int i = 0; i < demos.size(); ++i) {
        const QString where = QStringLiteral("demonstrations[%1]").arg(i);
        const QJsonObject o = demos[i].toObject();
        Demonstration d;
        QString domain;
        if (!p.string(o, QStringLiteral("id"), where, &d.id, true) ||
            !p.string(o, QStringLiteral("domain"), where, &domain, true))
            return makeError(p.error);
        if (!parseDomain(domain, &d.domain))
            return makeError(QStringLiteral("%1: %2.domain: expected \"hand\" or \"robot\", got \"%3\"").arg(path, where, domain));
        d.notes = o.value(QStringLiteral("notes")).toObject();
        const QJsonArray streams = o.value(QStringLiteral("streams")).toArray();
        if (streams.isEmpty())
            return makeError(QStringLiteral("%1: %2 (%3): no streams").arg(path, where, d.id));
        for (int s = 0; s < streams.size(); ++s) {
            StreamInfo info;
            if (!p.stream(streams[s], QStringLiteral("%1.streams[%2]").arg(where).arg(s), &info))
                return makeError(p.error);
            if (seen.contains(info.name))
                return makeError(QStringLiteral("%1: %2.streams[%3]: the stream name \"%4\" is used twice")
                                     .arg(path, where).arg(s).arg(info.name));
            seen.append(info.name);
            d.streams.push_back(std::move(info));
        }
        ds.demonstrations.push_back(std::move(d));
    }
    return ds;
}

namespace {

QJsonObject manifestObject(const Dataset &ds)
{
    QJsonObject vocab{{QStringLiteral("mapping"), ds.mappingFile},
                      {QStringLiteral("background"), QJsonArray::fromStringList(ds.vocabulary.background())}};
    if (ds.vocabulary.hasSteps()) {
        QJsonArray steps;
        for (const TaskStep &s : ds.vocabulary.steps()) {
            QJsonArray actions;
            for (int a : s.actions)
                actions.append(ds.vocabulary.name(a));
            steps.append(QJsonObject{{QStringLiteral("name"), s.name}, {QStringLiteral("actions"), actions}});
        }
        vocab.insert(QStringLiteral("steps"), steps);
    }
    QJsonObject colors;
    for (int i = 0; i < ds.vocabulary.size(); ++i)
        colors.insert(ds.vocabulary.name(i), ds.vocabulary.color(i).name());
    vocab.insert(QStringLiteral("colors"), colors);
    QJsonObject display;
    for (int i = 0; i < ds.vocabulary.size(); ++i)
        if (ds.vocabulary.hasDisplayName(i))
            display.insert(ds.vocabulary.name(i), ds.vocabulary.displayName(i));
    if (!display.isEmpty())
        vocab.insert(QStringLiteral("display"), display);

    QJsonArray demos;
    for (const Demonstration &d : ds.demonstrations) {
        QJsonArray streams;
        for (const StreamInfo &s : d.streams) {
            QJsonObject o{{QStringLiteral("name"), s.name}};
            if (!s.view.isEmpty())
                o.insert(QStringLiteral("view"), s.view);
            for (const auto &[key, value] : {std::pair{"video", &s.video}, {"features", &s.features}, {"labels", &s.labels}})
                if (!value->isEmpty())
                    o.insert(QLatin1String(key), *value);
            o.insert(QStringLiteral("fps"), s.fps.toString());
            o.insert(QStringLiteral("frame_offset"), s.frameOffset);
            if (s.frames >= 0)
                o.insert(QStringLiteral("frames"), s.frames);
            if (!s.featureClip.isEmpty())
                o.insert(QStringLiteral("feature_clip"), s.featureClip);
            if (s.splits.size() == 1)
                o.insert(QStringLiteral("split"), s.splits.front());
            else if (!s.splits.isEmpty())
                o.insert(QStringLiteral("split"), QJsonArray::fromStringList(s.splits));
            streams.append(o);
        }
        QJsonObject demo{{QStringLiteral("id"), d.id}, {QStringLiteral("domain"), domainName(d.domain)},
                         {QStringLiteral("streams"), streams}};
        if (!d.notes.isEmpty())
            demo.insert(QStringLiteral("notes"), d.notes);
        demos.append(demo);
    }
    QJsonObject root{{QStringLiteral("schema"), QStringLiteral("xtas-dataset")},
                     {QStringLiteral("schema_version"), kManifestSchemaVersion},
                     {QStringLiteral("vocabulary"), vocab},
                     {QStringLiteral("demonstrations"), demos}};
    if (!ds.metadata.isEmpty())
        root.insert(QStringLiteral("metadata"), ds.metadata);
    return root;
}

} // namespace

QByteArray manifestJson(const Dataset &ds)
{
    return QJsonDocument(manifestObject(ds)).toJson(QJsonDocument::Indented);
}

namespace {

// The keys this program writes, per level; the others in an existing file are kept.
const QStringList kRootKeys{QStringLiteral("schema"), QStringLiteral("schema_version"), QStringLiteral("vocabulary"),
                            QStringLiteral("demonstrations"), QStringLiteral("metadata")};
const QStringList kVocabularyKeys{QStringLiteral("mapping"), QStringLiteral("background"), QStringLiteral("steps"), QStringLiteral("colors"),
                                  QStringLiteral("display")};
const QStringList kDemoKeys{QStringLiteral("id"), QStringLiteral("domain"), QStringLiteral("streams"), QStringLiteral("notes")};
const QStringList kStreamKeys{QStringLiteral("name"), QStringLiteral("view"), QStringLiteral("video"), QStringLiteral("features"),
                              QStringLiteral("labels"), QStringLiteral("fps"), QStringLiteral("frame_offset"), QStringLiteral("frames"),
                              QStringLiteral("feature_clip"), QStringLiteral("split")};

// `written` with the keys of `previous` this program does not know (a newer version's, a user's
// own) put back, so rewriting a dataset.json (xtas extract --data) loses nothing it did not make.
QJsonObject keepUnknown(const QJsonObject &previous, QJsonObject written, const QStringList &known)
{
    for (auto it = previous.constBegin(); it != previous.constEnd(); ++it)
        if (!known.contains(it.key()) && !written.contains(it.key()))
            written.insert(it.key(), it.value());
    return written;
}

using Merge = QJsonObject (*)(const QJsonObject &previous, const QJsonObject &written);

// The objects of `written`, each merged with the object of `previous` that has the same `idKey`.
QJsonArray keepUnknownIn(const QJsonArray &previous, const QJsonArray &written, const QString &idKey, Merge merge)
{
    QHash<QString, QJsonObject> byId;
    for (const QJsonValue &v : previous)
        byId.insert(v.toObject().value(idKey).toString(), v.toObject());
    QJsonArray out;
    for (const QJsonValue &v : written) {
        const QJsonObject o = v.toObject();
        const auto found = byId.constFind(o.value(idKey).toString());
        out.append(found == byId.constEnd() ? o : merge(*found, o));
    }
    return out;
}

QJsonObject mergeStream(const QJsonObject &previous, const QJsonObject &written) { return keepUnknown(previous, written, kStreamKeys); }

QJsonObject mergeDemonstration(const QJsonObject &previous, const QJsonObject &written)
{
    QJsonObject demo = keepUnknown(previous, written, kDemoKeys);
    demo.insert(QStringLiteral("streams"), keepUnknownIn(previous.value(QStringLiteral("streams")).toArray(),
                                                         written.value(QStringLiteral("streams")).toArray(), QStringLiteral("name"), mergeStream));
    return demo;
}

QJsonObject mergeManifest(const QJsonObject &previous, QJsonObject root)
{
    root.insert(QStringLiteral("vocabulary"), keepUnknown(previous.value(QStringLiteral("vocabulary")).toObject(),
                                                          root.value(QStringLiteral("vocabulary")).toObject(), kVocabularyKeys));
    root.insert(QStringLiteral("demonstrations"), keepUnknownIn(previous.value(QStringLiteral("demonstrations")).toArray(),
                                                                root.value(QStringLiteral("demonstrations")).toArray(), QStringLiteral("id"),
                                                                mergeDemonstration));
    return keepUnknown(previous, root, kRootKeys);
}

} // namespace

Expected<void> writeManifest(const Dataset &dataset)
{
    const QString path = QDir(dataset.root).filePath(kManifestFileName);
    QJsonObject root = manifestObject(dataset);
    if (QFileInfo(path).isFile())
        if (auto previous = readWholeFile(path))
            root = mergeManifest(QJsonDocument::fromJson(*previous).object(), root);
    return writeFileAtomically(path, QJsonDocument(root).toJson(QJsonDocument::Indented));
}

Expected<Dataset> readMsTcnFolder(const QString &folder)
{
    Dataset ds;
    ds.source = Dataset::Source::MsTcnFolder;
    ds.root = QFileInfo(folder).absoluteFilePath();
    const QDir dir(ds.root);
    if (!dir.exists(QStringLiteral("mapping.txt")))
        return makeError(QStringLiteral("%1: neither dataset.json nor mapping.txt found: not a dataset folder").arg(ds.root));
    auto vocab = Vocabulary::readMapping(dir.filePath(QStringLiteral("mapping.txt")));
    if (!vocab)
        return Error{vocab.error()};
    ds.vocabulary = *vocab;
    if (ds.vocabulary.contains(QStringLiteral("background")))
        ds.vocabulary.setBackground({QStringLiteral("background")});

    // stem -> stream, in name order so the result does not depend on directory order.
    std::map<QString, StreamInfo> streams;
    const auto collect = [&](const QString &sub, const QStringList &patterns, QString StreamInfo::*field) {
        const QDir d(dir.filePath(sub));
        for (const QFileInfo &f : d.entryInfoList(patterns, QDir::Files, QDir::Name)) {
            StreamInfo &s = streams[f.completeBaseName()];
            s.name = f.completeBaseName();
            s.*field = sub + QLatin1Char('/') + f.fileName();
        }
    };
    collect(QStringLiteral("groundTruth"), {QStringLiteral("*.txt")}, &StreamInfo::labels);
    collect(QStringLiteral("features"), {QStringLiteral("*.npy")}, &StreamInfo::features);
    collect(QStringLiteral("videos"), {QStringLiteral("*.mp4"), QStringLiteral("*.avi"), QStringLiteral("*.mkv"),
                                       QStringLiteral("*.mov"), QStringLiteral("*.webm")}, &StreamInfo::video);
    // Label and feature files are checked where they are read; a video is opened by the decoder,
    // so a link out of the folder is refused here (as a manifest's paths are).
    for (const auto &[name, s] : streams)
        if (!s.video.isEmpty())
            if (const QString why = whyOutsideFolder(ds.root, s.video); !why.isEmpty())
                return makeError(QStringLiteral("%1: %2").arg(ds.root, why));
    // Videos alone do not make a stream: only label or feature files do.
    for (auto it = streams.begin(); it != streams.end();)
        it = (it->second.labels.isEmpty() && it->second.features.isEmpty()) ? streams.erase(it) : std::next(it);
    if (streams.empty())
        return makeError(QStringLiteral("%1: no groundTruth/*.txt or features/*.npy files").arg(ds.root));

    const QDir splitDir(dir.filePath(QStringLiteral("splits")));
    for (const QFileInfo &f : splitDir.entryInfoList({QStringLiteral("*.bundle")}, QDir::Files, QDir::Name)) {
        auto names = readSplitBundle(f.absoluteFilePath());
        if (!names)
            return Error{names.error()};
        for (const QString &n : *names) {
            auto it = streams.find(n);
            if (it == streams.end())
                return makeError(QStringLiteral("%1: lists \"%2\", which has neither groundTruth/%2.txt nor features/%2.npy")
                                     .arg(f.absoluteFilePath(), n));
            it->second.splits.append(f.completeBaseName());
        }
    }

    // Pair "<demo>_left" with "<demo>_right"; everything else is a single-view demonstration.
    std::map<QString, Demonstration> demos;
    for (auto &[stem, s] : streams) {
        QString demoId = stem;
        for (const QString &view : {QStringLiteral("left"), QStringLiteral("right")}) {
            const QString suffix = QLatin1Char('_') + view;
            if (stem.endsWith(suffix) && stem.size() > suffix.size()) {
                demoId = stem.left(stem.size() - suffix.size());
                s.view = view;
            }
        }
        Demonstration &d = demos[demoId];
        d.id = demoId;
        d.streams.push_back(s);
    }
    for (auto &[id, d] : demos) {
        // Split names decide when they say so; otherwise wrist views mean a robot demonstration.
        const QString split = d.streams.front().splits.value(0);
        const bool hasViews = !d.streams.front().view.isEmpty();
        if (split.startsWith(QLatin1String("hand")))
            d.domain = Domain::Hand;
        else
            d.domain = (hasViews || split.startsWith(QLatin1String("robot"))) ? Domain::Robot : Domain::Hand;
        ds.demonstrations.push_back(std::move(d));
    }
    return ds;
}

} // namespace xtas
