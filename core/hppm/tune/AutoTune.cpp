#include "hppm/tune/AutoTune.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>
#include <random>
#include <sstream>

namespace hppm::tune {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using Clock = std::chrono::steady_clock;

// Exact "within the margin" test of one configuration; cheap bounding boxes first.
int blockingObstacle(const Arm& arm, const std::vector<Obstacle>& obs, double margin, const Vec& w,
                     std::vector<Vec2>& bases, std::vector<Vec2>& tips) {
    arm.linkEnds(w, bases, tips);
    for (int t = 0; t < arm.size(); ++t) {
        const Vec2& a = bases[static_cast<size_t>(t)];
        const Vec2& b = tips[static_cast<size_t>(t)];
        const Vec2 lo = a.cwiseMin(b), hi = a.cwiseMax(b);
        for (size_t j = 0; j < obs.size(); ++j) {
            const Obstacle& o = obs[j];
            const Vec2 h = halfExtents(o) + Vec2::Constant(margin);
            if (lo.x() > o.center.x() + h.x() || hi.x() < o.center.x() - h.x() ||
                lo.y() > o.center.y() + h.y() || hi.y() < o.center.y() - h.y()) {
                continue;  // the segment's box misses the inflated obstacle's box
            }
            const SegmentDistance d = segmentDistance(o, a, b);
            if (d.intersects || d.lower <= margin) return static_cast<int>(j);  // ambiguous counts as blocked
        }
    }
    return -1;
}

// Per-obstacle singular sums W_j(w) = sum over links and points of 1 / C_j (unit repulsion).
void perObstacleField(const Arm& arm, const std::vector<ImplicitObstacle>& io, const std::vector<int>& n,
                      const Vec& w, std::vector<Vec2>& bases, std::vector<Vec2>& tips,
                      std::vector<double>& out) {
    arm.linkEnds(w, bases, tips);
    out.assign(io.size(), 0.0);
    for (int t = 0; t < arm.size(); ++t) {
        const Vec2& a = bases[static_cast<size_t>(t)];
        const Vec2 dv = tips[static_cast<size_t>(t)] - a;
        const int nt = n[static_cast<size_t>(t)];
        for (int k = 1; k <= nt; ++k) {
            const Vec2 p = a + (static_cast<double>(k) / nt) * dv;
            for (size_t j = 0; j < io.size(); ++j) out[j] += 1.0 / io[j].value(p.x(), p.y());
        }
    }
}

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
        const int i = c % ns, k = c / ns;
        const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        for (const auto& d : nb) {
            const int ii = i + d[0], kk = k + d[1];
            if (ii < 0 || kk < 0 || ii >= ns || kk >= nl) continue;
            const auto cc = static_cast<size_t>(kk * ns + ii);
            if (dist[cc] < 0 && passable[cc]) {
                dist[cc] = dist[static_cast<size_t>(c)] + 1;
                q.push(static_cast<int>(cc));
            }
        }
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

}  // namespace

