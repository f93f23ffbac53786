#include "vlm/contextwindow.h"

#include <algorithm>

namespace xtas {

ContextWindow contextWindow(const Segment &flagged, int frameCount, int window, int samples)
{
    ContextWindow w;
    const int length = std::min(window, frameCount);
    // Centre on the segment (rounding down), then shift inside the stream.
    const int centre2 = flagged.start + flagged.end; // twice the centre, to stay in integers
    w.start = std::clamp((centre2 - length) / 2, 0, frameCount - length);
    w.end = w.start + length;
    const int n = std::max(1, std::min(samples, length));
    for (int i = 0; i < n; ++i) {
        const int frame = w.start + int((2LL * i + 1) * length / (2LL * n));
        const ContextPart part = frame < flagged.start ? ContextPart::Before
                                 : frame >= flagged.end ? ContextPart::After
                                                        : ContextPart::Flagged;
        w.frames.push_back({frame, part});
    }
    return w;
}

} // namespace xtas
