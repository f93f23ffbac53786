#pragma once
// What a video file holds (frame count, fps, size), read with OpenCV without decoding it all
// unless asked to: the container's frame count can be wrong for some files, decoding is exact.

#include "common/expected.h"

#include <QString>

namespace xtas {

struct VideoInfo {
    int frames = 0;
    double fps = 0.0;
    int width = 0;
    int height = 0;
};

// Errors name the file: missing, or cannot be opened/decoded.
Expected<VideoInfo> probeVideo(const QString &path, bool countByDecoding = false);

} // namespace xtas
