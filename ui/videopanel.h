#pragma once
// VideoPanel: every view of one demonstration side by side, showing the same instant: the
// demonstration frame minus each stream's frame offset. Frames are decoded with OpenCV through
// VideoFrameReader (frame-exact seeks, sequential reads while playing) and painted by FrameView,
// the project's own widget, so grab() captures them (QVideoWidget's grab is blank).

#include "data/dataset.h"
#include "media/videoframereader.h"

#include <QImage>
#include <QWidget>

#include <memory>
#include <vector>

namespace xtas {

// One view: the frame scaled to fit, its caption, or why there is no frame.
class FrameView : public QWidget {
    Q_OBJECT
public:
    explicit FrameView(QWidget *parent = nullptr);
    void setFrame(const QImage &image, const QString &caption);
    void setMessage(const QString &message, const QString &caption);
    void setActive(bool active);
    const QImage &image() const { return m_image; }
    QString caption() const { return m_caption; }
    QString message() const { return m_message; }
    QSize sizeHint() const override { return QSize(480, 360); }

protected:
    void paintEvent(QPaintEvent *event) override;

private:
    QImage m_image;
    QString m_caption;
    QString m_message;
    bool m_active = false;
};

class VideoPanel : public QWidget {
    Q_OBJECT
public:
    explicit VideoPanel(QWidget *parent = nullptr);
    ~VideoPanel() override;

    void clear();
    void setDemonstration(const Dataset &dataset, const Demonstration &demo, const QString &activeStream);
    // Frames of the demonstration timeline: max over views of offset + frames.
    int length() const { return m_length; }
    Rational fps() const { return m_fps; }
    // Shows demonstration frame `frame` in every view.
    void showFrame(int frame);
    int viewCount() const { return int(m_views.size()); }
    FrameView *view(int i) const { return m_views[std::size_t(i)].widget; }

private:
    struct View {
        StreamInfo stream;
        std::unique_ptr<VideoFrameReader> reader;
        QString error;
        FrameView *widget = nullptr;
    };
    std::vector<View> m_views;
    int m_length = 0;
    Rational m_fps;
};

} // namespace xtas
