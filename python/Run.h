#pragma once
// How a long call of the Python module runs: without the GIL, stoppable by a CancelToken, a time limit or
// Ctrl-C (KeyboardInterrupt), through the core's stop predicate.

#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <thread>

namespace hppm::py {

/// hppm.CancelToken: set from any thread; every call given the token stops at its next check.
struct CancelToken {
    std::atomic<bool> flag{false};
};

/// The stop predicate of one call. Thread-safe: the core may poll it from worker threads (C-space rows,
/// the tuner's raster); only the calling thread looks at Python's signals, and only when it is the main
/// thread (where Python runs signal handlers), at most every 50 ms.
class Stopper {
public:
    Stopper(std::shared_ptr<CancelToken> token, std::optional<double> timeLimit);
    bool operator()() const;
    /// After the call, with the GIL held: raises what a signal handler raised (KeyboardInterrupt).
    void rethrow() const;
    bool fired() const { return m_fired.load(); }

private:
    using Clock = std::chrono::steady_clock;
    std::shared_ptr<CancelToken> m_token;
    std::optional<Clock::time_point> m_deadline;
    std::thread::id m_caller;
    bool m_mainThread = false;
    mutable Clock::time_point m_lastSignalCheck;  // the calling thread's only
    mutable std::atomic<bool> m_fired{false};
    mutable std::atomic<bool> m_interrupted{false};
};

/// True on the thread that runs Python's signal handlers.
bool isMainPythonThread();

}  // namespace hppm::py
