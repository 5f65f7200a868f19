#pragma once
// One progress line for the long commands (bench, soak, tune-suite, cspace --bench): on a terminal, a line on
// stderr rewritten in place with done/total, the elapsed time and an estimate of the rest; on anything else
// (a pipe, a CI log) nothing, unless the command asks for a plain line every N items.

#include <cstdio>
#include <functional>
#include <string>

namespace hppm::cli {

class Progress {
public:
    using Clock = std::function<double()>;  // seconds since any fixed point

    /// Reports on stderr; a terminal iff isatty(stderr). The clock is the steady clock.
    Progress(std::string label, long long total);
    /// Everything explicit (for tests): where to write, whether that is a terminal, and the clock.
    Progress(std::string label, long long total, std::FILE* out, bool terminal, Clock clock);
    ~Progress();  // finish()
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    /// When not a terminal: write one plain line every `n` items (0 = never, the default).
    void setLogEvery(long long n) { m_logEvery = n; }
    /// On a terminal, redraw at most this often (seconds; default 0.2). The last item always redraws.
    void setMinInterval(double s) { m_minInterval = s; }

    /// `done` items of `total` are finished; `note` says what runs now ("case2 / hppm-fast").
    void update(long long done, const std::string& note = {});
    /// Clears the line on a terminal, before the command prints a result line; the next update redraws it.
    void clear();
    /// The run is over: clears the line. Idempotent.
    void finish() { clear(); }

    bool terminal() const { return m_terminal; }

    /// "soak 120/1000 (12%)  0:42 elapsed, ~5:08 left  note" ("~?" before the first item is done).
    static std::string format(const std::string& label, long long done, long long total, double elapsed,
                              const std::string& note);
    /// 42 s -> "0:42", 3725 s -> "1:02:05".
    static std::string duration(double seconds);

private:
    std::string m_label;
    long long m_total;
    std::FILE* m_out;
    bool m_terminal;
    Clock m_clock;
    double m_start;
    double m_lastDraw = -1e300;
    double m_minInterval = 0.2;
    long long m_logEvery = 0;
    long long m_lastLogged = 0;
    bool m_drawn = false;
};

}  // namespace hppm::cli
