#include "hppm/tune/Raster.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <thread>

#include "hppm/geometry/Validity.h"
#include "hppm/tune/Pipeline.h"

namespace hppm::tune {

namespace {

// Calls f(neighbour) for the 4-neighbours of cell c of an ns x nl grid (row-major) that lie inside it, until
// f returns true; returns whether one did.
template <class F>
bool anyNeighbour(int ns, int nl, int c, F&& f) {
    const int i = c % ns, k = c / ns;
    if (i + 1 < ns && f(c + 1)) return true;
    if (i > 0 && f(c - 1)) return true;
    if (k + 1 < nl && f(c + ns)) return true;
    return k > 0 && f(c - ns);
}

// The raster's geometry for a plane (cells of about 0.04 rad of joint motion in both directions, so that
// narrow channels survive), with no cell evaluated yet.
PlaneRaster rasterLayout(const Vec& start, const Vec& goal, const TuneOptions& o) {
    PlaneRaster r;
    const double dn = (start - goal).norm();
    const double sRange = o.sRange > 0 ? o.sRange : std::max(3.0, dn);
    const int ns = o.gridS > 0 ? o.gridS : std::clamp(static_cast<int>(2 * sRange / 0.04), 101, 801);
    r.ns = ns | 1;  // odd, so that s = 0 is a column
    // lambda: q cells per unit, so that 0 and 1 fall on cell centres.
    const int q =
        o.gridLambda > 0
            ? std::max(1, static_cast<int>(std::lround((o.gridLambda - 1) / (o.lambdaMax - o.lambdaMin))))
            : std::clamp(static_cast<int>(std::ceil(dn / 0.04)), 60, 400);
    const int kBelow = static_cast<int>(std::lround(-o.lambdaMin * q));
    const int kAbove = static_cast<int>(std::lround((o.lambdaMax - 1.0) * q));
    r.nl = kBelow + q + kAbove + 1;
    r.s0 = -sRange;
    r.ds = 2 * sRange / (r.ns - 1);
    r.dl = 1.0 / q;
    r.l0 = -kBelow * r.dl;
    r.blocked.assign(static_cast<size_t>(r.ns * r.nl), 0);
    r.owner.assign(static_cast<size_t>(r.ns * r.nl), -1);
    const int i0 = (r.ns - 1) / 2;
    const int k0 = static_cast<int>(std::lround((0.0 - r.l0) / r.dl));
    const int k1 = static_cast<int>(std::lround((1.0 - r.l0) / r.dl));
    r.startCell = k0 * r.ns + i0;
    r.goalCell = k1 * r.ns + i0;
    return r;
}

}  // namespace

CSpaceSlice planeSlice(const Vec& start, const Vec& goal, const Vec& d) {
    CSpaceSlice sl;
    sl.origin = start;
    sl.ux = d;
    sl.uy = goal - start;
    return sl;
}

GridSpec planeSpec(const PlaneRaster& r) {
    GridSpec g;
    g.x0 = r.s(0);
    g.x1 = r.s(r.ns - 1);
    g.y0 = r.lambda(0);
    g.y1 = r.lambda(r.nl - 1);
    g.nx = r.ns;
    g.ny = r.nl;
    return g;
}

namespace {

// Evaluates cells of one plane: the validity seam's rule (Validity) and the obstacle that causes it. The
// cells are the nodes of the C-space grid of the same plane (planeSlice, planeSpec) and each pose is computed
// the way CSpaceSampler::fillRows computes it, so the tuner's raster and the C-space mask are one raster: the
// same poses, the same rule, bit for bit (tst_autotune).
struct CellProbe {
    Validity validity;
    CSpaceSlice slice;
    GridSpec spec;
    Vec row, w;
    CellProbe(const Scenario& sc, const Vec& start, const Vec& goal, const Vec& dir, const PlaneRaster& r)
        : validity(Validity::forScenario(sc)), slice(planeSlice(start, goal, dir)), spec(planeSpec(r)) {}
    void eval(PlaneRaster& r, int c) {
        const int i = c % r.ns, k = c / r.ns;
        row = slice.origin + spec.y(k) * slice.uy;
        w = row + spec.x(i) * slice.ux;
        const Violation v = validity.firstViolation(w);  // joint limits and obstacles
        r.blocked[static_cast<size_t>(c)] = !v.valid();
        r.owner[static_cast<size_t>(c)] = v.obstacle;
    }
};

}  // namespace

namespace detail {

// 4-neighbour breadth-first search over an ns x nl grid from the seed cells through passable cells:
// the number of steps to each cell, -1 where it was not reached.
std::vector<int> bfs(int ns, int nl, const std::vector<int>& seeds, const std::vector<char>& passable) {
    std::vector<int> dist(static_cast<size_t>(ns) * static_cast<size_t>(nl), -1);
    std::queue<int> q;
    for (int c : seeds) {
        dist[static_cast<size_t>(c)] = 0;
        q.push(c);
    }
    while (!q.empty()) {
        const int c = q.front();
        q.pop();
        anyNeighbour(ns, nl, c, [&](int n) {
            const auto cc = static_cast<size_t>(n);
            if (dist[cc] < 0 && passable[cc]) {
                dist[cc] = dist[static_cast<size_t>(c)] + 1;
                q.push(n);
            }
            return false;
        });
    }
    return dist;
}

// The cells a homotopy path may use: lambda >= 0, and not the line s = 0 above the goal (the curve must
// cross lambda = 1 at the goal, not pass it by on that line).
bool outsideBand(const PlaneRaster& r, int c) {
    const int i0 = (r.ns - 1) / 2;
    const int k = c / r.ns, i = c % r.ns;
    return k < r.startCell / r.ns || (i == i0 && k > r.goalCell / r.ns);
}

// The LP samples every stride-th cell in both directions, about lpSamples rows (at most lpMaxRows).
int lpStride(const PlaneRaster& r, const TuneOptions& o) {
    const int kStart = r.startCell / r.ns;
    int stride = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(r.ns) * (r.nl - kStart) /
                                                        std::max(o.lpSamples, 100))));
    while (o.lpMaxRows > 0 &&
           ((r.ns + stride - 1) / stride) * ((r.nl - kStart + stride - 1) / stride) > o.lpMaxRows) {
        ++stride;
    }
    return stride;
}

