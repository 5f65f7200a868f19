#include "hppm/tune/LanePool.h"

#include <algorithm>

namespace hppm::tune::detail {

LanePool::LanePool(int threads) {
    const int n = std::max(1, threads);
    m_threads.reserve(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) m_threads.emplace_back([this] { work(); });
}

LanePool::~LanePool() {
    {
        const std::lock_guard<std::mutex> lock(m_mutex);
        m_quit = true;
    }
    m_wake.notify_all();
    for (auto& t : m_threads) t.join();
}

void LanePool::post(std::function<void()> job) {
    {
        const std::lock_guard<std::mutex> lock(m_mutex);
        m_jobs.push_back(std::move(job));
    }
    m_wake.notify_one();
}

void LanePool::work() {
    for (;;) {
        std::function<void()> job;
        {
            std::unique_lock<std::mutex> lock(m_mutex);
            m_wake.wait(lock, [this] { return m_quit || !m_jobs.empty(); });
            if (m_jobs.empty()) return;  // quitting, and nothing left to run
            job = std::move(m_jobs.front());
            m_jobs.pop_front();
        }
        job();
    }
}

}  // namespace hppm::tune::detail
