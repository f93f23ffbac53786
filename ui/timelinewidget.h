#pragma once
// TimelineWidget: one custom-painted timeline of a demonstration: a time ruler, the editable
// ground-truth track (read from a SegmentTrackModel) and read-only tracks (predictions per view,
// confidence curve, conformal set-size heat strip, flagged segments, VLM suggestions), each placed
// on the demonstration timeline by its stream's frame offset. Zoom (wheel, keys) and pan, a
// playhead, click to seek, hover tooltips, boundary dragging on the ground truth. Painting only
// visits what is visible and draws at most one rectangle per pixel column, so it stays fast on
// 100k-frame streams with thousands of segments (bench/bench_timeline).
//
// The widget never edits: a finished boundary drag is reported by boundaryMoved() and the owner
// pushes the undo command.

#include "data/dataset.h"
#include "data/segments.h"
#include "data/vocabulary.h"

#include <QPointer>
#include <QWidget>

#include <functional>
#include <vector>

namespace xtas {

class SegmentTrackModel;

struct TimelineTrack {
    enum class Kind { Labels, Curve, Heat, Spans };
    QString name;
    Kind kind = Kind::Labels;
    int offset = 0;              // demonstration frame of the track's frame 0
    Segments segments;           // Labels and Spans (a span's label colours it; -1: the flag colour)
    QStringList spanTexts;       // Spans: the text drawn in each span (optional)
    std::vector<float> values;   // Curve (0..1) and Heat (e.g. set size)
    float maxValue = 1.0f;       // Heat: the value drawn darkest
    int length = 0;              // frames of the track (Curve/Heat: values.size())
    // Hover text for a frame of this track (track frames); empty: the default text.
    std::function<QString(int frame)> tooltip;
};

class TimelineWidget : public QWidget {
    Q_OBJECT
public:
    explicit TimelineWidget(QWidget *parent = nullptr);

    void setVocabulary(const Vocabulary &vocabulary);
    void setFps(Rational fps) { m_fps = fps; update(); }
    // Frames of the demonstration timeline; resets zoom to show everything.
    void setLength(int frames);
    int length() const { return m_length; }
    // The editable track; `model` may be null (nothing to edit).
    void setGroundTruth(SegmentTrackModel *model, int offset, const QString &name);
    bool hasGroundTruth() const { return !m_gt.isNull(); }
    void setTracks(std::vector<TimelineTrack> tracks);
    const std::vector<TimelineTrack> &tracks() const { return m_tracks; }
    void setMessage(const QString &message) { m_message = message; update(); }

    int playhead() const { return m_playhead; }
    void setPlayhead(int frame);
    int selectedSegment() const { return m_selected; }
    void setSelectedSegment(int row);

    // View: the first visible frame and frames per pixel.
    double firstFrame() const { return m_first; }
    double framesPerPixel() const { return m_fpp; }
    void zoomBy(double factor, double anchorFrame);
    void zoomIn() { zoomBy(0.5, m_playhead); }
    void zoomOut() { zoomBy(2.0, m_playhead); }
    void fitAll();
    void panBy(double pixels);
    // Frames the plot shows at the current zoom, and scrolling to a first frame (clamped).
    double visibleFrames() const;
    void setFirstFrame(double frame);
    // A zoom and first frame in view (restored from an earlier session; kept when the widget resizes).
    void setView(double first, double framesPerPixel);
    void setFollowPlayhead(bool follow) { m_follow = follow; }

    // Geometry, public for tests and for the owner's hit tests.
    int plotLeft() const { return kNameWidth; }
    double xOfFrame(double frame) const;
    double frameAtX(double x) const;
    QRect trackRect(int row) const; // row 0: ground truth, then tracks()
    int trackCount() const { return 1 + int(m_tracks.size()); }
    QString tooltipAt(const QPoint &pos) const;

    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

Q_SIGNALS:
    void seekRequested(int frame);
    void segmentSelected(int row);
    // The boundary before ground-truth segment `boundary` was dragged to `streamFrame`.
    void boundaryMoved(int boundary, int streamFrame);
    void viewChanged();

protected:
    void paintEvent(QPaintEvent *event) override;
    void mousePressEvent(QMouseEvent *event) override;
    void mouseMoveEvent(QMouseEvent *event) override;
    void mouseReleaseEvent(QMouseEvent *event) override;
    void wheelEvent(QWheelEvent *event) override;
    void keyPressEvent(QKeyEvent *event) override;
    void resizeEvent(QResizeEvent *event) override;
    bool event(QEvent *event) override;

private:
    static constexpr int kNameWidth = 150;
    static constexpr int kRulerHeight = 22;

    int rowAt(int y) const;
    int trackHeight(int row) const;
    int boundaryNear(int x) const;
    void clampView();
    void paintRuler(class QPainter &p);
    void paintLabels(QPainter &p, const QRect &r, const TimelineTrack *track);
    void paintCurve(QPainter &p, const QRect &r, const TimelineTrack &track);
    void paintHeat(QPainter &p, const QRect &r, const TimelineTrack &track);
    QColor labelColor(int label) const;

    Vocabulary m_vocabulary;
    Rational m_fps;
    int m_length = 0;
    QPointer<SegmentTrackModel> m_gt;
    int m_gtOffset = 0;
    QString m_gtName;
    std::vector<TimelineTrack> m_tracks;
    QString m_message;
    int m_playhead = 0;
    int m_selected = -1;
    double m_first = 0;
    double m_fpp = 1;
    bool m_follow = true;
    int m_dragBoundary = -1;
    int m_dragFrame = 0;
    bool m_scrubbing = false;
};

} // namespace xtas
