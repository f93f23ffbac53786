#include "annotation/playbackclock.h"

#include <QString>

namespace xtas {

void PlaybackClock::setSpeedQuarters(int quarters, qint64 frame, qint64 nowMs)
{
    m_quarters = std::max(1, quarters);
    start(frame, nowMs);
}

void PlaybackClock::start(qint64 frame, qint64 nowMs)
{
    m_startFrame = frame;
    m_startMs = nowMs;
}

qint64 PlaybackClock::frameAt(qint64 nowMs) const
{
    const qint64 elapsed = std::max<qint64>(0, nowMs - m_startMs);
    // frames = elapsed[ms] * speed * fps / 1000 with speed = q/4 and fps = num/den.
    const qint64 advanced = m_fps.num > 0 && m_fps.den > 0 ? (elapsed * m_quarters * m_fps.num) / (4000 * m_fps.den) : 0;
    qint64 frame = m_startFrame + advanced;
    if (isLooping()) {
        const qint64 length = m_loopEnd - m_loopFirst;
        if (frame < m_loopFirst || frame >= m_loopEnd) {
            const qint64 from = std::clamp(m_startFrame, m_loopFirst, m_loopEnd - 1);
            frame = m_loopFirst + (from - m_loopFirst + advanced) % length;
        }
    }
    return frame;
}

int PlaybackClock::fasterQuarters(int quarters)
{
    for (int q : kSpeedQuarters)
        if (q > quarters)
            return q;
    return kSpeedQuarters[std::size(kSpeedQuarters) - 1];
}

int PlaybackClock::slowerQuarters(int quarters)
{
    int best = kSpeedQuarters[0];
    for (int q : kSpeedQuarters)
        if (q < quarters)
            best = q;
    return best;
}

QString formatFrameTime(qint64 frame, Rational fps)
{
    if (fps.num <= 0 || fps.den <= 0)
        return QStringLiteral("--:--.---");
    // Before a view's first frame (a later camera's negative frames): the time before it, signed.
    if (frame < 0)
        return QLatin1Char('-') + formatFrameTime(-frame, fps);
    const qint64 ms = (frame * fps.den * 1000) / fps.num;
    const qint64 h = ms / 3600000, m = (ms / 60000) % 60, s = (ms / 1000) % 60, milli = ms % 1000;
    const QString tail = QStringLiteral("%1:%2.%3").arg(m, 2, 10, QLatin1Char('0')).arg(s, 2, 10, QLatin1Char('0')).arg(milli, 3, 10, QLatin1Char('0'));
    return h > 0 ? QStringLiteral("%1:%2").arg(h).arg(tail) : tail;
}

} // namespace xtas
