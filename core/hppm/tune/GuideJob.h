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
    // Waits at most `t` for the planner to end.
    void waitFor(std::chrono::microseconds t) const {
        if (m_future.valid()) m_future.wait_for(t);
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

// The random planes a segment tries while its guide is planned, ordered against the guide by the guide's work
// (its polls, not time, so that the order depends on the seed only): random plane k (k >= randoms.next, the
// first tried beside the guide) comes before the guide's planes iff the guide has not found its path within
// TuneOptions::guidePollsPerPlane x (k - randoms.next + 1) polls. Tries them ahead while the guide works and
// returns the hit of one that comes before the guide's planes (the guide then cancelled). Else nothing, with
// `guide` = the guide path (empty when none) and, when there is one, every random plane that comes before it
// tried in order. A random plane `horizon` or more after the first waits for the guide's end (a guide that
// finds nothing gets a second chance whose planes come after that many).
Hit raceGuide(const Scenario& seg, GuideJob& job, RandomPlanes& randoms, Run& run, int horizon,
              std::vector<Vec>& guide);

}  // namespace hppm::tune::detail
