#include "media/videoframereader.h"

#include <QFileInfo>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace xtas {

struct VideoFrameReader::Impl {
    cv::VideoCapture capture;
    QString path;
    int frames = 0;
    int next = -1; // the frame a plain read() returns, -1 when unknown
};

VideoFrameReader::VideoFrameReader() : m_impl(std::make_unique<Impl>()) {}
VideoFrameReader::~VideoFrameReader() = default;

Expected<void> VideoFrameReader::open(const QString &path)
{
    m_impl->capture.release();
    m_impl->path = path;
    m_impl->next = -1;
    if (!QFileInfo::exists(path))
        return makeError(QStringLiteral("%1: video not found").arg(path));
    if (!m_impl->capture.open(path.toStdString(), cv::CAP_FFMPEG))
        return makeError(QStringLiteral("%1: the video cannot be opened (unknown format or damaged file)").arg(path));
    m_impl->frames = int(m_impl->capture.get(cv::CAP_PROP_FRAME_COUNT));
    m_impl->next = 0;
    return {};
}

bool VideoFrameReader::isOpen() const { return m_impl->capture.isOpened(); }
QString VideoFrameReader::path() const { return m_impl->path; }
int VideoFrameReader::frameCount() const { return m_impl->frames; }

Expected<QImage> VideoFrameReader::frame(int index)
{
    if (!isOpen())
        return makeError(QStringLiteral("%1: no video open").arg(m_impl->path));
    if (index < 0 || index >= m_impl->frames)
        return makeError(QStringLiteral("%1: frame %2 is outside the video (0-%3)").arg(m_impl->path).arg(index).arg(m_impl->frames - 1));
    // A short jump forward (playback that fell behind) decodes through; anything else seeks.
    if (index > m_impl->next && m_impl->next >= 0 && index - m_impl->next <= 16) {
        while (m_impl->next < index && m_impl->capture.grab())
            ++m_impl->next;
    }
    if (index != m_impl->next)
        m_impl->capture.set(cv::CAP_PROP_POS_FRAMES, index);
    cv::Mat bgr;
    if (!m_impl->capture.read(bgr) || bgr.empty()) {
        m_impl->next = -1;
        return makeError(QStringLiteral("%1: frame %2 cannot be decoded").arg(m_impl->path).arg(index));
    }
    m_impl->next = index + 1;
    QImage image(bgr.cols, bgr.rows, QImage::Format_RGB888);
    cv::Mat rgb(bgr.rows, bgr.cols, CV_8UC3, image.bits(), std::size_t(image.bytesPerLine()));
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    return image;
}

} // namespace xtas