PlaneRaster rasterizePlane(const Scenario& s, const Vec& start, const Vec& goal, const Vec& d,
                           const TuneOptions& o, const StopFn& stop) {
    PlaneRaster r;
    // Cells of about 0.04 rad of joint motion in both directions, so that narrow channels survive.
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
    std::vector<Vec2> bases, tips;
    const Vec toStart = start - goal;
    Vec w(start.size());
    for (int k = 0; k < r.nl; ++k) {
        if (stop && stop()) return r;
        const double lam = r.lambda(k);
        for (int i = 0; i < r.ns; ++i) {
            w = goal + (1.0 - lam) * toStart + r.s(i) * d;
            const int j = blockingObstacle(s.arm, s.obstacles, s.planner.safetyMargin, w, bases, tips);
            r.blocked[static_cast<size_t>(k * r.ns + i)] = j >= 0;
            r.owner[static_cast<size_t>(k * r.ns + i)] = j;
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
        const int i = c % r.ns, k = c / r.ns;
        const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        for (const auto& d : nb) {
            const int ii = i + d[0], kk = k + d[1];
            if (ii < 0 || kk < 0 || ii >= r.ns || kk >= r.nl) continue;
            const int cc = kk * r.ns + ii;
            if (dist[static_cast<size_t>(cc)] == dist[static_cast<size_t>(c)] - 1) {
                c = cc;
                break;
            }
        }
        path.push_back(c);
    }
    return path;
}

namespace {

// The search for one segment (start -> goal, no via poses): planes, aux rows, LP repulsion, point counts.
TuneResult tuneSingle(const Scenario& input, const TuneOptions& o, const StopFn& stop,
                      const TuneProgressFn& progress) {
    const auto t0 = Clock::now();
    TuneResult res;
    auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
    auto expired = [&] { return (stop && stop()) || elapsed() > o.budgetSeconds; };
    auto report = [&](const std::string& stage) {
        res.counts.stage = stage;
        res.counts.seconds = elapsed();
        if (progress) progress(res.counts);
    };
    auto logLine = [&](const std::string& l) { res.log.push_back(l); };

    if (auto issue = validateScenario(input)) {
        res.reason = "the scenario does not validate: " + issue->text();
        return res;
    }
    const Scenario& s = input;
    const int v = s.dof();
    const int m = static_cast<int>(s.obstacles.size());
    const Vec delta = s.start - s.goal;
    if (v < 2 || delta.norm() == 0) {
        res.reason = "needs at least 2 links and start != goal";
        return res;
    }
    const Vec e = delta.normalized();
    auto solver = makeGlpkSolver();
    std::mt19937_64 rng(o.seed);
    std::normal_distribution<double> gauss;

    // 1. The straight joint-space line: logged, since it tells how hard the problem is.
    {
        std::vector<Vec> line;
        const int n = std::max(2, static_cast<int>(std::ceil(delta.lpNorm<Eigen::Infinity>() / 0.02)) + 1);
        for (int i = 0; i < n; ++i)
            line.push_back(s.start + (s.goal - s.start) * (static_cast<double>(i) / (n - 1)));
        VerifyOptions vo;
        vo.margin = s.planner.safetyMargin;
        const VerifyResult vr = verifyPath(s.arm, s.obstacles, line, &s.start, &s.goal, vo);
        logLine(vr.collisionFree ? "the straight joint-space line is collision-free"
                                 : (vr.firstCollision ? "the straight joint-space line collides: "
                                                      : "the straight joint-space line is not certified: ") +
                                       vr.reason);
    }

    std::vector<Vec2> bases, tips;
    std::vector<double> Wj, Wgoal, Wstart;
    std::vector<bool> locked = o.lockRepulsion;
    locked.resize(static_cast<size_t>(m), false);

    for (int plane = 0; plane < o.maxPlanes; ++plane) {
        if (expired()) break;
        // 2. A random unit direction orthogonal to start - goal.
        Vec d(v);
        for (int i = 0; i < v; ++i) d[i] = gauss(rng);
        d -= e * e.dot(d);
        if (d.norm() < 1e-9) continue;
        d.normalize();
        ++res.counts.planesTried;
        const PlaneRaster r = rasterizePlane(s, s.start, s.goal, d, o, [&] { return expired(); });
        if (expired()) break;
        res.counts.plane = plane;  // what the progress now refers to
        res.counts.direction = d;
        res.counts.connected = false;
        res.counts.channel.reset();
        res.counts.targetPath.clear();
        if (o.reportPlanes) res.counts.raster = std::make_shared<const PlaneRaster>(r);
        // Only lambda in [0, lambda_max] is usable, and the path must not cross the line above the goal.
        std::vector<char> walls = r.blocked;
        const int i0 = (r.ns - 1) / 2;
        const int kStart = r.startCell / r.ns, kGoal = r.goalCell / r.ns;
        for (int k = 0; k < r.nl; ++k) {
            for (int i = 0; i < r.ns; ++i) {
                if (k < kStart || (i == i0 && k > kGoal)) walls[static_cast<size_t>(k * r.ns + i)] = 1;
            }
        }
        if (walls[static_cast<size_t>(r.startCell)] || walls[static_cast<size_t>(r.goalCell)]) continue;
        PlaneRaster cut = r;
        cut.blocked = walls;
        const std::vector<char> reach = floodFill(cut);
        if (reach.empty() || !reach[static_cast<size_t>(r.goalCell)]) {
            if (o.reportPlanes || plane % 16 == 0) report("screening planes");
            continue;
        }
        ++res.counts.planesConnected;
        res.counts.connected = true;
        if (o.reportPlanes) res.counts.channel = std::make_shared<const std::vector<char>>(reach);
        report("plane connects; fitting repulsion");
        logLine("plane " + std::to_string(plane) + " connects start and goal");

        // 3. Target path through the channel, smoothed, extended down from the start and up from the goal.
        const std::vector<int> cells = channelPath(cut, walls);
        if (cells.size() < 2) continue;
        std::vector<std::pair<double, double>> poly;
        poly.emplace_back(i0, 0);
        for (int c : cells) poly.emplace_back(c % r.ns, c / r.ns);
        for (int it = 0; it < 8; ++it) {  // light smoothing that stays in free cells
            for (size_t p = 2; p + 1 < poly.size(); ++p) {
                const double si = (poly[p - 1].first + poly[p].first * 2 + poly[p + 1].first) / 4;
                const double sk = (poly[p - 1].second + poly[p].second * 2 + poly[p + 1].second) / 4;
                const int ci = static_cast<int>(std::lround(sk)) * r.ns + static_cast<int>(std::lround(si));
                if (!walls[static_cast<size_t>(ci)]) poly[p] = {si, sk};
            }
        }
        poly.emplace_back(i0, r.nl - 1);
        if (o.reportPlanes) {  // the target path in plane coordinates, for the studio's view
            for (const auto& [ci, ck] : poly)
                res.counts.targetPath.emplace_back(r.s0 + r.ds * ci, r.l0 + r.dl * ck);
            report("target path found; fitting repulsion");
        }
        std::vector<char> barrier(r.blocked.size(), 0);
        markPolyline(poly, r, barrier);
        // Sides: flood from the left edge without crossing the barrier; the rest is the right side.
        std::vector<char> left(r.blocked.size(), 0);
        {
            std::vector<int> seeds;
            std::vector<char> open(barrier.size());
            for (size_t c = 0; c < open.size(); ++c) open[c] = !barrier[c];
            for (int k = 0; k < r.nl; ++k) {
                if (open[static_cast<size_t>(k * r.ns)]) seeds.push_back(k * r.ns);
            }
            const std::vector<int> reached = bfs(r.ns, r.nl, seeds, open);
            for (size_t c = 0; c < reached.size(); ++c) left[c] = reached[c] >= 0;
        }
        const std::vector<int> dBar = distanceToWalls(r, barrier);
        // Sign each obstacle should have: g > 0 on the right, so a pole on the right wants P > 0.
        std::vector<int> vote(static_cast<size_t>(m), 0);
        for (size_t c = 0; c < r.blocked.size(); ++c) {
            if (r.owner[c] >= 0 && !barrier[c]) vote[static_cast<size_t>(r.owner[c])] += left[c] ? -1 : 1;
        }

        for (int n : o.pointCandidates) {
            if (expired()) break;
            const std::vector<int> npts(static_cast<size_t>(v), n);
            std::vector<ImplicitObstacle> io;
            for (const auto& ob : s.obstacles)
                io.push_back(ImplicitObstacle::from(ob, s.planner.safetyMargin));
            perObstacleField(s.arm, io, npts, s.goal, bases, tips, Wgoal);
            perObstacleField(s.arm, io, npts, s.start, bases, tips, Wstart);

            // 4. The linear program in (c, P+, P-, slack): sigma_i * g_i + xi_i >= margin_i.
            LinearProgram lp;
            const int cc = lp.addColumn(0.0, 1e-6, kInf);
            std::vector<int> pp(static_cast<size_t>(m)), pm(static_cast<size_t>(m));
            const double mu = 1e-3;
            for (int j = 0; j < m; ++j) {
                if (locked[static_cast<size_t>(j)]) {
                    pp[static_cast<size_t>(j)] = pm[static_cast<size_t>(j)] = -1;
                    continue;
                }
                const int sv = vote[static_cast<size_t>(j)];
                pp[static_cast<size_t>(j)] = lp.addColumn(mu, 0.0, sv < 0 ? 0.0 : kInf);
                pm[static_cast<size_t>(j)] = lp.addColumn(mu, 0.0, sv > 0 ? 0.0 : kInf);
            }
            int samples = 0;
            int stride = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(r.ns) * (r.nl - kStart) /
                                                                std::max(o.lpSamples, 100))));
            while (o.lpMaxRows > 0 &&
                   ((r.ns + stride - 1) / stride) * ((r.nl - kStart + stride - 1) / stride) > o.lpMaxRows) {
                ++stride;
            }
            for (int k = kStart; k < r.nl; k += stride) {
                for (int i = 0; i < r.ns; i += stride) {
                    const size_t c = static_cast<size_t>(k * r.ns + i);
                    if (r.blocked[c] || barrier[c]) continue;
                    const double lam = r.lambda(k), sc = r.s(i);
                    const Vec w = s.goal + (1.0 - lam) * delta + sc * d;
                    perObstacleField(s.arm, io, npts, w, bases, tips, Wj);
                    const double sigma = left[c] ? -1.0 : 1.0;
                    LinearProgram::Row row;
                    row.index.push_back(cc);
                    row.value.push_back(sigma * sc);
                    double fixed = 0;
                    bool sane = true;
                    for (int j = 0; j < m; ++j) {
                        const auto ju = static_cast<size_t>(j);
                        const double psi = Wj[ju] - Wgoal[ju] - (1.0 - lam) * (Wstart[ju] - Wgoal[ju]);
                        if (!std::isfinite(psi) || std::abs(psi) > 1e12) sane = false;
                        if (locked[ju]) {
                            fixed += sigma * s.obstacles[ju].repulsion * psi;
                        } else {
                            row.index.push_back(pp[ju]);
                            row.value.push_back(sigma * psi);
                            row.index.push_back(pm[ju]);
                            row.value.push_back(-sigma * psi);
                        }
                    }
                    if (!sane) continue;
                    const double weight = reach[c] ? 1.0 : 0.2;
                    const int xi = lp.addColumn(weight, 0.0, kInf);
                    row.index.push_back(xi);
                    row.value.push_back(1.0);
                    row.lo = std::min(1.0, dBar[c] / 6.0) - fixed;
                    row.hi = kInf;
                    lp.rows.push_back(std::move(row));
                    ++samples;
                }
            }
            lp.timeLimitSeconds = std::max(0.01, o.budgetSeconds - elapsed());
            const LpSolution sol = solver->solve(lp);
            if (!sol.optimal) {
                logLine("  n = " + std::to_string(n) + ": LP failed (" + sol.message + ")");
                continue;
            }
            Scenario cand = s;
            const double c = sol.x[static_cast<size_t>(cc)];
            double pmax = 0;
            for (int j = 0; j < m; ++j) {
                if (locked[static_cast<size_t>(j)]) continue;
                const double P = sol.x[static_cast<size_t>(pp[static_cast<size_t>(j)])] -
                                 sol.x[static_cast<size_t>(pm[static_cast<size_t>(j)])];
                cand.obstacles[static_cast<size_t>(j)].repulsion = P;
                pmax = std::max(pmax, std::abs(P));
            }
            for (int j = 0; j < m; ++j) {  // every obstacle keeps a real (if weak) pole
                auto& P = cand.obstacles[static_cast<size_t>(j)].repulsion;
                if (!locked[static_cast<size_t>(j)] && std::abs(P) < 1e-9 * std::max(pmax, 1e-12)) {
                    P = (vote[static_cast<size_t>(j)] < 0 ? -1.0 : 1.0) * 1e-6 * std::max(pmax, 1e-9);
                }
            }
            cand.planner.aux = auxForDirection(d, c);
            cand.planner.pointsPerLink = npts;
            cand.planner.maxSteps = o.maxTrackSteps;
            cand.planner.firstCrossing = false;
            ++res.counts.candidatesTracked;
            report("tracking a candidate");
            PlanResult pr = plan(cand, {}, [&] { return expired(); });
            logLine("  n = " + std::to_string(n) + ", " + std::to_string(samples) +
                    " LP rows, c = " + fmt(c) + ": " + statusName(pr.status) + " (" + pr.reason + ")");
            // Local repair: the curve reached the goal but a link grazes an obstacle. Strengthen that pole a
            // few times; if that breaks the branch, try the opposite sign (the vote can be wrong for an
            // object the arm wraps around, like case 3's C1).
            if (pr.status == Status::Unsafe && pr.verify.firstCollision) {
                const int j = pr.verify.firstCollision->obstacle;
                if (j >= 0 && !locked[static_cast<size_t>(j)]) {
                    const double P0 = cand.obstacles[static_cast<size_t>(j)].repulsion;
                    const double base =
                        std::abs(P0) > 1e-3 * pmax ? P0 : (P0 < 0 ? -0.05 : 0.05) * std::max(pmax, 1e-9);
                    const double tries[] = {1.6, 2.5, 4.0, -1.0, -1.6, -2.5};
                    for (double f : tries) {
                        if (expired()) break;
                        cand.obstacles[static_cast<size_t>(j)].repulsion = f * base;
                        ++res.counts.candidatesTracked;
                        PlanResult tr = plan(cand, {}, [&] { return expired(); });
                        logLine("    " + s.obstacles[static_cast<size_t>(j)].name + " P = " + fmt(f * base) +
                                ": " + statusName(tr.status) + " (" + tr.reason + ")");
                        const bool better = tr.ok() || tr.status == Status::Unsafe;
                        if (better) pr = std::move(tr);
                        if (pr.ok()) break;
                    }
                    if (!pr.ok()) cand.obstacles[static_cast<size_t>(j)].repulsion = P0;
                }
            }
            if (pr.ok()) {
                cand.planner.maxSteps = std::max(s.planner.maxSteps, pr.totals.steps * 2);
                res.ok = true;
                res.scenario = cand;
                res.plan = std::move(pr);
                std::ostringstream why;
                why << "tuned in " << elapsed() << " s: plane " << plane << " of " << res.counts.planesTried
                    << " screened (" << res.counts.planesConnected << " connected), n = " << n << ", "
                    << res.plan.totals.steps << " spheres, min clearance "
                    << res.plan.verify.minClearance.clearance;
                res.reason = why.str();
                report("done");
                return res;
            }
        }
    }
    std::ostringstream why;
    why << (stop && stop() ? "cancelled" : "no verified setting found") << " after " << elapsed()
        << " s: " << res.counts.planesTried << " planes screened, " << res.counts.planesConnected
        << " connected, " << res.counts.candidatesTracked << " candidates tracked";
    res.reason = why.str();
    report("failed");
    return res;
}

}  // namespace

