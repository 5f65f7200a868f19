#pragma once
// Internal to hppm::tune: the guide path of one segment, planned on a second thread while the tuner screens
// its first planes (docs/autotune.md, step 2).

#include <atomic>
#include <chrono>
#include <future>
#include <string>
#include <vector>

#include "hppm/tune/Guide.h"
#include "hppm/tune/Pipeline.h"

namespace hppm::tune::detail {

// The guide path of one segment (OMPL RRTConnect, seeded), planned on a second thread while the caller
// searches: the constructor launches it, get() waits for it (ending it early when the run is cancelled or out
// of time) and records it in the run. The planner thread reads only its own copy of the segment and a flag.
class GuideJob {
public:
    // seconds > 0: the planner's time limit (else TuneOptions::guideSeconds, or min(1 s, budget / 8)).
    GuideJob(const Scenario& seg, std::uint64_t seed, Run& run, double seconds = 0);
    ~GuideJob();
    GuideJob(const GuideJob&) = delete;
    GuideJob& operator=(const GuideJob&) = delete;
    void cancel() { m_stop = true; }
    // The planner is still at work (false once it is done, or when no guide was asked for).
    bool running() const {
        return m_future.valid() && m_future.wait_for(std::chrono::seconds(0)) != std::future_status::ready;
    }
    std::vector<Vec> get();
    // How often the planner has polled its stop flag so far (OMPL's RRTConnect: once per iteration): a
    // clock of its work that does not depend on the machine's load.
    long long polls() const { return m_polls.load(); }

private:
    const Scenario m_seg;
    Run& m_run;
    std::string m_planner;
    std::atomic<bool> m_stop{false};
    std::atomic<long long> m_polls{0};
    std::future<Guide> m_future;
};

}  // namespace hppm::tune::detail
