#pragma once
// Playback of a planned path: the current frame (path row) driven by a timer, in rows per tick or, when the
// robot's time of every row is known, in that time (1x = real time).

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>
#include <functional>
#include <vector>

namespace hppm::ui {

/// Frame index over the rows of the current path. Two modes:
/// - rows: play() advances by `speed` rows per tick at 60 ticks per second (speed < 1 skips ticks);
/// - real time (setRowTimes): play() runs through the rows' robot time, `speed` times faster than the
///   clock, so at 1x the path takes as long as the robot would take to move it.
/// At the end it stops, or wraps when looping.
class Animation : public QObject {
    Q_OBJECT
public:
    explicit Animation(QObject* parent = nullptr);

    int frame() const { return m_frame; }
    int frameCount() const { return m_count; }
    bool isPlaying() const { return m_timer.isActive(); }
    double speed() const { return m_speed; }
    bool loop() const { return m_loop; }

    /// New path length (rows); keeps the frame when it still exists, else moves to the last frame. Row
    /// times of another length are dropped (back to rows mode).
    void setFrameCount(int count);
    /// The robot's time at each row, seconds (non-decreasing, one per frame, last > first): real-time mode.
    /// Empty, or not one per frame: rows mode.
    void setRowTimes(std::vector<double> seconds);
    const std::vector<double>& rowTimes() const { return m_times; }
    /// True when play() runs in the robot's time.
    bool isRealTime() const { return !m_times.empty(); }
    /// Robot time of frame f (real-time mode), else 0.
    double timeAt(int f) const;
    /// How long playing from the first frame to the last takes at the current speed, seconds of the clock
    /// (rows mode: at 60 ticks per second).
    double playSeconds() const;
    /// The clock play() measures, seconds (monotonic). Default: a QElapsedTimer. Tests give their own.
    void setClock(std::function<double()> now);

public slots:
    void play();
    void pause();
    void togglePlay();
    /// Pauses and returns to frame 0.
    void stop();
    void stepForward();
    void stepBack();
    /// Jumps to frame f (clamped to the path); while playing in real time, playback continues from there.
    void setFrame(int f);
    /// Rows per tick (rows mode) or times real time (real-time mode), 0.05 .. 20.
    void setSpeed(double speed);
    void setLoop(bool on);
    /// One step of the timer (it calls this every 16 ms while playing).
    void tick();

signals:
    void frameChanged(int frame);
    void playingChanged(bool playing);
    void frameCountChanged(int count);
    /// setRowTimes changed the mode or the times.
    void rowTimesChanged();

private:
    void tickRows();
    void tickRealTime();
    /// Real-time mode: playback continues from robot time `t` as of now.
    void anchor(double t);
    void showFrame(int f);

    QTimer m_timer;
    QElapsedTimer m_elapsed;
    std::function<double()> m_clock;
    std::vector<double> m_times;
    int m_frame = 0;
    int m_count = 0;
    double m_speed = 1.0;
    double m_accum = 0;
    double m_anchorTime = 0;   // robot time at m_anchorClock
    double m_anchorClock = 0;  // clock seconds
    bool m_loop = false;
};

}  // namespace hppm::ui
