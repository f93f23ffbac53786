#include "media/clipsampler.h"

#include <QFileInfo>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cmath>

namespace xtas {

std::vector<int> clipFrameIndices(int centre, int frames, const ClipSampling &sampling)
{
    std::vector<int> indices(static_cast<std::size_t>(std::max(0, sampling.clipLength)));
    for (int i = 0; i < sampling.clipLength; ++i)
        indices[std::size_t(i)] = std::clamp(centre + sampling.firstOffset() + i * sampling.stride, 0, std::max(0, frames - 1));
    return indices;
}

std::vector<int> computedCentres(int frames, int every)
{
    std::vector<int> centres;
    const int k = std::max(1, every);
    for (int t = 0; t < frames; t += k)
        centres.push_back(t);
    if (frames > 0 && centres.back() != frames - 1)
        centres.push_back(frames - 1);
    return centres;
}

int defaultShortSide(int crop)
{
    return crop >= 256 ? crop : int((std::int64_t(crop) * 256) / 224);
}

ResizeCrop resizeCropGeometry(int width, int height, const FramePreprocess &p)
{
    ResizeCrop g;
    // pytorchvideo's short_side_scale: the long side is int(floor(long / short * size)).
    if (width < height) {
        g.width = p.shortSide;
        g.height = int(std::floor(double(height) / double(width) * p.shortSide));
    } else {
        g.height = p.shortSide;
        g.width = int(std::floor(double(width) / double(height) * p.shortSide));
    }
    // torchvision's centre crop: int(round((size - crop) / 2)), Python's round is half to even.
    g.x = int(std::nearbyint((g.width - p.crop) / 2.0));
    g.y = int(std::nearbyint((g.height - p.crop) / 2.0));
    return g;
}

void preprocessBgrFrame(const std::uint8_t *bgr, int width, int height, std::size_t step, const FramePreprocess &p, float *out)
{
    const cv::Mat frame(height, width, CV_8UC3, const_cast<std::uint8_t *>(bgr), step);
    const ResizeCrop g = resizeCropGeometry(width, height, p);
    cv::Mat f, resized;
    frame.convertTo(f, CV_32FC3);
    if (g.width == width && g.height == height)
        resized = f;
    else
        cv::resize(f, resized, cv::Size(g.width, g.height), 0, 0, cv::INTER_LINEAR);
    const std::size_t plane = std::size_t(p.crop) * std::size_t(p.crop);
    float scale[3], shift[3];
    for (int c = 0; c < 3; ++c) {
        scale[c] = 1.0f / (255.0f * p.stddev[std::size_t(c)]);
        shift[c] = -p.mean[std::size_t(c)] / p.stddev[std::size_t(c)];
    }
    for (int y = 0; y < p.crop; ++y) {
        // Crops larger than the resized frame (only possible with a short side below the crop,
        // which the callers refuse) would read outside: clamp instead of reading garbage.
        const int sy = std::clamp(g.y + y, 0, resized.rows - 1);
        const float *row = resized.ptr<float>(sy);
        for (int x = 0; x < p.crop; ++x) {
            const int sx = std::clamp(g.x + x, 0, resized.cols - 1);
            const float *px = row + 3 * sx;
            const std::size_t at = std::size_t(y) * std::size_t(p.crop) + std::size_t(x);
            // BGR in, RGB planes out.
            for (int c = 0; c < 3; ++c)
                out[std::size_t(c) * plane + at] = px[2 - c] * scale[c] + shift[c];
        }
    }
}

ClipAssembler::ClipAssembler(const ClipSampling &sampling, std::size_t floatsPerFrame)
    : m_sampling(sampling), m_floats(floatsPerFrame)
{
    m_sampling.clipLength = std::max(1, m_sampling.clipLength);
    m_sampling.stride = std::max(1, m_sampling.stride);
    m_sampling.every = std::max(1, m_sampling.every);
    m_ring.resize(static_cast<std::size_t>(m_sampling.span()));
    m_clip.resize(static_cast<std::size_t>(m_sampling.clipLength));
}

float *ClipAssembler::nextFrame()
{
    std::vector<float> &slot = m_ring[std::size_t(m_frames) % m_ring.size()];
    slot.resize(m_floats);
    return slot.data();
}

void ClipAssembler::emit(int centre, const Sink &sink)
{
    // Every index is within the last span() frames: a clip is emitted as soon as its last frame
    // arrives (or at the end), and it reaches back at most span() - 1 frames.
    for (int i = 0; i < m_sampling.clipLength; ++i) {
        const int frame = std::clamp(centre + m_sampling.firstOffset() + i * m_sampling.stride, 0, m_frames - 1);
        m_clip[std::size_t(i)] = m_ring[std::size_t(frame) % m_ring.size()].data();
    }
    m_lastEmitted = centre;
    sink(centre, m_clip);
}

void ClipAssembler::commit(const Sink &sink)
{
    ++m_frames;
    while (m_nextCentre + m_sampling.lastOffset() <= m_frames - 1) {
        emit(m_nextCentre, sink);
        m_nextCentre += m_sampling.every;
    }
}

void ClipAssembler::finish(const Sink &sink)
{
    while (m_nextCentre <= m_frames - 1) {
        emit(m_nextCentre, sink);
        m_nextCentre += m_sampling.every;
    }
    if (m_frames > 0 && m_lastEmitted < m_frames - 1)
        emit(m_frames - 1, sink);
}

struct SequentialVideoDecoder::Impl {
    cv::VideoCapture capture;
    cv::Mat frame;
    int hint = 0;
    int width = 0;
    int height = 0;
    int decoded = 0;
};

SequentialVideoDecoder::SequentialVideoDecoder() : m_impl(std::make_unique<Impl>()) {}
SequentialVideoDecoder::~SequentialVideoDecoder() = default;

Expected<void> SequentialVideoDecoder::open(const QString &path)
{
    m_impl->capture.release();
    m_impl->decoded = 0;
    if (!QFileInfo::exists(path))
        return makeError(QStringLiteral("%1: video not found").arg(path));
    if (!m_impl->capture.open(path.toStdString(), cv::CAP_FFMPEG))
        return makeError(QStringLiteral("%1: the video cannot be opened (unknown format or damaged file)").arg(path));
    m_impl->hint = std::max(0, int(m_impl->capture.get(cv::CAP_PROP_FRAME_COUNT)));
    m_impl->width = int(m_impl->capture.get(cv::CAP_PROP_FRAME_WIDTH));
    m_impl->height = int(m_impl->capture.get(cv::CAP_PROP_FRAME_HEIGHT));
    return {};
}

int SequentialVideoDecoder::frameCountHint() const { return m_impl->hint; }
int SequentialVideoDecoder::width() const { return m_impl->width; }
int SequentialVideoDecoder::height() const { return m_impl->height; }
int SequentialVideoDecoder::framesDecoded() const { return m_impl->decoded; }

bool SequentialVideoDecoder::next(const FramePreprocess &preprocess, float *out)
{
    if (!m_impl->capture.isOpened() || !m_impl->capture.read(m_impl->frame) || m_impl->frame.empty())
        return false;
    if (m_impl->frame.type() != CV_8UC3) {
        cv::Mat bgr;
        if (m_impl->frame.channels() == 1)
            cv::cvtColor(m_impl->frame, bgr, cv::COLOR_GRAY2BGR);
        else if (m_impl->frame.channels() == 4)
            cv::cvtColor(m_impl->frame, bgr, cv::COLOR_BGRA2BGR);
        else
            m_impl->frame.convertTo(bgr, CV_8UC3);
        m_impl->frame = bgr;
    }
    preprocessBgrFrame(m_impl->frame.data, m_impl->frame.cols, m_impl->frame.rows, m_impl->frame.step, preprocess, out);
    ++m_impl->decoded;
    return true;
}

} // namespace xtas
