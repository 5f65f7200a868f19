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

RandomPlanes::RandomPlanes(const Scenario& s, std::uint64_t seed)
    : m_e((s.start - s.goal).normalized()), m_rng(seed), m_dof(s.dof()) {}

const Vec& RandomPlanes::direction(int k) {
    std::normal_distribution<double> gauss;
    while (static_cast<int>(m_dirs.size()) <= k) {
        Vec d(m_dof);
        for (int i = 0; i < m_dof; ++i) d[i] = gauss(m_rng);
        if (const auto du = orthogonalUnit(d, m_e)) m_dirs.push_back(*du);
    }
    return m_dirs[static_cast<size_t>(k)];
}

bool RandomPlanes::tryAhead(const Scenario& s, Run& run) {
    const int k = std::max(next, static_cast<int>(m_ahead.size()));
    m_ahead.resize(static_cast<size_t>(k) + 1);
    m_ahead[static_cast<size_t>(k)] = tryDirection(s, direction(k), run);
    return m_ahead[static_cast<size_t>(k)]->has_value();
}

Hit RandomPlanes::tryNext(const Scenario& s, Run& run) {
    const int k = next++;
    if (k < static_cast<int>(m_ahead.size()) && m_ahead[static_cast<size_t>(k)]) {
        Hit h = std::move(*m_ahead[static_cast<size_t>(k)]);
        m_ahead[static_cast<size_t>(k)].reset();
        if (h) run.log("random plane " + std::to_string(k) + " (tried while the guide was planned) verifies");
        return h;
    }
    return tryDirection(s, direction(k), run);
}

int RandomPlanes::keptHit() const {
    for (size_t k = static_cast<size_t>(std::max(0, next)); k < m_ahead.size(); ++k) {
        if (m_ahead[k] && m_ahead[k]->has_value()) return static_cast<int>(k);
    }
    return -1;
}

namespace {

// The directions a segment tries before random ones: the plane that best holds its guide path, then
// perturbations of it (seeded), then (withDefault) the default aux rows' plane.
std::vector<Vec> proposedDirections(const Scenario& s, const std::vector<Vec>& guide, std::uint64_t seed,
                                    const TuneOptions& o, bool withDefault) {
    std::vector<Vec> out;
    const Vec e = (s.start - s.goal).normalized();
    std::mt19937_64 rng(seed ^ 0x6A09E667F3BCC909ULL);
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
    if (!withDefault) return out;
    const Mat A = defaultAux(s.start, s.goal);
    if (const auto d0 = orthogonalUnit(A.row(s.dof() - 1).transpose(), e)) out.push_back(*d0);
    return out;
}

}  // namespace

Hit searchPlanes(const Scenario& s, const std::vector<Vec>& guide, std::uint64_t seed, int maxPlanes,
                 Run& run, RandomPlanes& randoms, bool withDefault) {
    int tried = 0;
    for (const Vec& d : proposedDirections(s, guide, seed, run.o, withDefault)) {
        if (run.pieceExpired() || (maxPlanes >= 0 && tried >= maxPlanes)) return std::nullopt;
        ++tried;
        if (auto hit = tryDirection(s, d, run)) return hit;
    }
    while (!run.pieceExpired() && (maxPlanes < 0 || tried < maxPlanes) && tried < run.o.maxPlanes) {
        ++tried;
        if (auto hit = randoms.tryNext(s, run)) return hit;
    }
    return std::nullopt;
}

}  // namespace hppm::tune::detail
