#include "review/streamoverlay.h"

#include "common/textio.h"
#include "data/finitecheck.h"
#include "data/labelfile.h"
#include "review/predictionsinfo.h"
#include "uncertainty/temperaturescaling.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <algorithm>
#include <cmath>

namespace xtas {

namespace {

Expected<std::vector<float>> readRowVector(const QString &path, int frames)
{
    Expected<FloatMatrix> m = readNpyMatrix(path);
    if (!m)
        return makeError(m.error());
    if (m->rows() != 1 && m->cols() != 1)
        return makeError(QStringLiteral("%1: expected one row of per-frame values, found %2 x %3").arg(path).arg(m->rows()).arg(m->cols()));
    const int n = m->rows() == 1 ? m->cols() : m->rows();
    if (n != frames)
        return makeError(QStringLiteral("%1: %2 frames, but the prediction has %3").arg(path).arg(n).arg(frames));
    return std::vector<float>(m->data(), m->data() + n);
}

} // namespace

float StreamOverlay::probability(int label, int frame) const
{
    if (probabilities.empty() || label < 0 || label >= classes || frame < 0 || frame >= frameCount())
        return -1.0f;
    return probabilities[std::size_t(frame) * std::size_t(classes) + std::size_t(label)];
}

void StreamOverlay::setProbabilities(const FloatMatrix &probs)
{
    classes = probs.rows();
    probabilities.resize(std::size_t(probs.cols()) * std::size_t(classes));
    for (int c = 0; c < classes; ++c)
        for (int t = 0; t < probs.cols(); ++t)
            probabilities[std::size_t(t) * std::size_t(classes) + std::size_t(c)] = probs.at(c, t);
}

void StreamOverlay::attachSuggestions(const std::vector<VlmSuggestionView> &all)
{
    suggestions.clear();
    const Segments segments = segmentsFromLabels(prediction);
    for (const VlmSuggestionView &s : all)
        if (std::find(segments.begin(), segments.end(), s.segment) != segments.end())
            suggestions.push_back(s);
}

std::vector<int> StreamOverlay::setMembers(int frame) const
{
    std::vector<int> members;
    if (!sets || frame < 0 || frame >= sets->cols)
        return members;
    for (int c = 0; c < sets->rows; ++c)
        if (sets->at(c, frame))
            members.push_back(c);
    if (!probabilities.empty())
        std::stable_sort(members.begin(), members.end(), [&](int a, int b) { return probability(a, frame) > probability(b, frame); });
    return members;
}

Expected<std::optional<StreamOverlay>> loadStreamOverlay(const QString &predDir, const QString &stream, const Vocabulary &vocabulary,
                                                         int frames, const FlagOptions &flagOptions, const PredictionRecords *records)
{
    const QDir dir(predDir);
    const auto file = [&](const char *suffix) { return dir.filePath(stream + QLatin1String(suffix)); };
    StreamOverlay out;
    out.stream = stream;
    std::optional<FloatMatrix> logits;
    if (QFileInfo::exists(file(".logits.npy"))) {
        Expected<FloatMatrix> m = readFiniteMatrix(file(".logits.npy"), QStringLiteral("logits"), QStringLiteral("class"));
        if (!m)
            return makeError(m.error());
        if (m->rows() != vocabulary.size())
            return makeError(QStringLiteral("%1: %2 classes, but the vocabulary has %3").arg(file(".logits.npy")).arg(m->rows()).arg(vocabulary.size()));
        logits = std::move(*m);
    }
    if (QFileInfo::exists(file(".txt"))) {
        Expected<FrameLabels> labels = readLabelFile(file(".txt"), vocabulary);
        if (!labels)
            return makeError(labels.error());
        out.prediction = std::move(*labels);
    } else if (logits) {
        out.prediction.resize(std::size_t(logits->cols()));
        for (int t = 0; t < logits->cols(); ++t) {
            int best = 0;
            for (int c = 1; c < logits->rows(); ++c)
                if (logits->at(c, t) > logits->at(best, t))
                    best = c;
            out.prediction[std::size_t(t)] = best;
        }
    } else {
        return std::optional<StreamOverlay>();
    }
    const int n = out.frameCount();
    if (frames >= 0 && n != frames)
        return makeError(QStringLiteral("%1: %2 predicted frames, but stream %3 has %4").arg(file(logits ? ".logits.npy" : ".txt")).arg(n).arg(stream).arg(frames));
    if (logits) {
        if (logits->cols() != n)
            return makeError(QStringLiteral("%1: %2 frames, but %3 has %4").arg(file(".logits.npy")).arg(logits->cols()).arg(file(".txt")).arg(n));
        // The temperature `xtas predict` recorded, so the probabilities are the calibrated ones.
        // This stream's: a folder can hold the predictions of several models.
        const QJsonObject record = records ? records->of(stream) : predictionRecord(predDir, stream);
        const double temperature = record.value(QStringLiteral("temperature")).toDouble(1.0);
        const FloatMatrix probs = softmaxColumns(*logits, temperature > 0 ? temperature : 1.0);
        out.setProbabilities(probs);
        out.confidence = frameConfidence(probs);
    }
    if (QFileInfo::exists(file(".confidence.npy"))) { // temperature-scaled: preferred over raw softmax
        Expected<std::vector<float>> v = readRowVector(file(".confidence.npy"), n);
        if (!v)
            return makeError(v.error());
        out.confidence = std::move(*v);
    }
    if (QFileInfo::exists(file(".setsize.npy"))) {
        Expected<std::vector<float>> v = readRowVector(file(".setsize.npy"), n);
        if (!v)
            return makeError(v.error());
        out.setSize = std::move(*v);
    }
    if (QFileInfo::exists(file(".sets.npy"))) {
        Expected<ByteMatrix> sets = readNpyByteMatrix(file(".sets.npy"));
        if (!sets)
            return makeError(sets.error());
        if (sets->rows != vocabulary.size() || sets->cols != n)
            return makeError(QStringLiteral("%1: %2 x %3, expected %4 x %5 (classes x frames)").arg(file(".sets.npy")).arg(sets->rows).arg(sets->cols).arg(vocabulary.size()).arg(n));
        if (out.setSize.empty()) {
            out.setSize.assign(std::size_t(n), 0.0f);
            for (int c = 0; c < sets->rows; ++c)
                for (int t = 0; t < n; ++t)
                    out.setSize[std::size_t(t)] += sets->at(c, t);
        }
        out.sets = std::move(*sets);
    }
    out.flags = flagSegments(out.prediction, out.confidence, flagOptions);
    return std::optional<StreamOverlay>(std::move(out));
}

Expected<void> saveOverlayFolderInfo(const QString &dir, const QString &bundle, const QStringList &streams)
{
    const QJsonObject record{{QStringLiteral("temperature"), 1.0}, {QStringLiteral("bundle"), QFileInfo(bundle).absoluteFilePath()},
                             {QStringLiteral("written_by"), QStringLiteral("xtas-workbench")}};
    return recordPredictions(dir, streams, record);
}

Expected<void> saveStreamOverlay(const QString &dir, const StreamOverlay &overlay, const Vocabulary &vocabulary)
{
    if (!QDir().mkpath(dir))
        return makeError(QStringLiteral("%1: cannot create the folder").arg(dir));
    const QDir out(dir);
    const auto file = [&](const char *suffix) { return out.filePath(overlay.stream + QLatin1String(suffix)); };
    const int n = overlay.frameCount();
    const auto row = [n](const std::vector<float> &v) {
        FloatMatrix m(1, n);
        std::copy(v.begin(), v.end(), m.mutableData());
        return m;
    };
    // The probabilities' logarithm is a logit of temperature 1 (0 clamped: the file must be finite).
    if (!overlay.probabilities.empty()) {
        FloatMatrix logits(overlay.classes, n);
        for (int c = 0; c < overlay.classes; ++c)
            for (int t = 0; t < n; ++t)
                logits.set(c, t, std::log(std::max(overlay.probability(c, t), 1e-30f)));
        if (auto ok = writeNpy(file(".logits.npy"), logits); !ok)
            return ok;
    } else {
        QFile::remove(file(".logits.npy"));
    }
    if (overlay.confidence.size() == std::size_t(n)) {
        if (auto ok = writeNpy(file(".confidence.npy"), row(overlay.confidence)); !ok)
            return ok;
    } else {
        QFile::remove(file(".confidence.npy"));
    }
    if (overlay.setSize.size() == std::size_t(n)) {
        if (auto ok = writeNpy(file(".setsize.npy"), row(overlay.setSize)); !ok)
            return ok;
    } else {
        QFile::remove(file(".setsize.npy"));
    }
    if (overlay.sets) {
        if (auto ok = writeNpy(file(".sets.npy"), *overlay.sets); !ok)
            return ok;
    } else {
        QFile::remove(file(".sets.npy"));
    }
    // The labels last: loadStreamOverlay starts from them, so a stream is complete once they exist.
    return writeLabelFile(file(".txt"), overlay.prediction, vocabulary);
}

Expected<QHash<QString, std::vector<VlmSuggestionView>>> loadVlmSuggestions(const QString &path, const Vocabulary &vocabulary)
{
    Expected<QByteArray> bytes = readWholeFile(path);
    if (!bytes)
        return makeError(bytes.error());
    QJsonParseError parseError;
    const QJsonDocument doc = QJsonDocument::fromJson(*bytes, &parseError);
    if (parseError.error != QJsonParseError::NoError)
        return makeError(QStringLiteral("%1: invalid JSON at byte %2: %3").arg(path).arg(parseError.offset).arg(parseError.errorString()));
    if (!doc.object().value(QStringLiteral("streams")).isArray())
        return makeError(QStringLiteral("%1: no \"streams\" list (not a suggestions.json of xtas vlm)").arg(path));
    QHash<QString, std::vector<VlmSuggestionView>> out;
    const QJsonArray streams = doc.object().value(QStringLiteral("streams")).toArray();
    for (int i = 0; i < streams.size(); ++i) {
        const QJsonObject s = streams[i].toObject();
        const QString name = s.value(QStringLiteral("stream")).toString();
        std::vector<VlmSuggestionView> list;
        const QJsonArray items = s.value(QStringLiteral("suggestions")).toArray();
        for (int j = 0; j < items.size(); ++j) {
            const QJsonObject o = items[j].toObject();
            const QString where = QStringLiteral("%1: streams[%2].suggestions[%3]").arg(path).arg(i).arg(j);
            VlmSuggestionView v;
            v.segment.start = o.value(QStringLiteral("start")).toInt(-1);
            v.segment.end = o.value(QStringLiteral("end")).toInt(-1);
            v.segment.label = vocabulary.id(o.value(QStringLiteral("current")).toString());
            if (v.segment.start < 0 || v.segment.end <= v.segment.start)
                return makeError(QStringLiteral("%1: invalid frame range %2-%3").arg(where).arg(v.segment.start).arg(v.segment.end));
            if (v.segment.label < 0)
                return makeError(QStringLiteral("%1: unknown label \"%2\"").arg(where, o.value(QStringLiteral("current")).toString()));
            const QJsonValue suggested = o.value(QStringLiteral("suggested"));
            if (suggested.isString()) {
                v.suggested = vocabulary.id(suggested.toString());
                if (v.suggested < 0)
                    return makeError(QStringLiteral("%1: unknown suggested label \"%2\"").arg(where, suggested.toString()));
            }
            v.accepted = o.value(QStringLiteral("accepted")).toBool();
            v.answer = o.value(QStringLiteral("answer")).toString();
            list.push_back(v);
        }
        out.insert(name, std::move(list));
    }
    return out;
}

} // namespace xtas
