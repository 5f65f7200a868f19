// OMPL baselines: RealVectorStateSpace over the absolute link angles, exact validity and motion checks.
#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/config.h>
#include <ompl/geometric/SimpleSetup.h>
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
#include "hppm/sampling/Sampling.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace hppm::sampling {

namespace {

Vec toVec(const ob::State* s, int v) {
    const auto* rv = s->as<ob::RealVectorStateSpace::StateType>();
    Vec w(v);
    for (int i = 0; i < v; ++i) w[i] = rv->values[i];
    return w;
}

// Every motion is the joint-space-linear interpolation, checked by the seam's exact motion check (the one
// the shortcut below uses too).
class ExactMotionValidator : public ob::MotionValidator {
public:
    ExactMotionValidator(const ob::SpaceInformationPtr& si, const Validity& validity,
                         std::atomic<long long>& count)
        : ob::MotionValidator(si), m_validity(validity), m_count(count) {}
    bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
        ++m_count;
        const int v = m_validity.dim();
        const bool ok = m_validity.motionValid(toVec(s1, v), toVec(s2, v));
        if (ok) {
            ++valid_;
        } else {
            ++invalid_;
        }
        return ok;
    }
    // The verifier's bisection does not find the earliest collision, so the last valid state reported is the
    // motion's (valid) start: conservative and exact.
    bool checkMotion(const ob::State* s1, const ob::State* s2,
                     std::pair<ob::State*, double>& lastValid) const override {
        const bool ok = checkMotion(s1, s2);
        if (!ok) {
            if (lastValid.first) si_->copyState(lastValid.first, s1);
            lastValid.second = 0.0;
        }
        return ok;
    }

private:
    const Validity& m_validity;
    std::atomic<long long>& m_count;  // PRM checks from a roadmap thread and the solving thread
};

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
    return {"RRTConnect", "RRT", "PRM", "KPIECE1", "BiTRRT"};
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
    const Validity validity = Validity::forScenario(s);  // the seam: bounds, every state and motion check
    const AngleBox box = validity.searchBox(wp);
    ob::RealVectorBounds bounds(static_cast<unsigned>(v));
    for (int i = 0; i < v; ++i) {
        bounds.setLow(static_cast<unsigned>(i), box.lo[i]);
        bounds.setHigh(static_cast<unsigned>(i), box.hi[i]);
    }
    std::vector<Vec> raw;
    double remaining = o.timeLimit;
    std::atomic<long long> validityChecks{0}, motions{0};
    auto finish = [&] {  // the counters are atomic: PRM checks from a roadmap thread and the solving thread
        r.validityChecks = validityChecks.load();
        r.motionChecks = motions.load();
        return r;
    };
    for (size_t k = 0; k + 1 < wp.size(); ++k) {
        auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(v));
        space->setBounds(bounds);
        if (o.seed) {
            const std::uint32_t segSeed = o.seed + 7919u * static_cast<std::uint32_t>(k);
            space->setStateSamplerAllocator([segSeed](const ob::StateSpace* sp) -> ob::StateSamplerPtr {
                return std::make_shared<SeededSampler>(sp, segSeed);
            });
        }
        og::SimpleSetup ss(space);
        const ob::SpaceInformationPtr si = ss.getSpaceInformation();
        ss.setStateValidityChecker([&](const ob::State* st) {
            ++validityChecks;
            return validity.isValid(toVec(st, v));
        });
        si->setMotionValidator(std::make_shared<ExactMotionValidator>(si, validity, motions));
        ob::ScopedState<> a(space), b(space);
        for (int i = 0; i < v; ++i) {
            a[static_cast<unsigned>(i)] = wp[k][i];
            b[static_cast<unsigned>(i)] = wp[k + 1][i];
        }
        ss.setStartAndGoalStates(a, b);
        auto pl = makePlanner(planner, si);
        if (!pl) {
            r.reason = "ompl:" + planner + ": unknown planner (RRTConnect, RRT, PRM, KPIECE1, BiTRRT)";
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
                ++motions;
                return validity.motionValid(x, y);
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
