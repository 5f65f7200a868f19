#include "hppm/tools/CSpace.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <thread>

namespace hppm {

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

}  // namespace

CSpaceSlice CSpaceSlice::jointPair(const Vec& at, int i, int j) {
    CSpaceSlice s;
    s.origin = at;
    s.origin[i] = 0;
    s.origin[j] = 0;
    s.ux = Vec::Unit(at.size(), i);
    s.uy = Vec::Unit(at.size(), j);
    return s;
}

CSpaceSlice CSpaceSlice::homotopyPlane(const Homotopy& h) {
    // w = goal + (1 - lambda)(start - goal) + s d = start + s d + lambda (goal - start).
    CSpaceSlice s;
    const HomotopyPlane& p = h.plane();
    s.origin = p.goal + p.toStart;
    s.ux = p.d;
    s.uy = -p.toStart;
    s.isPlane = true;
    s.c = p.c;
    s.Q = h.Q();
    s.Wstart = h.field(h.start());
    return s;
}

void CSpaceGrid::allocate(const GridSpec& s, unsigned l) {
    spec = s;
    layers = l;
    const auto n = static_cast<std::size_t>(std::max(s.nx, 0)) * static_cast<std::size_t>(std::max(s.ny, 0));
    mask.assign((l & kLayerMask) ? n : 0, 0);
    logField.assign((l & kLayerField) ? n : 0, 0.0f);
    g.assign((l & kLayerG) ? n : 0, 0.0);
    poles.assign((l & kLayerG) ? n : 0, 0);
}

struct CSpaceSampler::Scratch {
    Vec w;
    std::vector<Vec2> bases, tips;
    FieldScratch field;
    std::vector<double> pairs;
    explicit Scratch(const FieldModel& m) : field(m), pairs(static_cast<std::size_t>(m.pairCount())) {}
};

CSpaceSampler::CSpaceSampler(const Validity& validity, const std::vector<int>& pointsPerLink,
                             double limitRepulsion)
    : m_validity(validity),
      m_field(validity.arm(), validity.obstacles(), pointsPerLink, validity.margin(), {}, limitRepulsion) {
    const auto pairs = static_cast<std::size_t>(m_field.pairCount());
    m_poleKeys.resize(pairs);
    for (std::size_t k = 0; k < pairs; ++k) m_poleKeys[k] = splitmix64(k + 1);
    for (int j = 0; j < m_field.obstacleCount(); ++j) {
        const ImplicitObstacle& o = m_field.obstacles()[static_cast<std::size_t>(m_field.pairSlot(j))];
        m_poleLive.push_back(o.P != 0 ? 1 : 0);
    }
    if (limitRepulsion != 0) {
        for (std::size_t k = 0; k < 2 * m_field.limitTerms().size(); ++k)
            m_limitKeys.push_back(splitmix64(pairs + k + 1));
    }
}

CSpaceSampler CSpaceSampler::forScenario(const Scenario& s) {
    return CSpaceSampler(Validity::forScenario(s), s.planner.pointsPerLink, s.planner.limitRepulsion);
}

double CSpaceSampler::fieldAndPoles(Scratch& sc, std::uint64_t* poles) const {
    FieldOut out;
    if (poles) out.pairs = sc.pairs.data();
    const double W = m_field.eval(sc.w.data(), sc.field, out);
    if (!poles) return W;
    // A pole key: the XOR of the keys of the pairs inside their obstacle (C < 0) whose P is not zero.
    std::uint64_t key = 0;
    const auto np = static_cast<std::size_t>(m_field.pointCount());
    for (std::size_t j = 0; j < m_poleLive.size(); ++j) {
        if (!m_poleLive[j]) continue;
        const double* c = sc.pairs.data() + j * np;
        const std::uint64_t* keys = m_poleKeys.data() + j * np;
        for (std::size_t i = 0; i < np; ++i) key ^= c[i] < 0 ? keys[i] : std::uint64_t{0};
    }
    // The joint-limit poles: which side of each limit hyperplane the pose is on.
    const auto& limits = m_field.limitTerms();
    for (std::size_t k = 0; k < m_limitKeys.size() / 2; ++k) {
        const auto& t = limits[k];
        const double r = t.parent < 0 ? sc.w[t.link] : sc.w[t.link] - sc.w[t.parent];
        key ^= r < t.lo ? m_limitKeys[2 * k] : std::uint64_t{0};
        key ^= r > t.hi ? m_limitKeys[2 * k + 1] : std::uint64_t{0};
    }
    *poles = key;
    return W;
}

bool CSpaceSampler::collides(const Vec& w) const {
    return !m_validity.isValid(w);
}

double CSpaceSampler::field(const Vec& w) const {
    Scratch sc(m_field);
    sc.w = w;
    return fieldAndPoles(sc, nullptr);
}

