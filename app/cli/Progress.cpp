#include "Progress.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

namespace hppm::cli {

namespace {
double steadySeconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

Progress::Progress(std::string label, long long total)
    : Progress(std::move(label), total, stderr, isatty(fileno(stderr)) != 0, steadySeconds) {}

Progress::Progress(std::string label, long long total, std::FILE* out, bool terminal, Clock clock)
    : m_label(std::move(label)),
      m_total(std::max(total, 0LL)),
      m_out(out),
      m_terminal(terminal),
      m_clock(std::move(clock)),
      m_start(m_clock()) {}

Progress::~Progress() {
    finish();
}

std::string Progress::duration(double seconds) {
    const auto s = static_cast<long long>(std::llround(std::max(seconds, 0.0)));
    char buf[48];
    if (s >= 3600) {
        std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", s / 3600, s / 60 % 60, s % 60);
    } else {
        std::snprintf(buf, sizeof buf, "%lld:%02lld", s / 60, s % 60);
    }
    return buf;
}

std::string Progress::format(const std::string& label, long long done, long long total, double elapsed,
                             const std::string& note) {
    const double frac = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 0.0;
    const std::string left =
        done > 0 && total > 0
            ? duration(elapsed / static_cast<double>(done) * static_cast<double>(total - done))
            : std::string("?");
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s %lld/%lld (%.0f%%)  %s elapsed, ~%s left%s%s", label.c_str(), done,
                  total, 100.0 * frac, duration(elapsed).c_str(), left.c_str(), note.empty() ? "" : "  ",
                  note.c_str());
    return buf;
}

void Progress::update(long long done, const std::string& note) {
    const double now = m_clock();
    const std::string line = format(m_label, done, m_total, now - m_start, note);
    if (!m_terminal) {
        if (m_logEvery > 0 && done >= m_lastLogged + m_logEvery) {
            m_lastLogged = done - done % m_logEvery;
            std::fprintf(m_out, "%s\n", line.c_str());
            std::fflush(m_out);
        }
        return;
    }
    if (now - m_lastDraw < m_minInterval && done < m_total) return;
    m_lastDraw = now;
    std::fprintf(m_out, "\r\033[K%s", line.c_str());
    std::fflush(m_out);
    m_drawn = true;
}

void Progress::clear() {
    if (!m_drawn) return;
    std::fprintf(m_out, "\r\033[K");
    std::fflush(m_out);
    m_drawn = false;
    m_lastDraw = -1e300;
}

}  // namespace hppm::cli
