#include "media/videoprobe.h"

#include <QFileInfo>

#include <opencv2/videoio.hpp>

namespace xtas {

Expected<VideoInfo> probeVideo(const QString &path, bool countByDecoding)
{
    if (!QFileInfo::exists(path))
        return makeError(QStringLiteral("%1: video not found").arg(path));
    cv::VideoCapture capture(path.toStdString(), cv::CAP_FFMPEG);
    if (!capture.isOpened())
        return makeError(QStringLiteral("%1: the video cannot be opened (unknown format or damaged file)").arg(path));
    VideoInfo info;
    info.fps = capture.get(cv::CAP_PROP_FPS);
    info.width = int(capture.get(cv::CAP_PROP_FRAME_WIDTH));
    info.height = int(capture.get(cv::CAP_PROP_FRAME_HEIGHT));
    info.frames = int(capture.get(cv::CAP_PROP_FRAME_COUNT));
    if (countByDecoding) {
        int n = 0;
        while (capture.grab())
            ++n;
        info.frames = n;
    }
    if (info.frames <= 0) {
        cv::Mat frame;
        if (!capture.read(frame) || frame.empty())
            return makeError(QStringLiteral("%1: the video holds no decodable frame").arg(path));
    }
    return info;
}

} // namespace xtas
