#pragma once
// Playback of a planned path: the current frame (path row) driven by a timer.

#include <QObject>
#include <QTimer>

namespace hppm::ui {

/// Frame index over the rows of the current path. play() advances by `speed` rows per tick at 60 ticks
/// per second (speed < 1 skips ticks); at the end it stops, or wraps when looping.
class Animation : public QObject {
    Q_OBJECT
public:
    explicit Animation(QObject* parent = nullptr);

    int frame() const { return m_frame; }
    int frameCount() const { return m_count; }
    bool isPlaying() const { return m_timer.isActive(); }
    double speed() const { return m_speed; }
    bool loop() const { return m_loop; }

    /// New path length (rows); keeps the frame when it still exists, else moves to the last frame.
    void setFrameCount(int count);

public slots:
    void play();
    void pause();
    void togglePlay();
    /// Pauses and returns to frame 0.
    void stop();
    void stepForward();
    void stepBack();
    /// Jumps to frame f (clamped to the path).
    void setFrame(int f);
    /// Rows per tick, 0.05 .. 20.
    void setSpeed(double rowsPerTick);
    void setLoop(bool on);

signals:
    void frameChanged(int frame);
    void playingChanged(bool playing);
    void frameCountChanged(int count);

private:
    void tick();

    QTimer m_timer;
    int m_frame = 0;
    int m_count = 0;
    double m_speed = 1.0;
    double m_accum = 0;
    bool m_loop = false;
};

}  // namespace hppm::ui
