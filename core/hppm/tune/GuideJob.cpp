#include "hppm/tune/GuideJob.h"

#include <algorithm>
#include <chrono>
#include <string>

namespace hppm::tune::detail {

GuideJob::GuideJob(const Scenario& seg, std::uint64_t seed, Run& run, double seconds)
    : m_seg(seg), m_run(run) {
    if (!run.o.useGuide) return;
    GuideOptions go;
    const double left = std::min(run.o.budgetSeconds, run.deadline) - run.elapsed();
    const double want = seconds > 0              ? seconds
                        : run.o.guideSeconds > 0 ? run.o.guideSeconds
                                                 : std::min(1.0, run.o.budgetSeconds / 8);
    go.seconds = std::max(0.01, std::min(want, 0.9 * left));
    go.seed = static_cast<std::uint32_t>(seed % 0x7fffffffu) + 1u;
    go.stop = [this] {
        ++m_polls;
        return m_stop.load();
    };
    go.planner = run.o.guidePlanner;
    m_planner = go.planner;
    m_future = std::async(std::launch::async, [go, this] { return guidePath(m_seg, go); });
}

GuideJob::~GuideJob() {
    m_stop = true;
    if (m_future.valid()) m_future.wait();
}

std::vector<Vec> GuideJob::get() {
    if (!m_future.valid()) return {};
    m_run.report("waiting for the guide path");
    Guide g;
    {
        StageTimer wait(m_run.res.stages.guideWait);
        while (m_future.wait_for(std::chrono::milliseconds(10)) != std::future_status::ready) {
            if (m_run.expired()) m_stop = true;
        }
        g = m_future.get();
    }
    m_run.res.guideSeconds += g.seconds;
    m_run.res.stages.guide += g.seconds;
    if (!g.found) {
        m_run.log("no guide path: " + g.reason + " (" + std::to_string(polls()) + " polls)");
        return {};
    }
    m_run.res.guideFound = true;
    if (!m_run.res.guide.empty()) m_run.res.guide.pop_back();  // the shared waypoint
    m_run.res.guide.insert(m_run.res.guide.end(), g.vertices.begin(), g.vertices.end());
    m_run.res.counts.guide = std::make_shared<const std::vector<Vec>>(m_run.res.guide);
    m_run.log("guide path (" + m_planner + "): " + std::to_string(g.vertices.size()) + " vertices in " +
              fmt(g.seconds) + " s, " + std::to_string(polls()) + " polls");
    m_run.report("guide path found");
    return g.vertices;
}

Hit raceGuide(const Scenario& seg, GuideJob& job, RandomPlanes& randoms, Run& run, int horizon,
              std::vector<Vec>& guide) {
    const int first = randoms.next;
    const long long per = std::max(1, run.o.guidePollsPerPlane);
    auto share = [&](int k) { return per * (k - first + 1); };  // the guide's polls before random plane k
    int hitAt = randoms.keptHit();
    while (!run.pieceExpired() && job.running()) {
        if (hitAt >= 0 && hitAt - first < horizon && job.polls() > share(hitAt)) break;  // it comes first
        if (hitAt >= 0) {
            StageTimer wait(run.res.stages.guideWait);
            job.waitFor(std::chrono::microseconds(500));
        } else if (randoms.tryAhead(seg, run)) {
            hitAt = randoms.keptHit();
        }
    }
    if (hitAt >= 0 && hitAt - first < horizon && job.running() && !run.pieceExpired()) {
        job.cancel();
        run.log("random plane " + std::to_string(hitAt) + " comes before the guide's planes (the guide had " +
                std::to_string(job.polls()) + " polls, more than its share " + std::to_string(share(hitAt)) +
                ")");
        while (randoms.next <= hitAt) {
            if (auto hit = randoms.tryNext(seg, run)) return hit;
        }
        return std::nullopt;  // (not reached: plane hitAt verifies)
    }
    guide = job.get();
    if (guide.empty()) return std::nullopt;
    const long long used = job.polls();
    // The random planes whose share of the guide's work had passed when it found its path come first.
    while (!run.pieceExpired() && share(randoms.next) < used) {
        if (auto hit = randoms.tryNext(seg, run)) return hit;
    }
    return std::nullopt;
}

}  // namespace hppm::tune::detail
