#pragma once
// Dataset validation: every problem in a dataset folder, each naming the file and the place
// (line, frame, JSON path or demonstration), so a user can fix them all in one pass.

#include <QJsonObject>
#include <QString>

#include <vector>

namespace xtas {

struct Problem {
    enum class Severity { Error, Warning };
    Severity severity = Severity::Error;
    QString code;     // stable machine name, e.g. "frame-count-mismatch"
    QString file;     // relative to the dataset folder when inside it
    QString location; // "line 12", "frame 40", "demonstrations[3]", or empty
    QString message;
    QString toText() const;
};

struct ValidateOptions {
    bool decodeVideos = false; // count video frames by decoding instead of trusting the container
    int maxProblemsPerFile = 20;
};

struct ValidationReport {
    QString root;
    int demonstrations = 0;
    int streams = 0;
    std::vector<Problem> problems;
    int errorCount() const;
    int warningCount() const;
    QString toText() const;
    QJsonObject toJson() const;
};

ValidationReport validateDataset(const QString &folder, const ValidateOptions &options = {});

} // namespace xtas
