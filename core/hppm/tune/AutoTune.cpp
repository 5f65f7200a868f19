#include "hppm/tune/AutoTune.h"

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <future>
#include <limits>
#include <queue>
#include <random>
#include <sstream>
#include <thread>

#include "hppm/geometry/CollisionChecker.h"
#include "hppm/geometry/Validity.h"
#include "hppm/tune/Guide.h"

namespace hppm::tune {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using Clock = std::chrono::steady_clock;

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

// The per-obstacle singular sums W_j(w) = sum over links and points of 1 / C_j (unit repulsion): the field
// kernel's per-obstacle output, with every P = 1.
class PerObstacleField {
public:
    PerObstacleField(const Scenario& s, const std::vector<int>& points)
        : m_arm(s.arm),
          m_model(s.arm, s.obstacles, points, s.planner.safetyMargin,
                  std::vector<double>(s.obstacles.size(), 1.0)),
          m_scratch(m_model) {}
    void operator()(const Vec& w, std::vector<double>& out) {
        out.resize(static_cast<size_t>(m_model.obstacleCount()));
        FieldOut o;
        o.perObstacle = out.data();
        m_model.eval(m_arm, w.data(), m_scratch, o);
    }

private:
    const Arm& m_arm;
    FieldModel m_model;
    FieldScratch m_scratch;
};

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

// Distance (in cells) from every cell to the nearest blocked cell or the grid's edge.
std::vector<int> distanceToWalls(const PlaneRaster& r, const std::vector<char>& walls) {
    std::vector<int> seeds;
    for (int k = 0; k < r.nl; ++k) {
        for (int i = 0; i < r.ns; ++i) {
            const int c = k * r.ns + i;
            if (walls[static_cast<size_t>(c)] || i == 0 || k == 0 || i == r.ns - 1 || k == r.nl - 1)
                seeds.push_back(c);
        }
    }
    return bfs(r.ns, r.nl, seeds, std::vector<char>(walls.size(), 1));
}

// Wall-avoiding shortest path (8-neighbour Dijkstra, cost grows near walls) from start to goal cell.
std::vector<int> channelPath(const PlaneRaster& r, const std::vector<char>& walls) {
    const std::vector<int> dt = distanceToWalls(r, walls);
    const int N = r.ns * r.nl;
    std::vector<double> cost(static_cast<size_t>(N), kInf);
    std::vector<int> prev(static_cast<size_t>(N), -1);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
    cost[static_cast<size_t>(r.startCell)] = 0;
    pq.push({0, r.startCell});
    while (!pq.empty()) {
        const auto [cst, c] = pq.top();
        pq.pop();
        if (cst > cost[static_cast<size_t>(c)]) continue;
        if (c == r.goalCell) break;
        const int i = c % r.ns, k = c / r.ns;
        for (int di = -1; di <= 1; ++di) {
            for (int dk = -1; dk <= 1; ++dk) {
                if (!di && !dk) continue;
                const int ii = i + di, kk = k + dk;
                if (ii < 0 || kk < 0 || ii >= r.ns || kk >= r.nl) continue;
                const int cc = kk * r.ns + ii;
                if (walls[static_cast<size_t>(cc)]) continue;
                const double step = (di && dk) ? 1.41421356 : 1.0;
                const double w = step * (1.0 + 30.0 / (1.0 + dt[static_cast<size_t>(cc)]));
                if (cst + w < cost[static_cast<size_t>(cc)]) {
                    cost[static_cast<size_t>(cc)] = cst + w;
                    prev[static_cast<size_t>(cc)] = c;
                    pq.push({cst + w, cc});
                }
            }
        }
    }
    std::vector<int> path;
    if (prev[static_cast<size_t>(r.goalCell)] < 0 && r.goalCell != r.startCell) return path;
    for (int c = r.goalCell; c >= 0; c = prev[static_cast<size_t>(c)]) path.push_back(c);
    std::reverse(path.begin(), path.end());
    return path;
}

// Marks the cells of a polyline (cell coordinates) so that it blocks 4-neighbour flood fills.
void markPolyline(const std::vector<std::pair<double, double>>& pts, const PlaneRaster& r,
                  std::vector<char>& mark) {
    int last = -1;
    auto put = [&](int i, int k) {
        if (i < 0 || k < 0 || i >= r.ns || k >= r.nl) return;
        mark[static_cast<size_t>(k * r.ns + i)] = 1;
    };
    for (size_t p = 0; p + 1 < pts.size(); ++p) {
        const double len = std::hypot(pts[p + 1].first - pts[p].first, pts[p + 1].second - pts[p].second);
        const int steps = std::max(1, static_cast<int>(std::ceil(len / 0.2)));
        for (int q = 0; q <= steps; ++q) {
            const double t = static_cast<double>(q) / steps;
            const int i = static_cast<int>(std::lround(pts[p].first + t * (pts[p + 1].first - pts[p].first)));
            const int k =
                static_cast<int>(std::lround(pts[p].second + t * (pts[p + 1].second - pts[p].second)));
            const int c = k * r.ns + i;
            if (last >= 0 && c != last) {
                const int li = last % r.ns, lk = last / r.ns;
                if (li != i && lk != k) put(i, lk);  // close diagonal gaps
            }
            put(i, k);
            last = c;
        }
    }
}

std::string fmt(double x) {
    std::ostringstream s;
    s << x;
    return s.str();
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

// Evaluates cells of one plane: the collision rule (CollisionChecker) and the obstacle that causes it. The
// cells are the nodes of the C-space grid of the same plane (planeSlice, planeSpec) and each pose is computed
// the way CSpaceSampler::fillRows computes it, so the tuner's raster and the C-space mask are one raster: the
// same poses, the same rule, bit for bit (tst_autotune).
struct CellProbe {
    CollisionChecker checker;
    CSpaceSlice slice;
    GridSpec spec;
    Vec row, w;
    CellProbe(const Scenario& sc, const Vec& start, const Vec& goal, const Vec& dir, const PlaneRaster& r)
        : checker(CollisionChecker::forScenario(sc)),
          slice(planeSlice(start, goal, dir)),
          spec(planeSpec(r)) {}
    void eval(PlaneRaster& r, int c) {
        const int i = c % r.ns, k = c / r.ns;
        row = slice.origin + spec.y(k) * slice.uy;
        w = row + spec.x(i) * slice.ux;
        const int j = checker.blockingObstacle(w);
        r.blocked[static_cast<size_t>(c)] = j >= 0;
        r.owner[static_cast<size_t>(c)] = j;
    }
};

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

}  // namespace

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
            r.owner[c] = sampler.checker().blockingObstacle(w);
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

namespace {

// One tuning run's shared state: the clock and budget, the counts and the log, the LP solver, the locks.
struct Run {
    const TuneOptions& o;
    const StopFn& stop;
    const TuneProgressFn& progress;
    Clock::time_point t0 = Clock::now();
    TuneResult res;
    std::unique_ptr<LpSolver> solver = makeGlpkSolver();
    std::vector<bool> locked;
    double deadline = kInf;  // the current piece's own limit (seconds since t0)

