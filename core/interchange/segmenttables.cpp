#include "interchange/segmenttables.h"

#include "common/textio.h"
#include "data/segmentcsvimport.h"

#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QUrl>

#include <algorithm>
#include <cmath>
#include <limits>

namespace xtas {

namespace {

QString csvField(const QString &text)
{
    if (!text.contains(QLatin1Char(',')) && !text.contains(QLatin1Char('"')) && !text.contains(QLatin1Char('\n')) &&
        !text.contains(QLatin1Char('\r')))
        return text;
    QString quoted = text;
    quoted.replace(QLatin1Char('"'), QStringLiteral("\"\""));
    return QStringLiteral("\"%1\"").arg(quoted);
}

bool frameNumber(const QString &text, int *out)
{
    bool ok = false;
    const qint64 v = text.trimmed().toLongLong(&ok);
    if (!ok || v < 0 || v > std::numeric_limits<int>::max())
        return false;
    *out = int(v);
    return true;
}

} // namespace

QByteArray writeTrackCsv(const LabelTrack &track)
{
    QString out = QStringLiteral("start_frame,end_frame,label\n");
    for (const TrackSpan &s : track.spans)
        out += QStringLiteral("%1,%2,%3\n").arg(s.start).arg(s.end).arg(csvField(s.label));
    return out.toUtf8();
}

Expected<LabelTrack> parseTrackCsv(const QByteArray &text, const QString &fileName)
{
    auto records = parseCsv(text, fileName);
    if (!records)
        return makeError(records.error());
    if (records->empty())
        return makeError(QStringLiteral("%1: empty file, expected the header start_frame,end_frame,label").arg(fileName));
    const CsvRecord &header = records->front();
    QStringList names;
    for (const QString &f : header.fields)
        names.append(f.trimmed());
    const int cs = int(names.indexOf(QStringLiteral("start_frame")));
    const int ce = int(names.indexOf(QStringLiteral("end_frame")));
    const int cl = int(names.indexOf(QStringLiteral("label")));
    if (cs < 0 || ce < 0 || cl < 0)
        return makeError(QStringLiteral("%1:%2: the header is \"%3\", expected the columns start_frame,end_frame,label")
                             .arg(fileName).arg(header.line).arg(excerpt(names.join(QLatin1Char(',')))));
    LabelTrack track;
    for (size_t i = 1; i < records->size(); ++i) {
        const CsvRecord &rec = (*records)[i];
        const QString where = QStringLiteral("%1:%2").arg(fileName).arg(rec.line);
        if (rec.fields.size() <= std::max({cs, ce, cl}))
            return makeError(QStringLiteral("%1: %2 fields, expected start_frame,end_frame,label").arg(where).arg(rec.fields.size()));
        TrackSpan span;
        if (!frameNumber(rec.fields[cs], &span.start))
            return makeError(QStringLiteral("%1: start_frame \"%2\" is not a frame number (a whole number from 0)")
                                 .arg(where, excerpt(rec.fields[cs])));
        if (!frameNumber(rec.fields[ce], &span.end))
            return makeError(QStringLiteral("%1: end_frame \"%2\" is not a frame number (a whole number from 0)")
                                 .arg(where, excerpt(rec.fields[ce])));
        if (span.end < span.start)
            return makeError(QStringLiteral("%1: end_frame %2 is before start_frame %3 (the end is exclusive)")
                                 .arg(where).arg(span.end).arg(span.start));
        span.label = rec.fields[cl].trimmed();
        if (span.label.isEmpty())
            return makeError(QStringLiteral("%1: the label is empty").arg(where));
        span.where = QStringLiteral("line %1").arg(rec.line);
        track.spans.push_back(span);
    }
    std::stable_sort(track.spans.begin(), track.spans.end(), [](const TrackSpan &a, const TrackSpan &b) { return a.start < b.start; });
    return track;
}

QByteArray writeLabelStudioTasks(const LabelTrack &track, const QString &videoUrl, const QString &fromName, const QString &toName)
{
    QJsonArray results;
    int n = 0;
    for (const TrackSpan &s : track.spans) {
        if (s.end <= s.start)
            continue;
        const QJsonObject value{{QStringLiteral("ranges"), QJsonArray{QJsonObject{{QStringLiteral("start"), s.start + 1},
                                                                                   {QStringLiteral("end"), s.end}}}},
                                {QStringLiteral("timelinelabels"), QJsonArray{s.label}}};
        results.append(QJsonObject{{QStringLiteral("id"), QStringLiteral("%1_%2").arg(track.name).arg(++n)},
                                   {QStringLiteral("from_name"), fromName},
                                   {QStringLiteral("to_name"), toName},
                                   {QStringLiteral("type"), QStringLiteral("timelinelabels")},
                                   {QStringLiteral("origin"), QStringLiteral("manual")},
                                   {QStringLiteral("value"), value}});
    }
    const QJsonObject task{{QStringLiteral("data"), QJsonObject{{toName, videoUrl}}},
                           {QStringLiteral("annotations"), QJsonArray{QJsonObject{{QStringLiteral("result"), results}}}}};
    return QJsonDocument(QJsonArray{task}).toJson(QJsonDocument::Indented);
}

namespace {

// The candidates a Label Studio file offers: (JSON path of a result list, the list).
struct ResultList {
    QString path;
    QJsonArray results;
};

Expected<ResultList> chooseAnnotation(const QJsonObject &task, const QString &path, int choice, const QString &fileName)
{
    const QJsonArray annotations = task.value(QStringLiteral("annotations")).toArray();
    std::vector<int> usable;
    for (int i = 0; i < annotations.size(); ++i)
        if (!annotations[i].toObject().value(QStringLiteral("was_cancelled")).toBool())
            usable.push_back(i);
    if (choice >= 0) {
        if (choice >= annotations.size())
            return makeError(QStringLiteral("%1: %2 has %3 annotations; there is no annotation %4")
                                 .arg(fileName, path).arg(annotations.size()).arg(choice));
        usable = {choice};
    }
    if (usable.empty())
        return makeError(QStringLiteral("%1: %2 has no annotation (cancelled ones do not count)").arg(fileName, path));
    if (usable.size() > 1) {
        QStringList list;
        for (int i : usable) {
            const QJsonObject a = annotations[i].toObject();
            list.append(QStringLiteral("%1 (id %2, by %3)").arg(i).arg(a.value(QStringLiteral("id")).toVariant().toString(),
                                                                       a.value(QStringLiteral("completed_by")).toVariant().toString()));
        }
        return makeError(QStringLiteral("%1: %2 has %3 annotations; choose one by its index: %4")
                             .arg(fileName, path).arg(usable.size()).arg(list.join(QStringLiteral(", "))));
    }
    const QString at = QStringLiteral("%1.annotations[%2]").arg(path).arg(usable.front());
    return ResultList{at + QStringLiteral(".result"), annotations[usable.front()].toObject().value(QStringLiteral("result")).toArray()};
}

} // namespace

Expected<LabelTrack> parseLabelStudio(const QByteArray &json, const QString &fileName, const LabelStudioChoice &choice)
{
    QJsonParseError error{};
    const QJsonDocument doc = QJsonDocument::fromJson(json, &error);
    if (error.error != QJsonParseError::NoError)
        return makeError(QStringLiteral("%1: not JSON at byte %2: %3").arg(fileName).arg(error.offset).arg(error.errorString()));

    Expected<ResultList> list = makeError(QString());
    const auto isTask = [](const QJsonValue &v) { return v.isObject() && v.toObject().contains(QStringLiteral("annotations")); };
    if (doc.isArray() && !doc.array().isEmpty() && isTask(doc.array().first())) {
        const QJsonArray tasks = doc.array();
        std::vector<int> withResults;
        for (int i = 0; i < tasks.size(); ++i)
            if (!tasks[i].toObject().value(QStringLiteral("annotations")).toArray().isEmpty())
                withResults.push_back(i);
        int pick = choice.task;
        if (pick >= tasks.size())
            return makeError(QStringLiteral("%1: the file has %2 tasks; there is no task %3").arg(fileName).arg(tasks.size()).arg(pick));
        if (pick < 0 && withResults.size() > 1 && !choice.media.isEmpty()) {
            std::vector<int> named;
            for (int i : withResults) {
                const QJsonObject data = tasks[i].toObject().value(QStringLiteral("data")).toObject();
                bool names = false;
                for (auto it = data.begin(); it != data.end() && !names; ++it) {
                    const QFileInfo media(QUrl(it.value().toString()).path());
                    for (const QString &m : choice.media)
                        names = names || (!m.isEmpty() && (media.fileName() == m || media.completeBaseName() == m));
                }
                if (names)
                    named.push_back(i);
            }
            if (named.size() == 1)
                pick = named.front();
        }
        if (pick < 0) {
            if (withResults.size() != 1) {
                QStringList names;
                for (int i : withResults) {
                    const QJsonObject data = tasks[i].toObject().value(QStringLiteral("data")).toObject();
                    const QString media = data.isEmpty() ? QString() : data.begin().value().toString();
                    names.append(QStringLiteral("%1 (%2)").arg(i).arg(excerpt(media)));
                }
                return makeError(withResults.empty()
                                     ? QStringLiteral("%1: none of the %2 tasks has annotations").arg(fileName).arg(tasks.size())
                                     : QStringLiteral("%1: %2 tasks have annotations; choose one by its index: %3")
                                           .arg(fileName).arg(withResults.size()).arg(names.join(QStringLiteral(", "))));
            }
            pick = withResults.front();
        }
        list = chooseAnnotation(tasks[pick].toObject(), QStringLiteral("[%1]").arg(pick), choice.annotation, fileName);
    } else if (doc.isObject() && isTask(doc.object())) {
        list = chooseAnnotation(doc.object(), QStringLiteral("the task"), choice.annotation, fileName);
    } else if (doc.isObject() && doc.object().contains(QStringLiteral("result"))) {
        list = ResultList{QStringLiteral(".result"), doc.object().value(QStringLiteral("result")).toArray()};
    } else if (doc.isArray()) {
        list = ResultList{QString(), doc.array()};
    } else {
        return makeError(QStringLiteral("%1: not a Label Studio export (expected a list of tasks, a task, an annotation or a list of results)")
                             .arg(fileName));
    }
    if (!list)
        return makeError(list.error());

    LabelTrack track;
    for (int i = 0; i < list->results.size(); ++i) {
        const QJsonObject result = list->results[i].toObject();
        const QJsonObject value = result.value(QStringLiteral("value")).toObject();
        if (!value.contains(QStringLiteral("timelinelabels")))
            continue; // other controls of the same labeling config (choices, text areas)
        const QString path = QStringLiteral("%1[%2]").arg(list->path).arg(i);
        const QJsonArray labels = value.value(QStringLiteral("timelinelabels")).toArray();
        if (labels.size() != 1 || !labels[0].isString() || labels[0].toString().trimmed().isEmpty())
            return makeError(QStringLiteral("%1: %2.value.timelinelabels holds %3 labels, expected one")
                                 .arg(fileName, path).arg(labels.size()));
        const QJsonArray ranges = value.value(QStringLiteral("ranges")).toArray();
        for (int k = 0; k < ranges.size(); ++k) {
            const QJsonObject range = ranges[k].toObject();
            const QString at = QStringLiteral("%1.value.ranges[%2]").arg(path).arg(k);
            const double start = range.value(QStringLiteral("start")).toDouble(-1);
            const double end = range.value(QStringLiteral("end")).toDouble(-1);
            if (start < 1 || end < start || start != std::floor(start) || end != std::floor(end) || end > std::numeric_limits<int>::max())
                return makeError(QStringLiteral("%1: %2 is %3-%4, expected whole frame numbers from 1 with start <= end")
                                     .arg(fileName, at, range.value(QStringLiteral("start")).toVariant().toString(),
                                          range.value(QStringLiteral("end")).toVariant().toString()));
            track.spans.push_back({int(start) - 1, int(end), labels[0].toString().trimmed(), at});
        }
    }
    std::stable_sort(track.spans.begin(), track.spans.end(), [](const TrackSpan &a, const TrackSpan &b) { return a.start < b.start; });
    return track;
}

} // namespace xtas