TuneResult tuneSegments(const Scenario& input, const TuneOptions& o, const StopFn& stop,
                        const TuneProgressFn& progress) {
    const auto t0 = Clock::now();
    TuneResult res;
    auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
    auto expired = [&] { return (stop && stop()) || elapsed() > o.budgetSeconds; };
    if (auto issue = validateScenario(input)) {
        res.reason = "the scenario does not validate: " + issue->text();
        return res;
    }
    const int nseg = input.segmentCount();
    Scenario tuned = input;
    tuned.segments.assign(static_cast<size_t>(nseg), SegmentSettings{});
    int done = 0;  // segments with settings that plan
    for (int k = 0; k < nseg; ++k) {
        const std::string tag = "segment " + std::to_string(k + 1) + " of " + std::to_string(nseg);
        const Scenario seg = segmentScenario(input, k);
        SegmentSettings& out = tuned.segments[static_cast<size_t>(k)];
        auto keep = [&](const Scenario& from) {
            out.aux = from.planner.aux;
            out.repulsion.clear();
            for (const auto& ob : from.obstacles) out.repulsion.push_back(ob.repulsion);
            out.pointsPerLink = from.planner.pointsPerLink;
            tuned.planner.maxSteps = std::max(tuned.planner.maxSteps, from.planner.maxSteps);
        };
        // A segment that already plans to a verified path with its own settings keeps them (this also
        // covers a zero-length segment, which the plane search cannot take).
        {
            Scenario probe = seg;
            probe.planner.maxSteps = std::min(probe.planner.maxSteps, o.maxTrackSteps);
            const PlanResult pr = plan(probe, {}, [&] { return expired(); });
            if (pr.ok()) {
                keep(seg);
                ++done;
                res.log.push_back(tag + ": plans with its current settings (" + pr.reason + ")");
                continue;
            }
            res.log.push_back(tag + ": its current settings fail (" + std::string(statusName(pr.status)) +
                              "); tuning it");
        }
        if (expired()) break;
        // Each segment gets an equal share of what is left of the budget and its own seed, so that the
        // first segment is searched exactly as a single-segment scenario would be.
        TuneOptions so = o;
        so.seed = o.seed + static_cast<std::uint64_t>(k);
        so.budgetSeconds = std::max(0.0, (o.budgetSeconds - elapsed()) / (nseg - k));
        const TuneProgress base = res.counts;
        // The segment's own budget ends its search; only the caller's stop is passed, so that a budget that
        // runs out is not reported as a cancellation.
        const TuneResult r = tuneSingle(seg, so, stop, [&](const TuneProgress& p) {
            res.counts.stage = tag + ": " + p.stage;
            res.counts.planesTried = base.planesTried + p.planesTried;
            res.counts.planesConnected = base.planesConnected + p.planesConnected;
            res.counts.candidatesTracked = base.candidatesTracked + p.candidatesTracked;
            res.counts.seconds = elapsed();
            if (progress) progress(res.counts);
        });
        res.counts.planesTried = base.planesTried + r.counts.planesTried;
        res.counts.planesConnected = base.planesConnected + r.counts.planesConnected;
        res.counts.candidatesTracked = base.candidatesTracked + r.counts.candidatesTracked;
        for (const auto& l : r.log) res.log.push_back(tag + ": " + l);
        if (!r.ok) {
            std::ostringstream why;
            why << (stop && stop() ? "cancelled" : "no verified setting found") << " for " << tag << " after "
                << elapsed() << " s: " << r.reason;
            res.reason = why.str();
            res.counts.stage = "failed";
            res.counts.seconds = elapsed();
            if (progress) progress(res.counts);
            return res;
        }
        res.log.push_back(tag + ": " + r.reason);
        keep(r.scenario);
        ++done;
    }
    if (done < nseg || expired()) {
        res.reason = std::string(stop && stop() ? "cancelled" : "the budget ran out") + " after " +
                     std::to_string(elapsed()) + " s";
        return res;
    }
    // The scenario-wide values become the first segment's, so that a view that shows only those (the
    // property panel) shows values that are really used.
    tuned.planner.aux = tuned.segments[0].aux;
    tuned.planner.pointsPerLink = tuned.segments[0].pointsPerLink;
    for (size_t j = 0; j < tuned.obstacles.size(); ++j)
        tuned.obstacles[j].repulsion = tuned.segments[0].repulsion[j];
    PlanResult pr = plan(tuned, {}, [&] { return expired(); });
    if (!pr.ok()) {
        res.reason = "every segment tuned, but the joined plan fails: " + pr.reason;
        return res;
    }
    res.ok = true;
    res.scenario = std::move(tuned);
    res.plan = std::move(pr);
    std::ostringstream why;
    why << "tuned " << nseg << " segments in " << elapsed() << " s: " << res.counts.planesTried
        << " planes screened (" << res.counts.planesConnected << " connected), " << res.plan.totals.steps
        << " spheres, min clearance " << res.plan.verify.minClearance.clearance;
    res.reason = why.str();
    res.counts.stage = "done";
    res.counts.seconds = elapsed();
    if (progress) progress(res.counts);
    return res;
}

