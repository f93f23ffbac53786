#include "timelinewidget.h"

#include "annotation/playbackclock.h"
#include "annotation/segmenttrackmodel.h"

#include <QHelpEvent>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QToolTip>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

namespace xtas {

namespace {

constexpr int kLabelRowHeight = 24;
constexpr int kCurveRowHeight = 30;
constexpr int kHeatRowHeight = 18;
constexpr int kGrabPixels = 4;

// The segments of a track as one interface over Segment and AnnotatedSegment vectors.
template <typename Seg>
int firstVisible(const std::vector<Seg> &segs, double frame)
{
    const auto it = std::upper_bound(segs.begin(), segs.end(), frame, [](double f, const Seg &s) { return f < double(s.end); });
    return int(it - segs.begin());
}

QColor heatColor(float value, float maxValue)
{
    if (value <= 0.0f)
        return QColor(150, 150, 150); // an empty set
    const double v = maxValue > 1.0f ? std::clamp((double(value) - 1.0) / (double(maxValue) - 1.0), 0.0, 1.0) : 0.0;
    const QColor low(255, 247, 214), high(177, 0, 38);
    return QColor(int(low.red() + v * (high.red() - low.red())), int(low.green() + v * (high.green() - low.green())),
                  int(low.blue() + v * (high.blue() - low.blue())));
}

} // namespace

TimelineWidget::TimelineWidget(QWidget *parent) : QWidget(parent)
{
    setFocusPolicy(Qt::StrongFocus);
    setMouseTracking(true);
    setAttribute(Qt::WA_OpaquePaintEvent);
    setAccessibleName(tr("Timeline"));
}

void TimelineWidget::setVocabulary(const Vocabulary &vocabulary)
{
    m_vocabulary = vocabulary;
    update();
}

void TimelineWidget::setLength(int frames)
{
    m_length = std::max(0, frames);
    m_playhead = std::clamp(m_playhead, 0, std::max(0, m_length - 1));
    fitAll();
}

void TimelineWidget::setGroundTruth(SegmentTrackModel *model, int offset, const QString &name)
{
    if (m_gt)
        disconnect(m_gt, nullptr, this, nullptr);
    m_gt = model;
    m_gtOffset = offset;
    m_gtName = name;
    m_selected = -1;
    m_dragBoundary = -1;
    if (model) {
        const auto repaint = [this] {
            if (m_selected >= m_gt->rowCount())
                m_selected = m_gt->rowCount() - 1;
            update();
        };
        // An edit during a drag (a key, undo) changes the boundaries under it: the drag ends.
        const auto rowsChanged = [this, repaint] {
            m_dragBoundary = -1;
            repaint();
        };
        connect(model, &QAbstractItemModel::dataChanged, this, repaint);
        connect(model, &QAbstractItemModel::rowsInserted, this, rowsChanged);
        connect(model, &QAbstractItemModel::rowsRemoved, this, rowsChanged);
        connect(model, &QAbstractItemModel::modelReset, this, rowsChanged);
    }
    updateGeometry();
    update();
}

void TimelineWidget::setTracks(std::vector<TimelineTrack> tracks)
{
    m_tracks = std::move(tracks);
    for (TimelineTrack &t : m_tracks)
        if (t.length == 0)
            t.length = !t.values.empty() ? int(t.values.size()) : (t.segments.empty() ? 0 : t.segments.back().end);
    updateGeometry();
    update();
}

void TimelineWidget::setPlayhead(int frame)
{
    frame = std::clamp(frame, 0, std::max(0, m_length - 1));
    if (frame == m_playhead)
        return;
    m_playhead = frame;
    const double width = std::max(1, this->width() - kNameWidth);
    if (m_follow && (frame < m_first || frame >= m_first + width * m_fpp)) {
        m_first = frame - 0.1 * width * m_fpp; // page forward, keeping a little context behind
        clampView();
        Q_EMIT viewChanged();
    }
    update();
}

void TimelineWidget::setSelectedSegment(int row)
{
    m_selected = m_gt && row >= 0 && row < m_gt->rowCount() ? row : -1;
    update();
}

double TimelineWidget::xOfFrame(double frame) const { return kNameWidth + (frame - m_first) / m_fpp; }
double TimelineWidget::frameAtX(double x) const { return m_first + (x - kNameWidth) * m_fpp; }

void TimelineWidget::clampView()
{
    const double width = std::max(1, this->width() - kNameWidth);
    const double maxFpp = std::max(1.0 / 32.0, double(std::max(1, m_length)) / width);
    m_fpp = std::clamp(m_fpp, 1.0 / 32.0, maxFpp); // at most 32 px per frame
    m_first = std::clamp(m_first, 0.0, std::max(0.0, m_length - width * m_fpp));
}

void TimelineWidget::fitAll()
{
    m_first = 0;
    m_fpp = double(std::max(1, m_length)) / std::max(1, width() - kNameWidth);
    clampView();
    Q_EMIT viewChanged();
    update();
}

void TimelineWidget::zoomBy(double factor, double anchorFrame)
{
    const double anchorX = xOfFrame(anchorFrame);
    m_fpp *= factor;
    clampView();
    m_first = anchorFrame - (anchorX - kNameWidth) * m_fpp; // the anchor stays under the same pixel
    clampView();
    Q_EMIT viewChanged();
    update();
}

void TimelineWidget::panBy(double pixels) { setFirstFrame(m_first + pixels * m_fpp); }

double TimelineWidget::visibleFrames() const { return std::max(1, width() - kNameWidth) * m_fpp; }

void TimelineWidget::setView(double first, double framesPerPixel)
{
    if (!(framesPerPixel > 0))
        return;
    m_fpp = framesPerPixel;
    m_first = first;
    clampView();
    Q_EMIT viewChanged();
    update();
}

void TimelineWidget::setFirstFrame(double frame)
{
    if (frame == m_first)
        return;
    m_first = frame;
    clampView();
    Q_EMIT viewChanged();
    update();
}

int TimelineWidget::trackHeight(int row) const
{
    if (row == 0)
        return kLabelRowHeight + 6;
    switch (m_tracks[std::size_t(row - 1)].kind) {
    case TimelineTrack::Kind::Curve: return kCurveRowHeight;
    case TimelineTrack::Kind::Heat: return kHeatRowHeight;
    default: return kLabelRowHeight;
    }
}

QRect TimelineWidget::trackRect(int row) const
{
    int y = kRulerHeight + 2;
    for (int r = 0; r < row; ++r)
        y += trackHeight(r) + 2;
    return QRect(kNameWidth, y, std::max(1, width() - kNameWidth), trackHeight(row));
}

int TimelineWidget::rowAt(int y) const
{
    for (int r = 0; r < trackCount(); ++r) {
        const QRect rect = trackRect(r);
        if (y >= rect.top() - 1 && y <= rect.bottom() + 1)
            return r;
    }
    return -1;
}

QSize TimelineWidget::sizeHint() const
{
    // Room for the ruler and a few tracks even before a stream is selected.
    return QSize(900, std::max(trackRect(trackCount() - 1).bottom(), trackRect(0).bottom() + 3 * (kLabelRowHeight + 2)) + 8);
}

QSize TimelineWidget::minimumSizeHint() const { return QSize(300, kRulerHeight + kLabelRowHeight + 12); }

QColor TimelineWidget::labelColor(int label) const
{
    return label >= 0 && label < m_vocabulary.size() ? m_vocabulary.color(label) : QColor(225, 225, 225);
}

void TimelineWidget::paintEvent(QPaintEvent *)
{
    QPainter p(this);
    p.fillRect(rect(), palette().color(QPalette::Base));
    p.fillRect(QRect(0, 0, kNameWidth, height()), palette().color(QPalette::Window));
    paintRuler(p);
    if (!m_message.isEmpty() && !m_gt) {
        p.setPen(palette().color(QPalette::PlaceholderText));
        p.drawText(trackRect(0).adjusted(8, 0, 0, 0), Qt::AlignVCenter | Qt::AlignLeft, m_message);
    }
    for (int row = 0; row < trackCount(); ++row) {
        const QRect r = trackRect(row);
        const TimelineTrack *track = row == 0 ? nullptr : &m_tracks[std::size_t(row - 1)];
        p.setPen(palette().color(QPalette::WindowText));
        const QString name = row == 0 ? m_gtName : track->name;
        p.drawText(QRect(6, r.top(), kNameWidth - 10, r.height()), Qt::AlignVCenter | Qt::AlignLeft,
                   p.fontMetrics().elidedText(name, Qt::ElideRight, kNameWidth - 10));
        p.save();
        p.setClipRect(r);
        if (!track || track->kind == TimelineTrack::Kind::Labels || track->kind == TimelineTrack::Kind::Spans)
            paintLabels(p, row == 0 ? r.adjusted(0, 3, 0, -3) : r, track);
        else if (track->kind == TimelineTrack::Kind::Curve)
            paintCurve(p, r, *track);
        else
            paintHeat(p, r, *track);
        p.restore();
    }
    // The end of the demonstration, the drag preview and the playhead over everything.
    const int bottom = trackRect(trackCount() - 1).bottom();
    const double endX = xOfFrame(m_length);
    if (endX < width())
        p.fillRect(QRectF(endX, kRulerHeight, width() - endX, bottom - kRulerHeight), palette().color(QPalette::Window));
    if (m_dragBoundary > 0) {
        const double x = xOfFrame(m_dragFrame + m_gtOffset);
        p.setPen(QPen(palette().color(QPalette::Highlight), 2, Qt::DashLine));
        p.drawLine(QPointF(x, kRulerHeight), QPointF(x, bottom));
        p.drawText(QPointF(x + 4, trackRect(0).bottom() + 12), tr("frame %1").arg(m_dragFrame));
    }
    const double px = xOfFrame(m_playhead) + 0.5 / std::max(1.0, m_fpp);
    if (px >= kNameWidth) {
        p.setPen(QPen(QColor(220, 30, 30), 1.5));
        p.drawLine(QPointF(px, 0), QPointF(px, bottom + 2));
    }
    if (hasFocus()) {
        p.setPen(QPen(palette().color(QPalette::Highlight), 1));
        p.drawRect(rect().adjusted(0, 0, -1, -1));
    }
}

void TimelineWidget::paintRuler(QPainter &p)
{
    const QRect r(kNameWidth, 0, width() - kNameWidth, kRulerHeight);
    p.fillRect(r, palette().color(QPalette::AlternateBase));
    p.setPen(palette().color(QPalette::WindowText));
    p.drawText(QRect(6, 0, kNameWidth - 10, kRulerHeight), Qt::AlignVCenter, tr("frame %1").arg(m_playhead));
    // A tick step of 1, 2 or 5 x 10^k frames, far enough apart for its "frame  time" label.
    const int labelWidth = p.fontMetrics().horizontalAdvance(QStringLiteral("%1  %2").arg(m_length).arg(formatFrameTime(m_length, m_fps))) + 16;
    const double minStep = std::max(80, labelWidth) * m_fpp;
    double step = 1;
    while (step < minStep)
        step *= (QString::number(step).startsWith(QLatin1Char('2')) ? 2.5 : 2.0);
    const qint64 istep = std::max<qint64>(1, qint64(step));
    const qint64 first = (qint64(m_first) / istep) * istep;
    const double lastFrame = frameAtX(width());
    for (qint64 f = first; f <= lastFrame && f <= m_length; f += istep) {
        const double x = xOfFrame(double(f));
        if (x < kNameWidth)
            continue;
        p.drawLine(QPointF(x, kRulerHeight - 6), QPointF(x, kRulerHeight));
        // At the right edge the label is shortened to the frame, or left out, rather than cut.
        QString label = QStringLiteral("%1  %2").arg(f).arg(formatFrameTime(f, m_fps));
        if (x + 3 + p.fontMetrics().horizontalAdvance(label) > width())
            label = QString::number(f);
        if (x + 3 + p.fontMetrics().horizontalAdvance(label) <= width())
            p.drawText(QPointF(x + 3, kRulerHeight - 8), label);
    }
}

void TimelineWidget::paintLabels(QPainter &p, const QRect &r, const TimelineTrack *track)
{
    // Ground truth comes from the model's document, other tracks from their segments.
    const int offset = track ? track->offset : m_gtOffset;
    const bool spans = track && track->kind == TimelineTrack::Kind::Spans;
    const auto paintAll = [&](const auto &segs) {
        const double lastFrame = frameAtX(r.right() + 1) - offset;
        int painted = r.left(); // pixel columns left of this are already drawn
        for (int i = firstVisible(segs, m_first - offset); i < int(segs.size()) && segs[std::size_t(i)].start < lastFrame; ++i) {
            const auto &s = segs[std::size_t(i)];
            int x0 = int(std::floor(xOfFrame(s.start + offset)));
            int x1 = int(std::floor(xOfFrame(s.end + offset)));
            if (x1 <= painted && x0 < painted)
                continue; // lies inside a column drawn already: sub-pixel segments collapse
            x0 = std::max(x0, painted);
            x1 = std::max(x1, x0 + 1);
            const QColor color = spans && s.label < 0 ? QColor(255, 140, 0) : labelColor(s.label);
            p.fillRect(QRect(x0, r.top(), x1 - x0, r.height()), color);
            if (x1 - x0 >= 3) {
                p.setPen(color.darker(140));
                p.drawLine(x0, r.top(), x0, r.bottom());
            }
            painted = x1;
            if (x1 - x0 > 40) {
                QString text = spans && i < (track ? track->spanTexts.size() : 0) ? track->spanTexts[i]
                               : s.label >= 0 ? m_vocabulary.displayName(s.label) : (spans ? QString() : tr("unlabelled"));
                p.setPen(color.lightnessF() < 0.5 ? Qt::white : Qt::black);
                p.drawText(QRect(x0 + 3, r.top(), x1 - x0 - 6, r.height()), Qt::AlignVCenter | Qt::AlignLeft,
                           p.fontMetrics().elidedText(text, Qt::ElideRight, x1 - x0 - 6));
            }
        }
    };
    if (track) {
        paintAll(track->segments);
        return;
    }
    if (!m_gt)
        return;
    const auto &segs = m_gt->document().segments;
    paintAll(segs);
    if (m_selected >= 0 && m_selected < int(segs.size())) {
        const AnnotatedSegment &s = segs[std::size_t(m_selected)];
        const double x0 = std::max<double>(r.left(), xOfFrame(s.start + offset));
        const double x1 = std::min<double>(r.right() + 1, xOfFrame(s.end + offset));
        p.setPen(QPen(palette().color(QPalette::Highlight), 3));
        p.setBrush(Qt::NoBrush);
        p.drawRect(QRectF(x0 + 1.5, r.top() + 1.5, std::max(1.0, x1 - x0 - 3), r.height() - 3));
    }
}

void TimelineWidget::paintCurve(QPainter &p, const QRect &r, const TimelineTrack &track)
{
    // Per pixel column the min..max of the frames under it, so a zoomed-out curve keeps its dips.
    const QColor fill(60, 110, 200, 70), line(40, 90, 190);
    const int n = int(track.values.size());
    for (int x = r.left(); x <= r.right(); ++x) {
        const int a = int(std::floor(frameAtX(x))) - track.offset;
        const int b = std::max(a + 1, int(std::floor(frameAtX(x + 1))) - track.offset);
        if (b <= 0 || a >= n)
            continue;
        float lo = 1e9f, hi = -1e9f;
        for (int t = std::max(0, a); t < std::min(n, b); ++t) {
            lo = std::min(lo, track.values[std::size_t(t)]);
            hi = std::max(hi, track.values[std::size_t(t)]);
        }
        const auto y = [&](float v) { return r.bottom() - int(std::clamp(v, 0.0f, 1.0f) * float(r.height() - 2)); };
        p.setPen(fill); // the area under the curve, then its min..max in this column
        p.drawLine(x, r.bottom(), x, y(hi));
        p.setPen(line);
        p.drawLine(x, y(lo), x, y(hi));
    }
}

void TimelineWidget::paintHeat(QPainter &p, const QRect &r, const TimelineTrack &track)
{
    // Per pixel column the largest value under it; runs of one colour are one rectangle.
    const int n = int(track.values.size());
    int runStart = -1;
    QColor runColor;
    const auto flush = [&](int x) {
        if (runStart >= 0)
            p.fillRect(QRect(runStart, r.top(), x - runStart, r.height()), runColor);
        runStart = -1;
    };
    for (int x = r.left(); x <= r.right(); ++x) {
        const int a = int(std::floor(frameAtX(x))) - track.offset;
        const int b = std::max(a + 1, int(std::floor(frameAtX(x + 1))) - track.offset);
        if (b <= 0 || a >= n) {
            flush(x);
            continue;
        }
        float hi = 0;
        for (int t = std::max(0, a); t < std::min(n, b); ++t)
            hi = std::max(hi, track.values[std::size_t(t)]);
        const QColor c = heatColor(hi, track.maxValue);
        if (runStart < 0 || c != runColor) {
            flush(x);
            runStart = x;
            runColor = c;
        }
    }
    flush(r.right() + 1);
}

int TimelineWidget::boundaryNear(int x) const
{
    if (!m_gt)
        return -1;
    const auto &segs = m_gt->document().segments;
    const double frame = frameAtX(x) - m_gtOffset;
    const int i = firstVisible(segs, frame);
    int best = -1;
    double bestDistance = kGrabPixels + 0.5;
    for (int b = std::max(1, i - 1); b <= std::min(int(segs.size()) - 1, i + 1); ++b) {
        const double d = std::abs(xOfFrame(segs[std::size_t(b)].start + m_gtOffset) - x);
        if (d < bestDistance) {
            bestDistance = d;
            best = b;
        }
    }
    return best;
}

QString TimelineWidget::tooltipAt(const QPoint &pos) const
{
    const int row = rowAt(pos.y());
    if (row < 0 || pos.x() < kNameWidth)
        return {};
    const int demoFrame = int(std::floor(frameAtX(pos.x())));
    const auto segmentText = [&](const Segment &s, const QString &source) {
        QString text = QStringLiteral("<b>%1</b><br>").arg((s.label >= 0 ? m_vocabulary.displayName(s.label) : tr("unlabelled")).toHtmlEscaped());
        text += tr("frames %1-%2 (%3 frames, %4 s)").arg(s.start).arg(s.end - 1).arg(s.length()).arg(m_fps.secondsOf(s.length()), 0, 'f', 2);
        if (!source.isEmpty())
            text += QStringLiteral("<br>") + source.toHtmlEscaped();
        return text;
    };
    if (row == 0) {
        if (!m_gt)
            return {};
        const auto &segs = m_gt->document().segments;
        const int frame = demoFrame - m_gtOffset;
        const int i = firstVisible(segs, frame);
        if (i >= int(segs.size()) || segs[std::size_t(i)].start > frame)
            return {};
        const AnnotatedSegment &s = segs[std::size_t(i)];
        const QString source = s.author.isEmpty() ? SegmentTrackModel::provenanceText(s.source) : tr("%1 by %2").arg(SegmentTrackModel::provenanceText(s.source), s.author);
        return QStringLiteral("%1: %2").arg(m_gtName.toHtmlEscaped(), segmentText(s.segment(), source));
    }
    const TimelineTrack &track = m_tracks[std::size_t(row - 1)];
    const int frame = demoFrame - track.offset;
    if (frame < 0 || frame >= track.length)
        return {};
    if (track.tooltip)
        if (QString custom = track.tooltip(frame); !custom.isEmpty())
            return custom;
    if (track.kind == TimelineTrack::Kind::Labels || track.kind == TimelineTrack::Kind::Spans) {
        const int i = firstVisible(track.segments, frame);
        if (i >= int(track.segments.size()) || track.segments[std::size_t(i)].start > frame)
            return {};
        const QString extra = i < track.spanTexts.size() ? track.spanTexts[i] : QString();
        return QStringLiteral("%1: %2").arg(track.name.toHtmlEscaped(), segmentText(track.segments[std::size_t(i)], extra));
    }
    return tr("%1 at frame %2: %3").arg(track.name).arg(frame).arg(track.values[std::size_t(frame)], 0, 'f', 3);
}

bool TimelineWidget::event(QEvent *event)
{
    if (event->type() == QEvent::ToolTip) {
        auto *help = static_cast<QHelpEvent *>(event);
        const QString text = tooltipAt(help->pos());
        if (text.isEmpty())
            QToolTip::hideText();
        else
            QToolTip::showText(help->globalPos(), text, this);
        return true;
    }
    return QWidget::event(event);
}

void TimelineWidget::mousePressEvent(QMouseEvent *event)
{
    if (event->button() != Qt::LeftButton || event->position().x() < kNameWidth)
        return QWidget::mousePressEvent(event);
    const int x = int(event->position().x());
    const int row = rowAt(int(event->position().y()));
    if (row == 0 && m_gt) {
        if (const int b = boundaryNear(x); b > 0) {
            m_dragBoundary = b;
            m_dragFrame = m_gt->document().segments[std::size_t(b)].start;
            update();
            return;
        }
        const int frame = int(std::floor(frameAtX(x))) - m_gtOffset;
        const int hit = segmentAt(m_gt->document().plainSegments(), frame);
        if (hit >= 0) {
            m_selected = hit;
            Q_EMIT segmentSelected(hit);
        }
    }
    m_scrubbing = true;
    Q_EMIT seekRequested(std::clamp(int(std::floor(frameAtX(x))), 0, std::max(0, m_length - 1)));
    update();
}

void TimelineWidget::mouseMoveEvent(QMouseEvent *event)
{
    const int x = int(event->position().x());
    if (m_dragBoundary > 0 && (!m_gt || m_dragBoundary >= m_gt->rowCount()))
        m_dragBoundary = -1; // the track went away or shrank mid-drag
    if (m_dragBoundary > 0) {
        const auto &segs = m_gt->document().segments;
        const int lo = segs[std::size_t(m_dragBoundary - 1)].start + 1;
        const int hi = segs[std::size_t(m_dragBoundary)].end - 1;
        const int frame = std::clamp(int(std::lround(frameAtX(x))) - m_gtOffset, lo, hi);
        if (frame != m_dragFrame) {
            m_dragFrame = frame;
            Q_EMIT seekRequested(frame + m_gtOffset); // the views show the frame the boundary would start
        }
        update();
        return;
    }
    if (m_scrubbing && (event->buttons() & Qt::LeftButton)) {
        Q_EMIT seekRequested(std::clamp(int(std::floor(frameAtX(x))), 0, std::max(0, m_length - 1)));
        return;
    }
    const bool onBoundary = rowAt(int(event->position().y())) == 0 && x >= kNameWidth && boundaryNear(x) > 0;
    setCursor(onBoundary ? Qt::SplitHCursor : Qt::ArrowCursor);
}

void TimelineWidget::mouseReleaseEvent(QMouseEvent *event)
{
    m_scrubbing = false;
    if (m_dragBoundary > 0 && (!m_gt || m_dragBoundary >= m_gt->rowCount()))
        m_dragBoundary = -1;
    if (m_dragBoundary > 0 && event->button() == Qt::LeftButton) {
        const int boundary = m_dragBoundary;
        m_dragBoundary = -1;
        update();
        if (m_gt && m_dragFrame != m_gt->document().segments[std::size_t(boundary)].start)
            Q_EMIT boundaryMoved(boundary, m_dragFrame); // one gesture, one undo step
        return;
    }
    QWidget::mouseReleaseEvent(event);
}

void TimelineWidget::wheelEvent(QWheelEvent *event)
{
    const QPoint delta = event->angleDelta();
    if (delta.x() != 0 || (event->modifiers() & Qt::ShiftModifier)) {
        const int d = delta.x() != 0 ? delta.x() : delta.y();
        panBy(-d / 120.0 * 60.0);
    } else if (delta.y() != 0) {
        zoomBy(std::pow(0.8, delta.y() / 120.0), frameAtX(event->position().x()));
    }
    event->accept();
}

void TimelineWidget::keyPressEvent(QKeyEvent *event)
{
    if (event->key() == Qt::Key_Escape && m_dragBoundary > 0) {
        m_dragBoundary = -1; // a cancelled drag changes nothing
        update();
        return;
    }
    QWidget::keyPressEvent(event);
}

void TimelineWidget::resizeEvent(QResizeEvent *event)
{
    // Keep the zoom level but never show past the end.
    const bool fitted = m_first == 0 && std::abs(m_fpp * std::max(1, event->oldSize().width() - kNameWidth) - std::max(1, m_length)) < 1.0;
    if (fitted) {
        fitAll();
    } else {
        clampView();
        Q_EMIT viewChanged();
    }
    QWidget::resizeEvent(event);
}

} // namespace xtas
