#pragma once
// VideoFrameReader: frame-exact stills from a video file through OpenCV (which seeks exactly with
// CAP_PROP_POS_FRAMES on the mp4 files here), as QImages. Sequential reads skip the seek.
// Not thread-safe: one reader per thread.

#include "common/expected.h"

#include <QImage>
#include <QString>

#include <memory>

namespace xtas {

class VideoFrameReader {
public:
    VideoFrameReader();
    ~VideoFrameReader();
    VideoFrameReader(const VideoFrameReader &) = delete;
    VideoFrameReader &operator=(const VideoFrameReader &) = delete;

    // Errors name the file (missing, or not a video OpenCV can decode).
    Expected<void> open(const QString &path);
    bool isOpen() const;
    QString path() const;
    int frameCount() const;

    // Frame `index` (0-based) as an RGB888 image; errors name the file and the frame.
    Expected<QImage> frame(int index);

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

} // namespace xtas