TuneResult autoTune(const Scenario& s, const TuneOptions& o, const StopFn& stop,
                    const TuneProgressFn& progress) {
    if (s.via.empty() && s.segments.empty()) {
        if (o.keepWorkingSettings && !validateScenario(s)) {
            const auto t0 = Clock::now();
            Scenario probe = s;
            probe.planner.maxSteps = std::min(probe.planner.maxSteps, o.maxTrackSteps);
            PlanResult pr = plan(probe, {}, [&] {
                return (stop && stop()) ||
                       std::chrono::duration<double>(Clock::now() - t0).count() > o.budgetSeconds;
            });
            if (pr.ok()) {
                TuneResult res;
                res.ok = true;
                res.scenario = s;
                res.plan = std::move(pr);
                res.reason = "the scenario's own settings already plan to a verified path: kept (" +
                             res.plan.reason + ")";
                res.log.push_back(res.reason);
                res.counts.stage = "done";
                res.counts.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
                if (progress) progress(res.counts);
                return res;
            }
        }
        return tuneSingle(s, o, stop, progress);
    }
    return tuneSegments(s, o, stop, progress);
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
        d -= e * e.dot(d);
        if (d.norm() < 1e-9) continue;
        d.normalize();
        const PlaneRaster r = rasterizePlane(s, start, goal, d, ro, stop);
        const std::vector<int> cells = cellPath(r);
        if (cells.size() < 3) continue;
        // The free cell half way along the channel, and the exact clearance with a margin to spare.
        const int c = cells[cells.size() / 2];
        const Vec w = goal + (1.0 - r.lambda(c / r.ns)) * delta + r.s(c % r.ns) * d;
        const ClearanceAt cl = configurationClearance(s.arm, s.obstacles, w, s.planner.safetyMargin);
        if (cl.link < 0 || cl.clearance > 0) return w;
    }
    return std::nullopt;
}