    Run(const TuneOptions& opt, const StopFn& st, const TuneProgressFn& pr, int obstacles)
        : o(opt), stop(st), progress(pr), locked(opt.lockRepulsion) {
        locked.resize(static_cast<size_t>(obstacles), false);
    }
    double elapsed() const { return std::chrono::duration<double>(Clock::now() - t0).count(); }
    bool cancelled() const { return stop && stop(); }
    bool expired() const { return cancelled() || elapsed() > o.budgetSeconds; }
    bool pieceExpired() const { return expired() || elapsed() > deadline; }
    void report(const std::string& stage) {
        res.counts.stage = stage;
        res.counts.seconds = elapsed();
        if (progress) progress(res.counts);
    }
    void log(const std::string& l) { res.log.push_back(l); }
};

// The walls of a plane for the LP's target path: blocked cells (grown by `grow` cells: the obstacles the LP
// sees, inflated) and the cells outside the band a homotopy path may use.
std::vector<char> planeWalls(const PlaneRaster& r, int grow) {
    std::vector<char> walls = r.blocked;
    for (size_t c = 0; c < walls.size() && !r.known.empty(); ++c) walls[c] = walls[c] || !r.known[c];
    if (grow > 0) {
        const std::vector<int> dist = bfs(
            r.ns, r.nl,
            [&] {
                std::vector<int> seeds;
                for (size_t c = 0; c < r.blocked.size(); ++c) {
                    if (walls[c]) seeds.push_back(static_cast<int>(c));
                }
                return seeds;
            }(),
            std::vector<char>(r.blocked.size(), 1));
        for (size_t c = 0; c < walls.size(); ++c) walls[c] = dist[c] >= 0 && dist[c] <= grow;
        walls[static_cast<size_t>(r.startCell)] = r.blocked[static_cast<size_t>(r.startCell)];
        walls[static_cast<size_t>(r.goalCell)] = r.blocked[static_cast<size_t>(r.goalCell)];
    }
    for (int c = 0; c < r.ns * r.nl; ++c) {
        if (outsideBand(r, c)) walls[static_cast<size_t>(c)] = 1;
    }
    return walls;
}

// What the LP is fitted to: a target path through the channel that splits the plane into a left and a right
// side, each cell's distance from it, and the sign each obstacle's P should have.
struct Fit {
    std::vector<char> reach;                      // free cells joined to the start
    std::vector<std::pair<double, double>> poly;  // target path, cell coordinates
    std::vector<char> barrier, left;              // its cells; the side left of it
    std::vector<int> dBar;                        // cells from the barrier (or the edge)
    std::vector<int> vote;                        // per obstacle: < 0 wants P < 0, > 0 wants P > 0
};

// Channel and target: a wall-avoiding path from the start cell to the goal cell, lightly smoothed, extended
// down from the start and up from the goal. Empty poly when the walls cut them apart.
bool channelAndTarget(const PlaneRaster& r, const std::vector<char>& walls, Fit& f) {
    PlaneRaster cut = r;
    cut.blocked = walls;
    f.reach = floodFill(cut);
    if (f.reach.empty() || !f.reach[static_cast<size_t>(r.goalCell)]) return false;
    const std::vector<int> cells = channelPath(cut, walls);
    if (cells.size() < 2) return false;
    const int i0 = (r.ns - 1) / 2;
    f.poly.clear();
    f.poly.emplace_back(i0, 0);
    for (int c : cells) f.poly.emplace_back(c % r.ns, c / r.ns);
    for (int it = 0; it < 8; ++it) {  // light smoothing that stays in free cells
        for (size_t p = 2; p + 1 < f.poly.size(); ++p) {
            const double si = (f.poly[p - 1].first + f.poly[p].first * 2 + f.poly[p + 1].first) / 4;
            const double sk = (f.poly[p - 1].second + f.poly[p].second * 2 + f.poly[p + 1].second) / 4;
            const int ci = static_cast<int>(std::lround(sk)) * r.ns + static_cast<int>(std::lround(si));
            if (!walls[static_cast<size_t>(ci)]) f.poly[p] = {si, sk};
        }
    }
    f.poly.emplace_back(i0, r.nl - 1);
    return true;
}

// Sides: flood from the left edge without crossing the target path; the rest is the right side. Each
// obstacle's sign follows the side its blocked cells lie on (g > 0 on the right: a pole there wants P > 0).
void sides(const PlaneRaster& r, int obstacles, Fit& f) {
    f.barrier.assign(r.blocked.size(), 0);
    markPolyline(f.poly, r, f.barrier);
    f.left.assign(r.blocked.size(), 0);
    std::vector<int> seeds;
    std::vector<char> open(f.barrier.size());
    for (size_t c = 0; c < open.size(); ++c) open[c] = !f.barrier[c];
    for (int k = 0; k < r.nl; ++k) {
        if (open[static_cast<size_t>(k * r.ns)]) seeds.push_back(k * r.ns);
    }
    const std::vector<int> reached = bfs(r.ns, r.nl, seeds, open);
    for (size_t c = 0; c < reached.size(); ++c) f.left[c] = reached[c] >= 0;
    f.dBar = distanceToWalls(r, f.barrier);
    f.vote.assign(static_cast<size_t>(obstacles), 0);
    for (size_t c = 0; c < r.blocked.size(); ++c) {
        if (r.owner[c] >= 0 && !f.barrier[c]) f.vote[static_cast<size_t>(r.owner[c])] += f.left[c] ? -1 : 1;
    }
}

// The LP's columns: c, then P+ and P- per unlocked obstacle (bounded by its vote), then one slack per row.
struct LpColumns {
    int c = -1;
    std::vector<int> pp, pm;
};

// The linear program in (c, P+, P-, slack): sigma_i g_i + xi_i >= margin_i on sampled free cells, with
// g(s, lambda) = c s + sum_j P_j psi_j(s, lambda) linear in (c, P). marginScale scales the wanted margin.
LinearProgram buildLp(const Scenario& s, const PlaneRaster& r, const Vec& d, const Fit& f, int n,
                      double marginScale, const Run& run, LpColumns& cols, int& samples) {
    const int v = s.dof(), m = static_cast<int>(s.obstacles.size());
    const Vec delta = s.start - s.goal;
    const std::vector<int> npts(static_cast<size_t>(v), n);
    PerObstacleField perObstacle(s, npts);
    std::vector<double> Wj, Wgoal, Wstart;
    perObstacle(s.goal, Wgoal);
    perObstacle(s.start, Wstart);
    Vec w(v);
    LinearProgram lp;
    cols.c = lp.addColumn(0.0, 1e-6, kInf);
    cols.pp.assign(static_cast<size_t>(m), -1);
    cols.pm.assign(static_cast<size_t>(m), -1);
    const double mu = 1e-3;
    for (int j = 0; j < m; ++j) {
        const auto ju = static_cast<size_t>(j);
        if (run.locked[ju]) continue;
        cols.pp[ju] = lp.addColumn(mu, 0.0, f.vote[ju] < 0 ? 0.0 : kInf);
        cols.pm[ju] = lp.addColumn(mu, 0.0, f.vote[ju] > 0 ? 0.0 : kInf);
    }
    const int kStart = r.startCell / r.ns;
    const int stride = lpStride(r, run.o);
    samples = 0;
    for (int k = kStart; k < r.nl; k += stride) {
        for (int i = 0; i < r.ns; i += stride) {
            const size_t c = static_cast<size_t>(k * r.ns + i);
            if (r.blocked[c] || f.barrier[c] || (!r.known.empty() && !r.known[c])) continue;
            const double lam = r.lambda(k), sc = r.s(i);
            w = s.goal + (1.0 - lam) * delta + sc * d;
            perObstacle(w, Wj);
            const double sigma = f.left[c] ? -1.0 : 1.0;
            LinearProgram::Row row;
            row.index.push_back(cols.c);
            row.value.push_back(sigma * sc);
            double fixed = 0;
            bool sane = true;
            for (int j = 0; j < m; ++j) {
                const auto ju = static_cast<size_t>(j);
                const double psi = Wj[ju] - Wgoal[ju] - (1.0 - lam) * (Wstart[ju] - Wgoal[ju]);
                if (!std::isfinite(psi) || std::abs(psi) > 1e12) sane = false;
                if (run.locked[ju]) {
                    fixed += sigma * s.obstacles[ju].repulsion * psi;
                } else {
                    row.index.push_back(cols.pp[ju]);
                    row.value.push_back(sigma * psi);
                    row.index.push_back(cols.pm[ju]);
                    row.value.push_back(-sigma * psi);
                }
            }
            if (!sane) continue;
            row.index.push_back(lp.addColumn(f.reach[c] ? 1.0 : 0.2, 0.0, kInf));
            row.value.push_back(1.0);
            row.lo = marginScale * std::min(1.0, f.dBar[c] / 6.0) - fixed;
            row.hi = kInf;
            lp.rows.push_back(std::move(row));
            ++samples;
        }
    }
    return lp;
}

// The scenario the LP's solution describes: aux rows for d with its c, every unlocked P (each keeps a real,
// if weak, pole), n points per link.
Scenario candidateFrom(const Scenario& s, const Vec& d, const LpSolution& sol, const LpColumns& cols,
                       const Fit& f, int n, const Run& run, double& pmax) {
    Scenario cand = s;
    const int m = static_cast<int>(s.obstacles.size());
    const double c = sol.x[static_cast<size_t>(cols.c)];
    pmax = 0;
    for (int j = 0; j < m; ++j) {
        const auto ju = static_cast<size_t>(j);
        if (run.locked[ju]) continue;
        const double P = sol.x[static_cast<size_t>(cols.pp[ju])] - sol.x[static_cast<size_t>(cols.pm[ju])];
        cand.obstacles[ju].repulsion = P;
        pmax = std::max(pmax, std::abs(P));
    }
    for (int j = 0; j < m; ++j) {
        auto& P = cand.obstacles[static_cast<size_t>(j)].repulsion;
        if (!run.locked[static_cast<size_t>(j)] && std::abs(P) < 1e-9 * std::max(pmax, 1e-12))
            P = (f.vote[static_cast<size_t>(j)] < 0 ? -1.0 : 1.0) * 1e-6 * std::max(pmax, 1e-9);
    }
    cand.planner.aux = auxForDirection(d, c);
    cand.planner.pointsPerLink.assign(static_cast<size_t>(s.dof()), n);
    cand.planner.maxSteps = run.o.maxTrackSteps;
    cand.planner.firstCrossing = false;
    return cand;
}

// A candidate's plan: its verification may use 200 000 swept distance checks (Case 3-tuned needs 2 117;
// a path that nearly touches an obstacle can need billions, and is of no use anyway).
PlanOverrides candidateOverrides() {
    PlanOverrides po;
    po.verifyBudget = 200'000;
    po.verifyFailed = false;
    return po;
}

// A candidate whose curve reached the goal but grazes an obstacle: strengthen that pole, keeping its sign
// (flipping it loses the branch: the sign came from the side its cells lie on).
PlanResult repairGraze(Scenario& cand, PlanResult pr, double pmax, Run& run) {
    if (pr.status != Status::Unsafe || !pr.verify.firstCollision) return pr;
    const int j = pr.verify.firstCollision->obstacle;
    if (j < 0 || run.locked[static_cast<size_t>(j)]) return pr;
    auto& P = cand.obstacles[static_cast<size_t>(j)].repulsion;
    const double P0 = P;
    const double base = std::abs(P0) > 1e-3 * pmax ? P0 : (P0 < 0 ? -0.05 : 0.05) * std::max(pmax, 1e-9);
    for (double f : {1.6, 2.5, 4.0, 6.4}) {
        if (run.pieceExpired()) break;
        P = f * base;
        ++run.res.counts.candidatesTracked;
        PlanResult tr = plan(cand, candidateOverrides(), [&] { return run.pieceExpired(); });
        run.log("    " + cand.obstacles[static_cast<size_t>(j)].name + " P = " + fmt(P) + ": " +
                statusName(tr.status) + " (" + tr.reason + ")");
        if (tr.ok()) return tr;
        if (tr.status != Status::Unsafe) break;  // the branch is lost: stronger will not help
        pr = std::move(tr);
    }
    P = P0;
    return pr;
}

// Every candidate one connected plane offers: for each LP variant (the obstacles the LP sees as they are,
// then inflated by two cells, then a doubled margin) and each point count, the LP's fit is tracked and
// verified, and a graze repaired. The first verified candidate wins.
std::optional<std::pair<Scenario, PlanResult>> fitPlane(const Scenario& s, const PlaneRaster& r, const Vec& d,
                                                        int plane, Run& run) {
    struct Variant {
        int grow;
        double marginScale;
        const char* name;
    };
    // (A doubled LP margin was tried as a third variant: on Case 3 it never verified where these two failed,
    // and each of its LP solves costs 0.1-0.7 s.)
    const Variant variants[] = {{0, 1.0, "plain"}, {2, 1.0, "obstacles inflated"}};
    for (const Variant& var : variants) {
        if (run.pieceExpired()) break;
        const std::vector<char> walls = planeWalls(r, var.grow);
        Fit f;
        if (!channelAndTarget(r, walls, f)) continue;
        sides(r, static_cast<int>(s.obstacles.size()), f);
        if (run.o.reportPlanes) {  // the target path in plane coordinates, for the studio's view
            run.res.counts.channel = std::make_shared<const std::vector<char>>(f.reach);
            run.res.counts.targetPath.clear();
            for (const auto& [ci, ck] : f.poly)
                run.res.counts.targetPath.emplace_back(r.s(0) + r.ds * ci, r.l0 + r.dl * ck);
            run.report("target path found; fitting repulsion");
        }
        for (int n : run.o.pointCandidates) {
            if (run.pieceExpired()) break;
            LpColumns cols;
            int samples = 0;
            LinearProgram lp = buildLp(s, r, d, f, n, var.marginScale, run, cols, samples);
            lp.timeLimitSeconds = std::max(0.01, std::min(run.o.budgetSeconds, run.deadline) - run.elapsed());
            const double tl = run.elapsed();
            const LpSolution sol = run.solver->solve(lp);
            const double lpSeconds = run.elapsed() - tl;
            const std::string tag =
                "  plane " + std::to_string(plane) + " (" + var.name + "), n = " + std::to_string(n);
            if (!sol.optimal) {
                run.log(tag + ": LP failed (" + sol.message + ")");
                continue;
            }
            double pmax = 0;
            Scenario cand = candidateFrom(s, d, sol, cols, f, n, run, pmax);
            ++run.res.counts.candidatesTracked;
            run.report("tracking a candidate");
            const double tp = run.elapsed();
            PlanResult pr = plan(cand, candidateOverrides(), [&] { return run.pieceExpired(); });
            run.log(tag + ", " + std::to_string(samples) + " LP rows (" + fmt(lpSeconds) + " s), plan " +
                    fmt(run.elapsed() - tp) + " s, c = " + fmt(sol.x[static_cast<size_t>(cols.c)]) + ": " +
                    statusName(pr.status) + " (" + pr.reason + ")");
            pr = repairGraze(cand, std::move(pr), pmax, run);
            if (pr.ok()) {
                cand.planner.maxSteps = std::max(s.planner.maxSteps, pr.totals.steps * 2);
                return std::make_pair(std::move(cand), std::move(pr));
            }
        }
    }
    return std::nullopt;
}

// Screens one direction and, when its plane connects start and goal, fills its raster and fits it.
std::optional<std::pair<Scenario, PlanResult>> tryDirection(const Scenario& s, const Vec& d, Run& run) {
    const int plane = run.res.counts.planesTried++;
    PlaneRaster r;
    const double t0 = run.elapsed();
    const bool connected = screenPlane(s, s.start, s.goal, d, run.o, r, [&] { return run.pieceExpired(); });
    int cells = 0;
    for (char k : r.known) cells += k;
    run.res.counts.cellsEvaluated += cells;
    run.log("plane " + std::to_string(plane) + (connected ? " connects" : " does not connect") + ": " +
            std::to_string(cells) + " of " + std::to_string(r.ns * r.nl) + " cells screened in " +
            fmt(run.elapsed() - t0) + " s");
    run.res.counts.plane = plane;
    run.res.counts.direction = d;
    run.res.counts.planeStart = s.start;
    run.res.counts.planeGoal = s.goal;
    run.res.counts.connected = connected;
    run.res.counts.channel.reset();
    run.res.counts.targetPath.clear();
    if (!connected) {
        if (run.o.reportPlanes) run.res.counts.raster = std::make_shared<const PlaneRaster>(r);
        if (run.o.reportPlanes || plane % 16 == 0) run.report("screening planes");
        return std::nullopt;
    }
    ++run.res.counts.planesConnected;
    const double tf = run.elapsed();
    if (!completeForFit(s, s.start, s.goal, d, run.o, r, [&] { return run.pieceExpired(); }))
        return std::nullopt;
    int more = -cells;
    for (char k : r.known) more += k;
    run.res.counts.cellsEvaluated += more;
    run.log("  its channel and the LP's samples: " + std::to_string(more) + " more cells in " +
            fmt(run.elapsed() - tf) + " s");
    if (run.o.reportPlanes) run.res.counts.raster = std::make_shared<const PlaneRaster>(r);
    run.report("plane connects; fitting repulsion");
    return fitPlane(s, r, d, plane, run);
}

// A unit direction orthogonal to the unit e.
std::optional<Vec> orthogonalUnit(Vec d, const Vec& e) {
    d -= e * e.dot(d);
    if (!(d.norm() > 1e-9)) return std::nullopt;
    return Vec(d.normalized());
}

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

// A piece of a segment: start -> goal with the settings that plan it to a verified path.
struct Piece {
    Scenario tuned;  // the piece as a scenario of its own (no via poses), with its tuned settings
    PlanResult plan;
};

SegmentSettings settingsOf(const Scenario& t) {
    SegmentSettings g;
    g.aux = t.planner.aux ? *t.planner.aux : effectiveAux(t);
    for (const auto& ob : t.obstacles) g.repulsion.push_back(ob.repulsion);
    g.pointsPerLink = t.planner.pointsPerLink;
    return g;
}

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
    PlanResult pr = plan(cand, {}, [&] { return run.expired(); });
    run.log("  straight line with weak poles: " + std::string(statusName(pr.status)) + " (" + pr.reason +
            ")");
    if (!pr.ok()) return std::nullopt;
    return Piece{std::move(cand), std::move(pr)};
}

// Tunes seg (start -> goal) along its guide path: its planes first; when none serves and the guide has an
// interior vertex, split there (the vertex farthest from the best plane) and tune both halves.
bool tunePiece(const Scenario& seg, const std::vector<Vec>& guide, std::uint64_t seed, Run& run,
               std::vector<Piece>& out) {
    const bool splittable = run.o.insertVias && guide.size() >= 3 && run.res.viasInserted < run.o.maxVias;
    const double outer = run.deadline;
    int maxPlanes = -1;
    if (splittable) {  // a share of what is left, and a few planes: the halves are easier
        const double left = std::min(run.o.budgetSeconds, outer) - run.elapsed();
        run.deadline = std::min(outer, run.elapsed() + 0.35 * left);
        maxPlanes = run.o.guidePerturbations + 2 + run.o.randomPlanesBeforeSplit;
    }
    auto hit = searchPlanes(seg, guide, seed, maxPlanes, run);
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
    const std::vector<Vec> g1(guide.begin(), guide.begin() + k + 1), g2(guide.begin() + k, guide.end());
    return tunePiece(subSegment(seg, seg.start, w), g1, 2 * seed + 1, run, out) &&
           tunePiece(subSegment(seg, w, seg.goal), g2, 2 * seed + 2, run, out);
}

// The guide path of one segment (OMPL RRTConnect, seeded), planned on a second thread while the caller
// searches: start() launches it, get() waits for it (ending it early when the run is cancelled or out of
// time) and records it in the run. The planner thread reads only its own copy of the segment and a flag.
class GuideJob {
public:
    GuideJob(const Scenario& seg, std::uint64_t seed, Run& run) : m_seg(seg), m_run(run) {
        if (!run.o.useGuide) return;
        GuideOptions go;
        const double left = std::min(run.o.budgetSeconds, run.deadline) - run.elapsed();
        const double want =
            run.o.guideSeconds > 0 ? run.o.guideSeconds : std::min(6.0, run.o.budgetSeconds / 4);
        go.seconds = std::max(0.01, std::min(want, 0.9 * left));
        go.seed = static_cast<std::uint32_t>(seed % 0x7fffffffu) + 1u;
        go.stop = [this] { return m_stop.load(); };
        go.planner = run.o.guidePlanner;
        m_planner = go.planner;
        m_future = std::async(std::launch::async, [go, this] { return guidePath(m_seg, go); });
    }
    ~GuideJob() {
        m_stop = true;
        if (m_future.valid()) m_future.wait();
    }
    GuideJob(const GuideJob&) = delete;
    GuideJob& operator=(const GuideJob&) = delete;
    void cancel() { m_stop = true; }
    std::vector<Vec> get() {
        if (!m_future.valid()) return {};
        m_run.report("waiting for the guide path");
        while (m_future.wait_for(std::chrono::milliseconds(10)) != std::future_status::ready) {
            if (m_run.expired()) m_stop = true;
        }
        const Guide g = m_future.get();
        m_run.res.guideSeconds += g.seconds;
        if (!g.found) {
            m_run.log("no guide path: " + g.reason);
            return {};
        }
        m_run.res.guideFound = true;
        if (!m_run.res.guide.empty()) m_run.res.guide.pop_back();  // the shared waypoint
        m_run.res.guide.insert(m_run.res.guide.end(), g.vertices.begin(), g.vertices.end());
        m_run.res.counts.guide = std::make_shared<const std::vector<Vec>>(m_run.res.guide);
        m_run.log("guide path (" + m_planner + "): " + std::to_string(g.vertices.size()) + " vertices in " +
                  fmt(g.seconds) + " s");
        m_run.report("guide path found");
        return g.vertices;
    }

private:
    const Scenario m_seg;
    Run& m_run;
    std::string m_planner;
    std::atomic<bool> m_stop{false};
    std::future<Guide> m_future;
};

// One segment: the default plane and a few random planes while the guide path is planned beside them; then
// the planes the guide proposes, random ones, and via poses (tunePiece).
bool tuneSegment(const Scenario& seg, std::uint64_t seed, Run& run, std::vector<Piece>& out) {
    GuideJob guide(seg, seed, run);
    if (auto hit = searchPlanes(seg, {}, seed, run.o.planesBeforeGuide, run)) {
        guide.cancel();
        out.push_back(Piece{std::move(hit->first), std::move(hit->second)});
        return true;
    }
    if (run.pieceExpired()) return false;
    const std::vector<Vec> g = guide.get();
    return tunePiece(seg, g, seed ^ 0x9E3779B97F4A7C15ULL, run, out);
}

// Logs whether the straight joint-space line start -> goal is free: it tells how hard the problem is.
void logStraightLine(const Scenario& s, Run& run) {
    const Vec delta = s.start - s.goal;
    std::vector<Vec> line;
    const int n = std::max(2, static_cast<int>(std::ceil(delta.lpNorm<Eigen::Infinity>() / 0.02)) + 1);
    for (int i = 0; i < n; ++i)
        line.push_back(s.start + (s.goal - s.start) * (static_cast<double>(i) / (n - 1)));
    VerifyOptions vo;
    vo.margin = s.planner.safetyMargin;
    const VerifyResult vr = verifyPath(s.arm, s.obstacles, line, &s.start, &s.goal, vo);
    run.log(vr.collisionFree ? "the straight joint-space line is collision-free"
                             : (vr.firstCollision ? "the straight joint-space line collides: "
                                                  : "the straight joint-space line is not certified: ") +
                                   vr.reason);
}

// A segment that already plans to a verified path with its own settings keeps them.
std::optional<Piece> ownSettings(const Scenario& seg, Run& run) {
    Scenario probe = seg;
    probe.planner.maxSteps = std::min(probe.planner.maxSteps, run.o.maxTrackSteps);
    PlanResult pr = plan(probe, {}, [&] { return run.expired(); });
    run.log(pr.ok() ? "plans with its current settings (" + pr.reason + ")"
                    : "its current settings fail (" + std::string(statusName(pr.status)) + "); tuning it");
    if (!pr.ok()) return std::nullopt;
    return Piece{seg, std::move(pr)};
}

// The tuned scenario from its pieces: one piece = the scenario's own settings (format version 1 stays
// version 1); more = the piece boundaries as via poses with per-segment settings (version 2), the
// scenario-wide values set to the first segment's.
Scenario assemble(const Scenario& s, const std::vector<Piece>& pieces) {
    Scenario t = s;
    for (const Piece& p : pieces) t.planner.maxSteps = std::max(t.planner.maxSteps, p.tuned.planner.maxSteps);
    const Scenario& first = pieces.front().tuned;
    t.planner.aux = first.planner.aux ? *first.planner.aux : effectiveAux(first);
    t.planner.pointsPerLink = first.planner.pointsPerLink;
    for (size_t j = 0; j < t.obstacles.size(); ++j) t.obstacles[j].repulsion = first.obstacles[j].repulsion;
    t.segments.clear();
    if (pieces.size() == 1 && s.segmentCount() == 1) return t;
    t.via.clear();
    for (size_t i = 0; i + 1 < pieces.size(); ++i) t.via.push_back(pieces[i].tuned.goal);
    for (const Piece& p : pieces) t.segments.push_back(settingsOf(p.tuned));
    return t;
}

TuneResult finish(Run& run, bool ok, const std::string& why) {
    std::ostringstream s;
    s << (ok ? "" : (run.cancelled() ? "cancelled" : "no verified setting found"))
      << (ok ? "tuned in " : " after ") << run.elapsed() << " s: " << run.res.counts.planesTried
      << " planes screened, " << run.res.counts.planesConnected << " connected, "
      << run.res.counts.candidatesTracked << " candidates tracked, " << run.res.viasInserted
      << " via poses inserted";
    if (!why.empty()) s << "; " << why;
    run.res.ok = ok;
    run.res.reason = s.str();
    run.report(ok ? "done" : "failed");
    return std::move(run.res);
}

}  // namespace

