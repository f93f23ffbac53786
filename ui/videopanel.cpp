#include "videopanel.h"

#include <QHBoxLayout>
#include <QPainter>

namespace xtas {

FrameView::FrameView(QWidget *parent) : QWidget(parent)
{
    setAttribute(Qt::WA_OpaquePaintEvent);
    setMinimumSize(160, 120);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

void FrameView::setFrame(const QImage &image, const QString &caption)
{
    m_image = image;
    m_caption = caption;
    m_message.clear();
    update();
}

void FrameView::setMessage(const QString &message, const QString &caption)
{
    m_image = QImage();
    m_message = message;
    m_caption = caption;
    update();
}

void FrameView::setActive(bool active)
{
    m_active = active;
    update();
}

void FrameView::paintEvent(QPaintEvent *)
{
    QPainter p(this);
    p.fillRect(rect(), QColor(24, 24, 24));
    if (!m_image.isNull()) {
        const QSize fitted = m_image.size().scaled(size(), Qt::KeepAspectRatio);
        const QRect target(QPoint((width() - fitted.width()) / 2, (height() - fitted.height()) / 2), fitted);
        p.setRenderHint(QPainter::SmoothPixmapTransform);
        p.drawImage(target, m_image);
    } else if (!m_message.isEmpty()) {
        p.setPen(QColor(200, 200, 200));
        p.drawText(rect().adjusted(12, 12, -12, -12), Qt::AlignCenter | Qt::TextWordWrap, m_message);
    }
    if (!m_caption.isEmpty()) {
        const QRect box = p.fontMetrics().boundingRect(m_caption).adjusted(-6, -3, 6, 3).translated(10 - p.fontMetrics().boundingRect(m_caption).left(), 8 + p.fontMetrics().ascent());
        p.fillRect(box, QColor(0, 0, 0, 160));
        p.setPen(Qt::white);
        p.drawText(box, Qt::AlignCenter, m_caption);
    }
    if (m_active) {
        p.setPen(QPen(palette().color(QPalette::Highlight), 3));
        p.drawRect(rect().adjusted(1, 1, -2, -2));
    }
}

VideoPanel::VideoPanel(QWidget *parent) : QWidget(parent)
{
    auto *layout = new QHBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(6);
    setAccessibleName(tr("Synchronised views"));
}

VideoPanel::~VideoPanel() = default;

void VideoPanel::clear()
{
    for (View &v : m_views)
        delete v.widget;
    m_views.clear();
    m_length = 0;
}

void VideoPanel::setDemonstration(const Dataset &dataset, const Demonstration &demo, const QString &activeStream)
{
    clear();
    for (const StreamInfo &s : demo.streams) {
        View v;
        v.stream = s;
        v.reader = std::make_unique<VideoFrameReader>();
        if (s.video.isEmpty())
            v.error = tr("%1 has no video").arg(s.name);
        else if (auto opened = v.reader->open(dataset.absolutePath(s.video)); !opened)
            v.error = opened.error();
        int frames = s.frames >= 0 ? s.frames : (v.reader->isOpen() ? v.reader->frameCount() : 0);
        m_length = std::max(m_length, s.frameOffset + frames);
        v.widget = new FrameView(this);
        v.widget->setActive(s.name == activeStream && demo.streams.size() > 1);
        v.widget->setAccessibleName(s.view.isEmpty() ? s.name : tr("%1 view").arg(s.view));
        layout()->addWidget(v.widget);
        m_views.push_back(std::move(v));
    }
    m_fps = demo.streams.empty() ? Rational{} : demo.streams.front().fps;
}

void VideoPanel::showFrame(int frame)
{
    for (View &v : m_views) {
        const int local = frame - v.stream.frameOffset;
        const QString name = v.stream.view.isEmpty() ? v.stream.name : v.stream.view;
        const QString caption = tr("%1  frame %2").arg(name).arg(local);
        if (!v.error.isEmpty()) {
            v.widget->setMessage(v.error, name);
        } else if (local < 0 || local >= v.reader->frameCount()) {
            v.widget->setMessage(tr("no frame at this time (the %1 view covers demonstration frames %2-%3)")
                                     .arg(name).arg(v.stream.frameOffset).arg(v.stream.frameOffset + v.reader->frameCount() - 1),
                                 caption);
        } else if (auto image = v.reader->frame(local); !image) {
            v.widget->setMessage(image.error(), caption);
        } else {
            v.widget->setFrame(*image, caption);
        }
    }
}

} // namespace xtas
