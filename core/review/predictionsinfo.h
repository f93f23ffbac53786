#pragma once
// predictions.json of a prediction folder (`xtas predict --out`, the workbench's kept
// predictions): how each stream's files were made. One record per stream under "streams"
// (bundle, temperature, causal, sets, split, written_by), so that a folder written by several
// models (another split, another bundle, the workbench's inference on one stream) reads each
// stream's logits with the temperature of the model that wrote them. The top-level fields are the
// last writer's, as folders written before the per-stream records had only those.
// Headless: no torch.

#include "common/expected.h"

#include <QJsonObject>
#include <QString>
#include <QStringList>

namespace xtas {

// The record of `stream`: its "streams" entry, else (a folder from before the records) the
// top-level fields; empty when there is no predictions.json or it cannot be read.
QJsonObject predictionRecord(const QString &dir, const QString &stream);

// Every stream's record of dir/predictions.json, read once: for loaders of a whole folder, which
// would otherwise parse a file of N records once for each of the N streams. A snapshot: a
// loader that read files after it checks isCurrent() (a writer may have replaced streams and
// their records meanwhile) and loads again if not.
class PredictionRecords {
public:
    static PredictionRecords read(const QString &dir);
    QJsonObject of(const QString &stream) const; // as predictionRecord(dir, stream)
    // Whether dir/predictions.json still holds what was read (or is still absent).
    bool isCurrent() const;
    // Why the file could not be read ("" when it was, or there is none): its streams have no record.
    QString error() const { return m_error; }

private:
    QString m_dir, m_error;
    QByteArray m_bytes;
    QJsonObject m_info;
};

// Records `record` for `streams` in dir/predictions.json (atomically, under a lock file beside
// it), keeping every other stream's record. A folder from before the records gives its top-level
// fields to the streams it already holds (<stream>.txt or .logits.npy); a predictions.json that is
// not a JSON object holds nothing to keep and is replaced; one that cannot be read is an error.
Expected<void> recordPredictions(const QString &dir, const QStringList &streams, const QJsonObject &record);
// Removes the records of `streams`, before their files are replaced: a writer that stops halfway
// leaves no record that passes for the new files' (such a stream reads with temperature 1).
Expected<void> forgetPredictions(const QString &dir, const QStringList &streams);

} // namespace xtas