TuneResult autoTune(const Scenario& s, const TuneOptions& o, const StopFn& stop,
                    const TuneProgressFn& progress) {
    Run run(o, stop, progress, static_cast<int>(s.obstacles.size()));
    if (auto issue = validateScenario(s)) {
        run.res.reason = "the scenario does not validate: " + issue->text();
        return std::move(run.res);
    }
    if (s.dof() < 2) {
        run.res.reason = "needs at least 2 links";
        return std::move(run.res);
    }
    logStraightLine(s, run);
    const int nseg = s.segmentCount();
    std::vector<Piece> pieces;
    for (int k = 0; k < nseg; ++k) {
        const std::string tag =
            nseg > 1 ? "segment " + std::to_string(k + 1) + " of " + std::to_string(nseg) : "";
        const size_t firstLog = run.res.log.size();
        // Each segment gets an equal share of what is left of the budget.
        run.deadline = run.elapsed() + std::max(0.0, (o.budgetSeconds - run.elapsed()) / (nseg - k));
        const Scenario seg = segmentScenario(s, k);
        const bool zeroLength = (seg.start - seg.goal).norm() == 0;
        std::optional<Piece> own;
        if (nseg > 1 || o.keepWorkingSettings || zeroLength) own = ownSettings(seg, run);
        bool ok = own.has_value();
        if (own) pieces.push_back(std::move(*own));
        if (!ok && !zeroLength && !run.expired()) {
            ok = tuneSegment(seg, o.seed + static_cast<std::uint64_t>(k), run, pieces);
        }
        if (!tag.empty()) {
            for (size_t i = firstLog; i < run.res.log.size(); ++i)
                run.res.log[i] = tag + ": " + run.res.log[i];
        }
        if (!ok) return finish(run, false, tag.empty() ? "" : "for " + tag);
    }
    run.deadline = kInf;
    Scenario tuned = assemble(s, pieces);
    PlanResult pr = plan(tuned, {}, [&] { return run.cancelled(); });
    if (!pr.ok()) return finish(run, false, "every segment tuned, but the joined plan fails: " + pr.reason);
    std::ostringstream why;
    why << pr.totals.steps << " spheres, min clearance " << pr.verify.minClearance.clearance;
    run.res.scenario = std::move(tuned);
    run.res.plan = std::move(pr);
    return finish(run, true, why.str());
}

TuneResult tuneSegments(const Scenario& s, const TuneOptions& o, const StopFn& stop,
                        const TuneProgressFn& progress) {
    return autoTune(s, o, stop, progress);
}

TuneResult autoTuneSplit(const Scenario& s, const TuneOptions& o, const StopFn& stop,
                         const TuneProgressFn& progress) {
    TuneOptions so = o;
    so.insertVias = true;
    return autoTune(s, so, stop, progress);
}

std::optional<Vec> splitPose(const Scenario& s, const Vec& start, const Vec& goal, const TuneOptions& o,
                             const StopFn& stop) {
    const Vec delta = start - goal;
    if (delta.norm() == 0 || start.size() < 2) return std::nullopt;
    const Vec e = delta.normalized();
    std::mt19937_64 rng(o.seed ^ 0xA5A5A5A5ULL);
    std::normal_distribution<double> gauss;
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
        const ClearanceAt cl = configurationClearance(s.arm, s.obstacles, w, s.planner.safetyMargin);
        if (cl.link < 0 || cl.clearance > 0) return w;
    }
    return std::nullopt;
}

}  // namespace hppm::tune