// What the fit of a connected plane needs, evaluated lazily: the start's whole free component (and its
// walls) and the LP's sample lattice. Other cells stay unknown; the fit treats them as walls (they lie beyond
// the component's known wall, so the channel inside is the same). False when stopped.
bool completeForFit(const Scenario& s, const Vec& start, const Vec& goal, const Vec& d, const TuneOptions& o,
                    PlaneRaster& r, const StopFn& stop) {
    CellProbe probe(s, start, goal, d, r);
    auto known = [&](int c) {
        if (!r.known[static_cast<size_t>(c)]) {
            probe.eval(r, c);
            r.known[static_cast<size_t>(c)] = 1;
        }
        return c;
    };
    std::vector<char> seen(r.blocked.size(), 0);
    std::vector<int> stack{r.startCell};
    seen[static_cast<size_t>(r.startCell)] = 1;
    long long steps = 0;
    while (!stack.empty()) {
        if ((++steps & 1023) == 0 && stop && stop()) return false;
        const int c = stack.back();
        stack.pop_back();
        anyNeighbour(r.ns, r.nl, c, [&](int cc) {
            if (seen[static_cast<size_t>(cc)] || outsideBand(r, cc)) return false;
            seen[static_cast<size_t>(cc)] = 1;
            if (!r.blocked[static_cast<size_t>(known(cc))]) stack.push_back(cc);
            return false;
        });
    }
    const int stride = lpStride(r, o);
    for (int k = r.startCell / r.ns; k < r.nl; k += stride) {
        if (stop && stop()) return false;
        for (int i = 0; i < r.ns; i += stride) known(k * r.ns + i);
    }
    return true;
}

}  // namespace detail

using detail::bfs;
using detail::outsideBand;

