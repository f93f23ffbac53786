#pragma once
// PlaybackClock: which frame is showing while playing, from the wall-clock time since play
// started, the rational fps and the speed, in integer arithmetic (no float seconds, so frame
// numbers never drift). Optionally locked to a frame range that it loops over.

#include "data/dataset.h"

#include <QtGlobal>

namespace xtas {

class PlaybackClock {
public:
    // The speeds offered, in quarters of real time: 0.25x .. 4x.
    static constexpr int kSpeedQuarters[] = {1, 2, 4, 8, 16};

    void setFps(Rational fps) { m_fps = fps; }
    Rational fps() const { return m_fps; }
    // Speed in quarters (4 = real time). Takes effect from `frame` at `nowMs`.
    void setSpeedQuarters(int quarters, qint64 frame, qint64 nowMs);
    int speedQuarters() const { return m_quarters; }
    double speed() const { return m_quarters / 4.0; }
    // Frames [first, end) to loop over; end <= first clears the lock.
    void setLoop(qint64 first, qint64 end) { m_loopFirst = first; m_loopEnd = end; }
    bool isLooping() const { return m_loopEnd > m_loopFirst; }

    void start(qint64 frame, qint64 nowMs);
    qint64 frameAt(qint64 nowMs) const;

    // The next faster/slower offered speed (clamped at the ends).
    static int fasterQuarters(int quarters);
    static int slowerQuarters(int quarters);

private:
    Rational m_fps;
    int m_quarters = 4;
    qint64 m_startFrame = 0;
    qint64 m_startMs = 0;
    qint64 m_loopFirst = 0;
    qint64 m_loopEnd = 0;
};

// "mm:ss.mmm" (or "h:mm:ss.mmm") of frame `frame` at `fps`, exact to the millisecond (floor).
QString formatFrameTime(qint64 frame, Rational fps);

} // namespace xtas
