#include "playbackcontroller.h"

namespace xtas {

PlaybackController::PlaybackController(QObject *parent) : QObject(parent)
{
    m_timer.setTimerType(Qt::PreciseTimer);
    connect(&m_timer, &QTimer::timeout, this, &PlaybackController::tick);
    m_elapsed.start();
}

void PlaybackController::setClock(Clock clock)
{
    m_now = std::move(clock);
    m_clock.start(m_current, now());
}

void PlaybackController::setFps(Rational fps)
{
    m_clock.setFps(fps);
    m_clock.start(m_current, now());
}

void PlaybackController::setSpeedQuarters(int quarters)
{
    if (quarters == m_clock.speedQuarters())
        return;
    m_clock.setSpeedQuarters(quarters, m_current, now());
    if (m_timer.isActive())
        m_timer.setInterval(tickInterval());
    Q_EMIT speedChanged(quarters);
}

void PlaybackController::setLoop(int first, int end)
{
    m_clock.setLoop(first, end);
    m_clock.start(m_current, now());
}

void PlaybackController::play(int fromFrame)
{
    m_current = fromFrame;
    if (!m_clock.isLooping() && fromFrame >= m_length - 1)
        m_current = 0; // at the end: play from the start
    m_clock.start(m_current, now());
    m_timer.start(tickInterval());
    Q_EMIT playingChanged(true);
    if (m_current != fromFrame)
        Q_EMIT frameDue(m_current);
}

int PlaybackController::tickInterval() const
{
    // Twice per frame at the current speed, within 5..40 ms.
    const Rational fps = m_clock.fps();
    const double frameMs = fps.num > 0 ? 1000.0 * double(fps.den) / double(fps.num) / m_clock.speed() : 40.0;
    return std::clamp(int(frameMs / 2), 5, 40);
}

void PlaybackController::stop()
{
    if (!m_timer.isActive())
        return;
    m_timer.stop();
    Q_EMIT playingChanged(false);
}

void PlaybackController::tick()
{
    if (!m_timer.isActive())
        return;
    const qint64 frame = m_clock.frameAt(now());
    if (!m_clock.isLooping() && frame >= m_length) {
        m_current = std::max(0, m_length - 1);
        Q_EMIT frameDue(m_current);
        stop();
        return;
    }
    if (frame != m_current) {
        m_current = int(frame);
        Q_EMIT frameDue(m_current);
    }
}

} // namespace xtas
