// OMPL baselines on the chain space of OmplChain.h: the seam's validity and exact motion checks.
#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/config.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

#include "hppm/geometry/Validity.h"
#include "hppm/sampling/OmplChain.h"
#include "hppm/sampling/Sampling.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace hppm::sampling {

namespace {

// The first (at most two) link angles as KPIECE1's projection. OMPL's own default for spaces of one or two
// dimensions (the identity projection) trips an Eigen size assertion in Debian's OMPL 1.5, which keeps
// Eigen's assertions on (ompl/ompl#915); above two dimensions its random linear projection is used.
class LeadingAnglesProjection : public ob::ProjectionEvaluator {
public:
    explicit LeadingAnglesProjection(const ob::StateSpacePtr& space)
        : ob::ProjectionEvaluator(space), m_dim(std::min(2u, space->getDimension())) {}
    unsigned int getDimension() const override { return m_dim; }
    void project(const ob::State* state, Eigen::Ref<Eigen::VectorXd> out) const override {
        const auto* st = state->as<ob::RealVectorStateSpace::StateType>();
        for (unsigned i = 0; i < m_dim; ++i) out[static_cast<Eigen::Index>(i)] = st->values[i];
    }

private:
    unsigned m_dim;
};

// The default uniform sampler with a seed of its own, so that a run does not depend on what ran before it.
class SeededSampler : public ob::RealVectorStateSampler {
public:
    SeededSampler(const ob::StateSpace* space, std::uint32_t seed) : ob::RealVectorStateSampler(space) {
        rng_.setLocalSeed(seed);
    }
};

ob::PlannerPtr makePlanner(const std::string& name, const ob::SpaceInformationPtr& si) {
    if (name == "RRTConnect") return std::make_shared<og::RRTConnect>(si);
    if (name == "RRT") return std::make_shared<og::RRT>(si);
    if (name == "PRM") return std::make_shared<og::PRM>(si);
    if (name == "KPIECE1") return std::make_shared<og::KPIECE1>(si);
    if (name == "BiTRRT") return std::make_shared<og::BiTRRT>(si);
    if (name == "EST") return std::make_shared<og::EST>(si);  // one of OMPL's planar-chain benchmark's
    return nullptr;
}

}  // namespace

bool baselinesAvailable() {
    return true;
}
std::string baselineVersion() {
    return OMPL_VERSION;
}
std::vector<std::string> baselinePlanners() {
    return {"RRTConnect", "RRT", "PRM", "KPIECE1", "BiTRRT", "EST"};
}

void seedBaselines(unsigned long seed) {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed));
}

BaselineResult planBaseline(const Scenario& s, const std::string& planner, const BaselineOptions& o) {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    BaselineResult r;
    r.seed = o.seed ? o.seed : ompl::RNG::getSeed();
    const int v = s.dof();
    const auto wp = s.waypoints();
    // The seam: the search box, every state and motion check (shared with HppmPlanner through OmplChain.h).
    const auto validity = std::make_shared<const Validity>(Validity::forScenario(s));
    std::vector<Vec> raw;
    double remaining = o.timeLimit;
    const auto counts = std::make_shared<CheckCounts>();
    auto finish = [&] {  // the counters are atomic: PRM checks from a roadmap thread and the solving thread
        r.validityChecks = counts->validity.load();
        r.motionChecks = counts->motions.load();
        return r;
    };
    for (size_t k = 0; k + 1 < wp.size(); ++k) {
        const auto space = chainStateSpace(*validity, wp);
        if (o.seed) {
            const std::uint32_t segSeed = o.seed + 7919u * static_cast<std::uint32_t>(k);
            space->setStateSamplerAllocator([segSeed](const ob::StateSpace* sp) -> ob::StateSamplerPtr {
                return std::make_shared<SeededSampler>(sp, segSeed);
            });
        }
        og::SimpleSetup ss(space);
        const ob::SpaceInformationPtr si = ss.getSpaceInformation();
        setChainChecks(si, validity, counts);
        ob::ScopedState<> a(space), b(space);
        fromVec(wp[k], a.get());
        fromVec(wp[k + 1], b.get());
        ss.setStartAndGoalStates(a, b);
        auto pl = makePlanner(planner, si);
        if (!pl) {
            r.reason = "ompl:" + planner + ": unknown planner (RRTConnect, RRT, PRM, KPIECE1, BiTRRT, EST)";
            return finish();
        }
        // Set on the planner: the space's setup() re-registers its own default projection.
        if (v <= 2 && planner == "KPIECE1")
            pl->as<og::KPIECE1>()->setProjectionEvaluator(std::make_shared<LeadingAnglesProjection>(space));
        ss.setPlanner(pl);
        ss.setup();
        const ob::PlannerTerminationCondition ptc = ob::plannerOrTerminationCondition(
            ob::timedPlannerTerminationCondition(std::max(remaining, 1e-3)),
            ob::PlannerTerminationCondition([&] { return o.stop && o.stop(); }));
        const ob::PlannerStatus st = ss.solve(ptc);
        r.solveSeconds += ss.getLastPlanComputationTime();
        remaining -= ss.getLastPlanComputationTime();
        if (st != ob::PlannerStatus::EXACT_SOLUTION) {
            r.reason = "ompl:" + planner + ": no exact solution within " + std::to_string(o.timeLimit) +
                       " s (" + st.asString() + ")";
            return finish();
        }
        const auto t0 = std::chrono::steady_clock::now();
        r.rawStates += static_cast<int>(ss.getSolutionPath().getStateCount());
        if (o.simplify && !o.seed) ss.simplifySolution();
        const og::PathGeometric& path = ss.getSolutionPath();
        std::vector<Vec> states;
        for (std::size_t i = 0; i < path.getStateCount(); ++i) states.push_back(toVec(path.getState(i), v));
        if (o.simplify && o.seed) {
            states = shortcut(states, [&](const Vec& x, const Vec& y) {
                ++counts->motions;
                return validity->motionValid(x, y);
            });
        }
        for (std::size_t i = (k == 0 ? 0 : 1); i < states.size(); ++i) raw.push_back(states[i]);
        r.simplifySeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    const auto t0 = std::chrono::steady_clock::now();
    r.path = interpolate(raw, o.maxJointStep);
    r.vertices = std::move(raw);
    r.simplifySeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.solved = true;
    return finish();
}

}  // namespace hppm::sampling
