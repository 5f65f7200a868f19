#pragma once
// Internal to hppm::tune: the threads a tuning run tracks its candidates on (PlaneFit.cpp's lanes). They are
// made once per run, when its first candidate is started, and reused for every later candidate of every
// plane; a thread of its own per candidate (std::async) paid for a new stack and a cold malloc arena each
// time (docs/autotune.md, "Speed").
//
// Jobs start in the order they were posted, at most threads() at once. A job's result (or exception) comes
// back through its future, so which thread ran it never shows: the lanes take outcomes in candidate order.

#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace hppm::tune::detail {

class LanePool {
public:
    explicit LanePool(int threads);
    /// Runs what is still queued (a stopped candidate returns at once), then joins the threads.
    ~LanePool();
    LanePool(const LanePool&) = delete;
    LanePool& operator=(const LanePool&) = delete;

    int threads() const { return static_cast<int>(m_threads.size()); }

    /// Queues f; its result (or the exception it threw) arrives through the future.
    template <class F>
    std::future<std::invoke_result_t<F>> submit(F&& f) {
        using R = std::invoke_result_t<F>;
        auto task = std::make_shared<std::packaged_task<R()>>(std::forward<F>(f));
        std::future<R> done = task->get_future();
        post([task] { (*task)(); });
        return done;
    }

private:
    void post(std::function<void()> job);
    void work();

    std::mutex m_mutex;
    std::condition_variable m_wake;
    std::deque<std::function<void()>> m_jobs;
    bool m_quit = false;
    std::vector<std::thread> m_threads;
};

}  // namespace hppm::tune::detail