int CSpaceSampler::fillRows(const CSpaceSlice& slice, CSpaceGrid& out, int rowBegin, int rowEnd,
                            const StopFn& stop) const {
    const GridSpec& spec = out.spec;
    rowBegin = std::max(rowBegin, 0);
    rowEnd = std::min(rowEnd, spec.ny);
    const bool wantMask = (out.layers & kLayerMask) != 0;
    const bool wantField = (out.layers & kLayerField) != 0;
    const bool wantG = (out.layers & kLayerG) != 0 && slice.isPlane;
    Scratch sc(m_field);
    const Arm& arm = m_validity.arm();
    sc.w.resize(arm.size());
    int done = 0;
    for (int iy = rowBegin; iy < rowEnd; ++iy) {
        if (stop && stop()) break;
        const double y = spec.y(iy);
        const Vec rowOrigin = slice.origin + y * slice.uy;
        for (int ix = 0; ix < spec.nx; ++ix) {
            const double x = spec.x(ix);
            sc.w = rowOrigin + x * slice.ux;
            const std::size_t idx = out.index(ix, iy);
            if (wantMask) {
                arm.linkEnds(sc.w, sc.bases, sc.tips);
                out.mask[idx] = m_validity.isValid(sc.w, sc.bases.data(), sc.tips.data()) ? 0 : 1;
            }
            if (wantField || wantG) {
                std::uint64_t key = 0;
                const double W = fieldAndPoles(sc, &key);
                if (wantField) out.logField[idx] = static_cast<float>(std::log10(std::abs(W)));
                if (wantG) {
                    out.g[idx] = slice.c * x + W - slice.Q - (1.0 - y) * (slice.Wstart - slice.Q);
                    out.poles[idx] = key;
                }
            }
        }
        ++done;
    }
    return done;
}

int computeGrid(const CSpaceSampler& sampler, const CSpaceSlice& slice, const GridSpec& spec, unsigned layers,
                CSpaceGrid& out, int threads, const StopFn& stop, const std::function<void(int)>& progress) {
    out.allocate(spec, layers);
    if (spec.nx <= 0 || spec.ny <= 0) return 0;
    std::atomic<int> next{0}, done{0};
    std::atomic<bool> stopped{false};
    auto work = [&](bool report) {
        for (;;) {
            if (stopped.load(std::memory_order_relaxed)) return;
            const int row = next.fetch_add(1);
            if (row >= spec.ny) return;
            if (sampler.fillRows(slice, out, row, row + 1, stop) == 0) {
                stopped = true;
                return;
            }
            const int d = done.fetch_add(1) + 1;
            if (report && progress) progress(d);
        }
    };
    const int extra = std::clamp(threads, 1, 64) - 1;
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(extra));
    for (int k = 0; k < extra; ++k) pool.emplace_back(work, false);
    work(true);
    for (auto& t : pool) t.join();
    return done.load();
}

std::vector<ZeroSegment> zeroSet(const CSpaceGrid& grid) {
    std::vector<ZeroSegment> out;
    if (!(grid.layers & kLayerG) || grid.g.empty()) return out;
    const GridSpec& sp = grid.spec;
    auto at = [&](int ix, int iy) { return grid.g[grid.index(ix, iy)]; };
    auto key = [&](int ix, int iy) { return grid.poles[grid.index(ix, iy)]; };
    // Crossing on the edge between nodes (x0, y0) and (x1, y1), if g changes sign there and no pole lies
    // between.
    auto edge = [&](int ax, int ay, int bx, int by, Vec2& p) {
        const double ga = at(ax, ay), gb = at(bx, by);
        if (!std::isfinite(ga) || !std::isfinite(gb)) return false;
        if ((ga < 0) == (gb < 0)) return false;
        if (key(ax, ay) != key(bx, by)) return false;
        const double t = ga / (ga - gb);
        p = Vec2(sp.x(ax) + t * (sp.x(bx) - sp.x(ax)), sp.y(ay) + t * (sp.y(by) - sp.y(ay)));
        return true;
    };
    for (int iy = 0; iy + 1 < sp.ny; ++iy) {
        for (int ix = 0; ix + 1 < sp.nx; ++ix) {
            Vec2 p[4];
            bool has[4];
            // Edges in order around the cell: bottom, right, top, left.
            has[0] = edge(ix, iy, ix + 1, iy, p[0]);
            has[1] = edge(ix + 1, iy, ix + 1, iy + 1, p[1]);
            has[2] = edge(ix, iy + 1, ix + 1, iy + 1, p[2]);
            has[3] = edge(ix, iy, ix, iy + 1, p[3]);
            const int n = has[0] + has[1] + has[2] + has[3];
            if (n == 2) {
                Vec2 q[2];
                int k = 0;
                for (int e = 0; e < 4; ++e) {
                    if (has[e]) q[k++] = p[e];
                }
                out.push_back({q[0], q[1]});
            } else if (n == 4) {
                // Saddle: the centre's sign decides which corners connect.
                const double centre =
                    0.25 * (at(ix, iy) + at(ix + 1, iy) + at(ix, iy + 1) + at(ix + 1, iy + 1));
                if ((centre < 0) == (at(ix, iy) < 0)) {
                    out.push_back({p[0], p[1]});
                    out.push_back({p[2], p[3]});
                } else {
                    out.push_back({p[0], p[3]});
                    out.push_back({p[1], p[2]});
                }
            }
        }
    }
    return out;
}

