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

}  // namespace hppm::tune::detail