TuneResult autoTuneSplit(const Scenario& s, const TuneOptions& o, const StopFn& stop,
                         const TuneProgressFn& progress) {
    const auto t0 = Clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
    TuneOptions first = o;
    if (s.via.empty() && s.segments.empty()) first.budgetSeconds = 0.5 * o.budgetSeconds;
    TuneResult r = autoTune(s, first, stop, progress);
    if (r.ok || !s.via.empty() || !s.segments.empty() || (stop && stop()) || validateScenario(s)) return r;
    const double left = o.budgetSeconds - elapsed();
    if (left <= 0) return r;
    const auto w = splitPose(s, s.start, s.goal, o, stop);
    if (!w) {
        r.log.push_back("no free pose found to split the problem at");
        return r;
    }
    Scenario two = s;
    two.via = {*w};
    two.segments.clear();
    TuneOptions rest = o;
    rest.budgetSeconds = std::max(0.0, o.budgetSeconds - elapsed());
    TuneResult r2 = tuneSegments(two, rest, stop, progress);
    std::vector<std::string> log = std::move(r.log);
    log.push_back("one plane failed: split at a free pose half way along a connecting plane's channel");
    for (auto& l : r2.log) log.push_back(std::move(l));
    r2.log = std::move(log);
    r2.reason = (r2.ok ? "split into 2 segments; " : "split into 2 segments, still not tuned: ") + r2.reason;
    return r2;
}

}  // namespace hppm::tune