bool gridConnects(const CSpaceGrid& grid, const Vec2& from, const Vec2& to) {
    const GridSpec& sp = grid.spec;
    if (!(grid.layers & kLayerMask) || grid.mask.empty()) return false;
    // The free corners of the grid cell that holds p (a point on a thin free wedge may have its nearest node
    // in collision while another corner of its cell is free).
    auto corners = [&](const Vec2& p, std::vector<std::size_t>& out) {
        out.clear();
        const double fx = sp.dx() > 0 ? (p.x() - sp.x0) / sp.dx() : 0.0;
        const double fy = sp.dy() > 0 ? (p.y() - sp.y0) / sp.dy() : 0.0;
        if (!std::isfinite(fx) || !std::isfinite(fy)) return;
        if (fx < -0.5 || fy < -0.5 || fx > sp.nx - 0.5 || fy > sp.ny - 0.5) return;
        const int x0 = std::clamp(static_cast<int>(std::floor(fx)), 0, sp.nx - 1);
        const int y0 = std::clamp(static_cast<int>(std::floor(fy)), 0, sp.ny - 1);
        for (int y = y0; y <= std::min(y0 + 1, sp.ny - 1); ++y) {
            for (int x = x0; x <= std::min(x0 + 1, sp.nx - 1); ++x) {
                const std::size_t i = grid.index(x, y);
                if (!grid.mask[i] && std::find(out.begin(), out.end(), i) == out.end()) out.push_back(i);
            }
        }
    };
    std::vector<std::size_t> seeds, targets;
    corners(from, seeds);
    corners(to, targets);
    if (seeds.empty() || targets.empty()) return false;
    std::vector<std::uint8_t> seen(grid.mask.size(), 0);
    for (std::size_t t : targets) seen[t] = 2;
    std::vector<std::size_t> stack;
    for (std::size_t i : seeds) {
        if (seen[i] == 2) return true;
        seen[i] = 1;
        stack.push_back(i);
    }
    const auto nx = static_cast<std::size_t>(sp.nx);
    while (!stack.empty()) {
        const std::size_t i = stack.back();
        stack.pop_back();
        const std::size_t x = i % nx;
        bool found = false;
        auto push = [&](std::size_t j) {
            if (seen[j] == 2) found = true;
            if (!seen[j] && !grid.mask[j]) {
                seen[j] = 1;
                stack.push_back(j);
            }
        };
        if (x > 0) push(i - 1);
        if (x + 1 < nx) push(i + 1);
        if (i >= nx) push(i - nx);
        if (i + nx < grid.mask.size()) push(i + nx);
        if (found) return true;
    }
    return false;
}

bool planeConnects(const CSpaceSampler& sampler, const Homotopy& h, const GridSpec& spec, int threads,
                   const StopFn& stop) {
    CSpaceGrid grid;
    const int rows =
        computeGrid(sampler, CSpaceSlice::homotopyPlane(h), spec, kLayerMask, grid, threads, stop);
    if (rows < spec.ny) return false;
    return gridConnects(grid, Vec2(0.0, 0.0), Vec2(0.0, 1.0));
}

GridSpec defaultPlaneSpec(const HomotopyPlane& plane, const std::vector<Vec>& rows,
                          const std::vector<double>& lambdas, int nx, int ny) {
    GridSpec sp;
    sp.nx = nx;
    sp.ny = ny;
    double s0 = -std::numbers::pi, s1 = std::numbers::pi, l0 = 0.0, l1 = 1.0;
    for (std::size_t i = 0; i < rows.size() && i < lambdas.size(); ++i) {
        const double s = plane.sOf(rows[i], lambdas[i]);
        if (!std::isfinite(s) || !std::isfinite(lambdas[i])) continue;
        s0 = std::min(s0, s);
        s1 = std::max(s1, s);
        l0 = std::min(l0, lambdas[i]);
        l1 = std::max(l1, lambdas[i]);
    }
    const double ps = 0.1 * (s1 - s0), pl = std::max(0.25, 0.1 * (l1 - l0));
    sp.x0 = s0 - ps;
    sp.x1 = s1 + ps;
    sp.y0 = l0 - pl;
    sp.y1 = l1 + pl;
    return sp;
}

}  // namespace hppm
