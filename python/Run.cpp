#include "Run.h"

#include <pythread.h>

namespace hppm::py {

namespace {
unsigned long mainThreadIdent() {
    static const unsigned long ident = [] {
        namespace pyb = pybind11;
        return pyb::module_::import("threading").attr("main_thread")().attr("ident").cast<unsigned long>();
    }();
    return ident;
}
}  // namespace

bool isMainPythonThread() {
    return PyThread_get_thread_ident() == mainThreadIdent();
}

Stopper::Stopper(std::shared_ptr<CancelToken> token, std::optional<double> timeLimit)
    : m_token(std::move(token)),
      m_caller(std::this_thread::get_id()),
      m_mainThread(isMainPythonThread()),
      m_lastSignalCheck(Clock::now()) {
    if (timeLimit) {
        m_deadline = Clock::now() +
                     std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(*timeLimit));
    }
}

bool Stopper::operator()() const {
    if (m_fired.load(std::memory_order_relaxed)) return true;
    bool stop = m_token && m_token->flag.load(std::memory_order_relaxed);
    if (!stop && (m_deadline || m_mainThread)) {
        const auto now = Clock::now();
        if (m_deadline && now >= *m_deadline) stop = true;
        if (!stop && m_mainThread && std::this_thread::get_id() == m_caller &&
            now - m_lastSignalCheck >= std::chrono::milliseconds(50)) {
            m_lastSignalCheck = now;
            pybind11::gil_scoped_acquire gil;
            if (PyErr_CheckSignals() != 0) {  // a handler raised (KeyboardInterrupt): keep it for rethrow()
                m_interrupted = true;
                stop = true;
            }
        }
    }
    if (stop) m_fired = true;
    return stop;
}

void Stopper::rethrow() const {
    if (m_interrupted.load() && PyErr_Occurred()) throw pybind11::error_already_set();
}

}  // namespace hppm::py
