// The planes a segment tries: the plane that best holds its guide path, perturbations of it, the default aux
// rows' plane, then random planes (seeded).

#include "hppm/tune/Guide.h"
#include "hppm/tune/Pipeline.h"

namespace hppm::tune::detail {

// A unit direction orthogonal to the unit e.
std::optional<Vec> orthogonalUnit(Vec d, const Vec& e) {
    d -= e * e.dot(d);
    if (!(d.norm() > 1e-9)) return std::nullopt;
    return Vec(d.normalized());
}

namespace {

// The directions a segment tries before random ones: the plane that best holds its guide path, then
// perturbations of it (seeded), then the default aux rows' plane.
std::vector<Vec> proposedDirections(const Scenario& s, const std::vector<Vec>& guide, std::mt19937_64& rng,
                                    const TuneOptions& o) {
    std::vector<Vec> out;
    const Vec e = (s.start - s.goal).normalized();
    std::normal_distribution<double> gauss;
    if (const auto dg = guide.size() >= 2 ? bestPlaneDirection(s.start, s.goal, guide) : std::nullopt) {
        out.push_back(*dg);
        for (int k = 0; k < o.guidePerturbations; ++k) {
            const double sigma = k < o.guidePerturbations / 2 ? 0.15 : 0.35;
            Vec noise(s.dof());
            for (int i = 0; i < s.dof(); ++i) noise[i] = gauss(rng);
            if (const auto dk = orthogonalUnit(*dg + sigma * noise.normalized(), e)) out.push_back(*dk);
        }
    }
    const Mat A = defaultAux(s.start, s.goal);
    if (const auto d0 = orthogonalUnit(A.row(s.dof() - 1).transpose(), e)) out.push_back(*d0);
    return out;
}

}  // namespace

// Searches one segment's planes until one verifies, the piece's own limit passes or (maxPlanes >= 0) that
// many planes were screened.
std::optional<std::pair<Scenario, PlanResult>> searchPlanes(const Scenario& s, const std::vector<Vec>& guide,
                                                            std::uint64_t seed, int maxPlanes, Run& run) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> gauss;
    const Vec e = (s.start - s.goal).normalized();
    int tried = 0;
    for (const Vec& d : proposedDirections(s, guide, rng, run.o)) {
        if (run.pieceExpired() || (maxPlanes >= 0 && tried >= maxPlanes)) return std::nullopt;
        ++tried;
        if (auto hit = tryDirection(s, d, run)) return hit;
    }
    while (!run.pieceExpired() && (maxPlanes < 0 || tried < maxPlanes) && tried < run.o.maxPlanes) {
        Vec d(s.dof());
        for (int i = 0; i < s.dof(); ++i) d[i] = gauss(rng);
        const auto du = orthogonalUnit(d, e);
        if (!du) continue;
        ++tried;
        if (auto hit = tryDirection(s, *du, run)) return hit;
    }
    return std::nullopt;
}

}  // namespace hppm::tune::detail