bool screenPlane(const Scenario& s, const Vec& start, const Vec& goal, const Vec& d, const TuneOptions& o,
                 PlaneRaster& r, const StopFn& stop) {
    r = rasterLayout(start, goal, o);
    r.known.assign(r.blocked.size(), 0);
    CellProbe probe(s, start, goal, d, r);
    // 0 = not reached, 1 = reached from the start, 2 = from the goal.
    std::vector<char> side(r.blocked.size(), 0);
    std::queue<int> q[2];
    auto free = [&](int c) {
        if (outsideBand(r, c)) return false;
        if (!r.known[static_cast<size_t>(c)]) {
            probe.eval(r, c);
            r.known[static_cast<size_t>(c)] = 1;
        }
        return !r.blocked[static_cast<size_t>(c)];
    };
    if (!free(r.startCell) || !free(r.goalCell)) return false;
    side[static_cast<size_t>(r.startCell)] = 1;
    side[static_cast<size_t>(r.goalCell)] = 2;
    q[0].push(r.startCell);
    q[1].push(r.goalCell);
    long long steps = 0;
    // Expand the smaller front first: a closed pocket around either end is proven with the fewest cells.
    while (!q[0].empty() && !q[1].empty()) {
        if ((++steps & 255) == 0 && stop && stop()) return false;
        const int f = q[0].size() <= q[1].size() ? 0 : 1;
        const int c = q[f].front();
        q[f].pop();
        const bool met = anyNeighbour(r.ns, r.nl, c, [&](int cc) {
            const char sc = side[static_cast<size_t>(cc)];
            if (sc == f + 1) return false;
            if (sc != 0) return true;  // the fronts meet
            if (!free(cc)) return false;
            side[static_cast<size_t>(cc)] = static_cast<char>(f + 1);
            q[f].push(cc);
            return false;
        });
        if (met) return true;
    }
    return false;
}

PlaneRaster rasterizePlane(const Scenario& s, const Vec& start, const Vec& goal, const Vec& d,
                           const TuneOptions& o, const StopFn& stop) {
    PlaneRaster r = rasterLayout(start, goal, o);
    const CSpaceSampler sampler = CSpaceSampler::forScenario(s);
    const CSpaceSlice slice = planeSlice(start, goal, d);
    const GridSpec spec = planeSpec(r);
    CSpaceGrid grid;
    const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency());
    if (computeGrid(sampler, slice, spec, kLayerMask, grid, std::max(1, threads), stop) < spec.ny) return r;
    Vec row, w;
    for (int k = 0; k < r.nl; ++k) {
        row = slice.origin + spec.y(k) * slice.uy;
        for (int i = 0; i < r.ns; ++i) {
            const size_t c = static_cast<size_t>(k * r.ns + i);
            r.blocked[c] = grid.mask[grid.index(i, k)];
            if (!r.blocked[c]) continue;
            w = row + spec.x(i) * slice.ux;
            r.owner[c] = sampler.validity().blockingObstacle(w);
        }
    }
    return r;
}

std::vector<char> floodFill(const PlaneRaster& r) {
    if (r.startCell < 0 || r.blocked[static_cast<size_t>(r.startCell)]) return {};
    std::vector<char> free(r.blocked.size());
    for (size_t c = 0; c < free.size(); ++c) free[c] = !r.blocked[c];
    const std::vector<int> d = bfs(r.ns, r.nl, {r.startCell}, free);
    std::vector<char> seen(d.size());
    for (size_t c = 0; c < d.size(); ++c) seen[c] = d[c] >= 0;
    return seen;
}

std::vector<int> cellPath(const PlaneRaster& r) {
    if (r.startCell < 0 || r.goalCell < 0 || r.blocked[static_cast<size_t>(r.startCell)] ||
        r.blocked[static_cast<size_t>(r.goalCell)]) {
        return {};
    }
    std::vector<char> free(r.blocked.size());
    for (size_t c = 0; c < free.size(); ++c) free[c] = !r.blocked[c];
    // Distances to the goal; walking downhill from the start is a shortest path.
    const std::vector<int> dist = bfs(r.ns, r.nl, {r.goalCell}, free);
    if (dist[static_cast<size_t>(r.startCell)] < 0) return {};
    std::vector<int> path{r.startCell};
    int c = r.startCell;
    while (c != r.goalCell) {
        const int here = dist[static_cast<size_t>(c)];
        anyNeighbour(r.ns, r.nl, c, [&](int cc) {
            if (dist[static_cast<size_t>(cc)] != here - 1) return false;
            c = cc;
            return true;
        });
        path.push_back(c);
    }
    return path;
}

}  // namespace hppm::tune
