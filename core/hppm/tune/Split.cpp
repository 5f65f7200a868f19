// Via poses: a segment that no plane serves is split at its guide path's vertex farthest from its best plane
// and both halves are tuned the same way; a straight piece's last resort; the old split pose.

#include <Eigen/Dense>
#include <algorithm>

#include "hppm/geometry/Validity.h"
#include "hppm/tune/Guide.h"
#include "hppm/tune/Pipeline.h"

namespace hppm::tune {

namespace detail {

namespace {

// The part a -> b of a segment, as a scenario of its own with the segment's settings but default aux rows.
Scenario subSegment(const Scenario& seg, const Vec& a, const Vec& b) {
    Scenario p = seg;
    p.start = a;
    p.goal = b;
    p.via.clear();
    p.segments.clear();
    p.planner.aux.reset();
    return p;
}

// Last resort for a piece whose straight joint-space line is free: (almost) no repulsion, so that the curve
// is the straight line g = c s = 0. The verifier decides, as for every candidate.
std::optional<Piece> straightPiece(const Scenario& seg, Run& run) {
    Scenario cand = seg;
    for (size_t j = 0; j < cand.obstacles.size(); ++j) {
        if (run.locked[j]) continue;
        auto& P = cand.obstacles[j].repulsion;
        P = (P < 0 ? -1.0 : 1.0) * 1e-9;
    }
    cand.planner.maxSteps = std::max(cand.planner.maxSteps, run.o.maxTrackSteps);
    ++run.res.counts.candidatesTracked;
    PlanResult pr = run.timedPlan(
        cand, {}, [&] { return run.expired(); }, run.res.stages.split);
    run.log("  straight line with weak poles: " + std::string(statusName(pr.status)) + " (" + pr.reason +
            ")");
    if (!pr.ok()) return std::nullopt;
    return Piece{std::move(cand), std::move(pr)};
}

// Where a segment that no plane serves is split: the guide vertex farthest from the guide's best plane.
int chooseVia(const Scenario& seg, const std::vector<Vec>& guide, Run& run) {
    StageTimer st(run.res.stages.split);
    ++run.res.stages.splits;
    const Vec d = bestPlaneDirection(seg.start, seg.goal, guide)
                      .value_or(Vec(defaultAux(seg.start, seg.goal).row(seg.dof() - 1).transpose()));
    const int k = farthestFromPlane(seg.start, seg.goal, d, guide);
    const Vec& w = guide[static_cast<size_t>(k)];
    ++run.res.viasInserted;
    run.res.counts.vias.push_back(w);
    run.log("no plane serves this segment: via pose at guide vertex " + std::to_string(k) + " of " +
            std::to_string(guide.size() - 1) + " (" + fmt(distanceFromPlane(seg.start, seg.goal, d, w)) +
            " rad off its best plane)");
    run.report("inserted a via pose");
    return k;
}

}  // namespace

// Tunes seg (start -> goal) along its guide path: its planes first; when none serves and the guide has an
// interior vertex, split there (the vertex farthest from the best plane) and tune both halves.
bool tunePiece(const Scenario& seg, const std::vector<Vec>& guide, std::uint64_t seed, Run& run,
               std::vector<Piece>& out, RandomPlanes* randoms, bool defaultTried) {
    const bool splittable = run.o.insertVias && guide.size() >= 3 && run.res.viasInserted < run.o.maxVias;
    const double outer = run.deadline;
    int maxPlanes = -1;
    if (splittable) {  // a share of what is left, and a few planes: the halves are easier
        const double left = std::min(run.o.budgetSeconds, outer) - run.elapsed();
        run.deadline = std::min(outer, run.elapsed() + 0.35 * left);
        maxPlanes = run.o.guidePerturbations + 2 + run.o.randomPlanesBeforeSplit;
    }
    RandomPlanes own(seg, seed);
    auto hit = searchPlanes(seg, guide, seed, maxPlanes, run, randoms ? *randoms : own, !defaultTried);
    run.deadline = outer;
    if (hit) {
        out.push_back(Piece{std::move(hit->first), std::move(hit->second)});
        return true;
    }
    if (run.pieceExpired()) return false;
    if (!splittable) {
        if (guide.size() != 2) return false;
        auto straight = straightPiece(seg, run);
        if (straight) out.push_back(std::move(*straight));
        return straight.has_value();
    }
    const int k = chooseVia(seg, guide, run);
    const Vec& w = guide[static_cast<size_t>(k)];
    const std::vector<Vec> g1(guide.begin(), guide.begin() + k + 1), g2(guide.begin() + k, guide.end());
    return tunePiece(subSegment(seg, seg.start, w), g1, 2 * seed + 1, run, out) &&
           tunePiece(subSegment(seg, w, seg.goal), g2, 2 * seed + 2, run, out);
}

}  // namespace detail

using detail::orthogonalUnit;

std::optional<Vec> splitPose(const Scenario& s, const Vec& start, const Vec& goal, const TuneOptions& o,
                             const StopFn& stop) {
    const Vec delta = start - goal;
    if (delta.norm() == 0 || start.size() < 2) return std::nullopt;
    const Vec e = delta.normalized();
    std::mt19937_64 rng(o.seed ^ 0xA5A5A5A5ULL);
    std::normal_distribution<double> gauss;
    const Validity validity = Validity::forScenario(s);
    TuneOptions ro = o;
    ro.gridS = 161;  // coarse: the pose is checked exactly below
    ro.gridLambda = 121;
    for (int k = 0; k < 32; ++k) {
        if (stop && stop()) return std::nullopt;
        Vec d(start.size());
        for (Eigen::Index i = 0; i < d.size(); ++i) d[i] = gauss(rng);
        const auto du = orthogonalUnit(d, e);
        if (!du) continue;
        const PlaneRaster r = rasterizePlane(s, start, goal, *du, ro, stop);
        const std::vector<int> cells = cellPath(r);
        if (cells.size() < 3) continue;
        // The free cell half way along the channel, and the exact clearance with a margin to spare.
        const int c = cells[cells.size() / 2];
        const Vec w = goal + (1.0 - r.lambda(c / r.ns)) * delta + r.s(c % r.ns) * *du;
        if (validity.isValid(w)) return w;
    }
    return std::nullopt;
}

}  // namespace hppm::tune
