#pragma once
// PlaybackController: plays the demonstration timeline in real time (times the chosen speed):
// a timer asks the PlaybackClock which frame is due and reports it; frames that could not be
// shown in time are skipped, never slowed down. Stops at the end unless locked to a loop range.
// The milliseconds come from a QElapsedTimer unless a test injects its own clock and steps it,
// calling tick() itself instead of waiting for the timer.

#include "annotation/playbackclock.h"

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>

#include <functional>

namespace xtas {

class PlaybackController : public QObject {
    Q_OBJECT
public:
    // Milliseconds from any fixed origin, never decreasing.
    using Clock = std::function<qint64()>;

    explicit PlaybackController(QObject *parent = nullptr);

    // Where the time comes from; an empty clock restores the QElapsedTimer. Playback goes on
    // from the frame shown now.
    void setClock(Clock clock);

    void setFps(Rational fps);
    void setLength(int frames) { m_length = frames; }
    bool isPlaying() const { return m_timer.isActive(); }
    int speedQuarters() const { return m_clock.speedQuarters(); }
    void setSpeedQuarters(int quarters);
    // Loop over [first, end) while playing; end <= first: play to the end.
    void setLoop(int first, int end);
    bool isLooping() const { return m_clock.isLooping(); }

    void play(int fromFrame);
    void stop();

    // What the timer does while playing (twice per frame): reports the frame due at the clock's
    // time if it changed, and stops at the end. Does nothing while stopped.
    void tick();

Q_SIGNALS:
    void frameDue(int frame);
    void playingChanged(bool playing);
    void speedChanged(int quarters);

private:
    int tickInterval() const;
    qint64 now() const { return m_now ? m_now() : m_elapsed.elapsed(); }

    PlaybackClock m_clock;
    QTimer m_timer;
    QElapsedTimer m_elapsed;
    Clock m_now;
    int m_length = 0;
    int m_current = 0;
};

} // namespace xtas
