#include "hppm/ui/Animation.h"

#include <algorithm>

namespace hppm::ui {

Animation::Animation(QObject* parent) : QObject(parent) {
    m_timer.setInterval(16);
    connect(&m_timer, &QTimer::timeout, this, &Animation::tick);
}

void Animation::setFrameCount(int count) {
    m_count = std::max(0, count);
    emit frameCountChanged(m_count);
    if (m_count == 0) {
        pause();
        m_frame = 0;
        emit frameChanged(m_frame);
    } else if (m_frame >= m_count) {
        setFrame(m_count - 1);
    } else {
        emit frameChanged(m_frame);
    }
}

void Animation::play() {
    if (m_count < 2 || m_timer.isActive()) return;
    if (m_frame >= m_count - 1) setFrame(0);  // play from an end restarts
    m_accum = 0;
    m_timer.start();
    emit playingChanged(true);
}

void Animation::pause() {
    if (!m_timer.isActive()) return;
    m_timer.stop();
    emit playingChanged(false);
}

void Animation::togglePlay() {
    isPlaying() ? pause() : play();
}

void Animation::stop() {
    pause();
    setFrame(0);
}

void Animation::stepForward() {
    setFrame(m_frame + 1);
}
void Animation::stepBack() {
    setFrame(m_frame - 1);
}

void Animation::setFrame(int f) {
    const int c = std::clamp(f, 0, std::max(0, m_count - 1));
    if (c == m_frame) return;
    m_frame = c;
    emit frameChanged(m_frame);
}

void Animation::setSpeed(double rowsPerTick) {
    m_speed = std::clamp(rowsPerTick, 0.05, 20.0);
}

void Animation::setLoop(bool on) {
    m_loop = on;
}

void Animation::tick() {
    m_accum += m_speed;
    const int step = static_cast<int>(m_accum);
    if (step == 0) return;
    m_accum -= step;
    int next = m_frame + step;
    if (next >= m_count) {
        if (m_loop) {
            next = next % m_count;
        } else {
            setFrame(m_count - 1);
            pause();
            return;
        }
    }
    setFrame(next);
}

}  // namespace hppm::ui
