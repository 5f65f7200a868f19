#include "hppm/ui/Animation.h"

#include <algorithm>
#include <cmath>

namespace hppm::ui {

namespace {
constexpr double kTicksPerSecond = 60;
}

Animation::Animation(QObject* parent) : QObject(parent) {
    m_timer.setInterval(16);
    m_elapsed.start();
    m_clock = [this] { return static_cast<double>(m_elapsed.nsecsElapsed()) * 1e-9; };
    connect(&m_timer, &QTimer::timeout, this, &Animation::tick);
}

void Animation::setFrameCount(int count) {
    m_count = std::max(0, count);
    if (!m_times.empty() && static_cast<int>(m_times.size()) != m_count) setRowTimes({});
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

void Animation::setRowTimes(std::vector<double> seconds) {
    const bool usable =
        static_cast<int>(seconds.size()) == m_count && m_count >= 2 &&
        std::is_sorted(seconds.begin(), seconds.end()) && seconds.back() > seconds.front() &&
        std::all_of(seconds.begin(), seconds.end(), [](double t) { return std::isfinite(t); });
    if (!usable) seconds.clear();
    if (seconds == m_times) return;
    m_times = std::move(seconds);
    if (isPlaying()) anchor(timeAt(m_frame));
    m_accum = 0;
    emit rowTimesChanged();
}

double Animation::timeAt(int f) const {
    if (m_times.empty()) return 0;
    return m_times[static_cast<size_t>(std::clamp(f, 0, m_count - 1))];
}

double Animation::playSeconds() const {
    if (isRealTime()) return (m_times.back() - m_times.front()) / m_speed;
    return m_count < 2 ? 0.0 : (m_count - 1) / m_speed / kTicksPerSecond;
}

void Animation::setClock(std::function<double()> now) {
    m_clock = std::move(now);
    if (isPlaying()) anchor(timeAt(m_frame));
}

void Animation::play() {
    if (m_count < 2 || m_timer.isActive()) return;
    if (m_frame >= m_count - 1) setFrame(0);  // play from an end restarts
    m_accum = 0;
    anchor(timeAt(m_frame));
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
    if (isPlaying()) anchor(timeAt(c));  // a jump while playing: go on from there
    showFrame(c);
}

void Animation::showFrame(int f) {
    if (f == m_frame) return;
    m_frame = f;
    emit frameChanged(m_frame);
}

void Animation::setSpeed(double speed) {
    // In real time, the robot time reached so far stays; only the rate changes.
    const double t = m_anchorTime + (m_clock() - m_anchorClock) * m_speed;
    m_speed = std::clamp(speed, 0.05, 20.0);
    if (isPlaying() && isRealTime()) anchor(t);
}

void Animation::setLoop(bool on) {
    m_loop = on;
}

void Animation::anchor(double t) {
    m_anchorTime = t;
    m_anchorClock = m_clock();
}

void Animation::tick() {
    if (m_count < 2 || !isPlaying()) return;
    isRealTime() ? tickRealTime() : tickRows();
}

void Animation::tickRows() {
    m_accum += m_speed;
    const int step = static_cast<int>(m_accum);
    if (step == 0) return;
    m_accum -= step;
    int next = m_frame + step;
    if (!m_loop && next >= m_count - 1) {
        showFrame(m_count - 1);  // the last frame shows: playback ends here
        pause();
        return;
    }
    showFrame(next % m_count);
}

void Animation::tickRealTime() {
    double t = m_anchorTime + (m_clock() - m_anchorClock) * m_speed;
    const double first = m_times.front(), last = m_times.back();
    if (t >= last) {
        if (!m_loop) {
            showFrame(m_count - 1);
            pause();
            return;
        }
        t = first + std::fmod(t - first, last - first);
        anchor(t);
    }
    // The last row whose time has come.
    const auto it = std::upper_bound(m_times.begin(), m_times.end(), t);
    showFrame(std::max(0, static_cast<int>(it - m_times.begin()) - 1));
}

}  // namespace hppm::ui
