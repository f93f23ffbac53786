#include "annotation/segmenttrackmodel.h"

#include <QColor>

namespace xtas {

SegmentTrackModel::SegmentTrackModel(Vocabulary vocabulary, QObject *parent)
    : QAbstractTableModel(parent), m_vocabulary(std::move(vocabulary))
{
}

void SegmentTrackModel::setDocument(const AnnotationDocument &next)
{
    const AnnotationDocument doc = next; // `next` may be our own document
    const std::vector<AnnotatedSegment> &before = m_doc.segments;
    const std::vector<AnnotatedSegment> &after = doc.segments;
    std::size_t prefix = 0;
    while (prefix < before.size() && prefix < after.size() && before[prefix] == after[prefix])
        ++prefix;
    std::size_t suffix = 0;
    while (suffix < before.size() - prefix && suffix < after.size() - prefix
           && before[before.size() - 1 - suffix] == after[after.size() - 1 - suffix])
        ++suffix;
    const int oldMiddle = int(before.size() - prefix - suffix);
    const int newMiddle = int(after.size() - prefix - suffix);
    const int first = int(prefix);
    const int common = std::min(oldMiddle, newMiddle);
    // Rows that exist before and after change in place; the rest are removed or inserted.
    if (oldMiddle > newMiddle) {
        beginRemoveRows({}, first + common, first + oldMiddle - 1);
        m_doc.segments.erase(m_doc.segments.begin() + first + common, m_doc.segments.begin() + first + oldMiddle);
        endRemoveRows();
    } else if (newMiddle > oldMiddle) {
        beginInsertRows({}, first + common, first + newMiddle - 1);
        m_doc.segments.insert(m_doc.segments.begin() + first + common, after.begin() + first + common, after.begin() + first + newMiddle);
        endInsertRows();
    }
    m_doc.stream = doc.stream;
    m_doc.frameCount = doc.frameCount;
    m_doc.mistakes = doc.mistakes; // not rows of the model, but part of the document
    m_doc.state = doc.state; // done / approved, and who set it when
    m_doc.stateAuthor = doc.stateAuthor;
    m_doc.stateTime = doc.stateTime;
    for (int i = 0; i < common; ++i)
        m_doc.segments[std::size_t(first + i)] = after[std::size_t(first + i)];
    if (common > 0)
        Q_EMIT dataChanged(index(first, 0), index(first + common - 1, ColumnCount - 1));
}

int SegmentTrackModel::rowCount(const QModelIndex &parent) const
{
    return parent.isValid() ? 0 : int(m_doc.segments.size());
}

int SegmentTrackModel::columnCount(const QModelIndex &parent) const { return parent.isValid() ? 0 : ColumnCount; }

QString SegmentTrackModel::labelText(int label) const
{
    return label == kUnlabelled ? tr("(unlabelled)") : m_vocabulary.displayName(label);
}

QString SegmentTrackModel::provenanceText(Provenance source)
{
    switch (source) {
    case Provenance::Human: return tr("human");
    case Provenance::Model: return tr("model");
    case Provenance::Vlm: return tr("VLM");
    case Provenance::Import: return tr("import");
    }
    return {};
}

QVariant SegmentTrackModel::data(const QModelIndex &index, int role) const
{
    if (!checkIndex(index, CheckIndexOption::IndexIsValid | CheckIndexOption::ParentIsInvalid))
        return {};
    const AnnotatedSegment &s = m_doc.segments[std::size_t(index.row())];
    switch (role) {
    case LabelIdRole: return s.label;
    case StartRole: return s.start;
    case EndRole: return s.end;
    case Qt::DecorationRole:
        if (index.column() == LabelColumn && s.label != kUnlabelled)
            return m_vocabulary.color(s.label);
        return {};
    case Qt::TextAlignmentRole:
        return index.column() <= LengthColumn ? QVariant(int(Qt::AlignRight | Qt::AlignVCenter)) : QVariant();
    case Qt::DisplayRole:
    case Qt::ToolTipRole:
        switch (index.column()) {
        case StartColumn: return s.start;
        case EndColumn: return s.end;
        case LengthColumn: return s.end - s.start;
        case LabelColumn: return labelText(s.label);
        case SourceColumn: return provenanceText(s.source);
        case AuthorColumn: return s.author;
        default: return {};
        }
    default: return {};
    }
}

QVariant SegmentTrackModel::headerData(int section, Qt::Orientation orientation, int role) const
{
    if (orientation == Qt::Horizontal && role == Qt::ToolTipRole && (section == StartColumn || section == EndColumn))
        return tr("Frames of this stream, counted from 0; the end is the first frame after the segment");
    if (role != Qt::DisplayRole)
        return {};
    if (orientation == Qt::Vertical)
        return section + 1;
    switch (section) {
    case StartColumn: return tr("Start");
    case EndColumn: return tr("End (excl.)");
    case LengthColumn: return tr("Frames");
    case LabelColumn: return tr("Label");
    case SourceColumn: return tr("Source");
    case AuthorColumn: return tr("Author");
    default: return {};
    }
}

} // namespace xtas
