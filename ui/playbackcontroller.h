#pragma once
// PlaybackController: plays the demonstration timeline in real time (times the chosen speed):
// a timer asks the PlaybackClock which frame is due and reports it; frames that could not be
// shown in time are skipped, never slowed down. Stops at the end unless locked to a loop range.

#include "annotation/playbackclock.h"

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>

namespace xtas {

class PlaybackController : public QObject {
    Q_OBJECT
public:
    explicit PlaybackController(QObject *parent = nullptr);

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

Q_SIGNALS:
    void frameDue(int frame);
    void playingChanged(bool playing);
    void speedChanged(int quarters);

private:
    void tick();
    int tickInterval() const;

    PlaybackClock m_clock;
    QTimer m_timer;
    QElapsedTimer m_elapsed;
    int m_length = 0;
    int m_current = 0;
};

} // namespace xtas
