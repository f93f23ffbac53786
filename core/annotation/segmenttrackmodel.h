#pragma once
// SegmentTrackModel: the segments of one annotation track as a Qt table model (one row per
// segment: start, end, frames, label, source, author), so lists, inspectors and the timeline
// read the same data. It is changed only through setDocument(), which reports the smallest
// row change (common prefix and suffix kept), so views keep their selection and scroll position.

#include "data/annotationdocument.h"
#include "data/vocabulary.h"

#include <QAbstractTableModel>

namespace xtas {

class SegmentTrackModel : public QAbstractTableModel {
    Q_OBJECT
public:
    enum Column { StartColumn, EndColumn, LengthColumn, LabelColumn, SourceColumn, AuthorColumn, ColumnCount };
    enum Role { LabelIdRole = Qt::UserRole + 1, StartRole, EndRole };

    explicit SegmentTrackModel(Vocabulary vocabulary, QObject *parent = nullptr);

    const AnnotationDocument &document() const { return m_doc; }
    const Vocabulary &vocabulary() const { return m_vocabulary; }
    void setDocument(const AnnotationDocument &doc);

    int rowCount(const QModelIndex &parent = {}) const override;
    int columnCount(const QModelIndex &parent = {}) const override;
    QVariant data(const QModelIndex &index, int role = Qt::DisplayRole) const override;
    QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;

    QString labelText(int label) const;
    // "human", "model", "VLM", "import" in the interface language.
    static QString provenanceText(Provenance source);

private:
    Vocabulary m_vocabulary;
    AnnotationDocument m_doc;
};

} // namespace xtas
