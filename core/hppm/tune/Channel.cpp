// The channel of a connected plane and the LP's target path through it: the walls, a wall-avoiding path
// from the start cell to the goal cell, the sides it splits the plane into, and each obstacle's sign.

#include <algorithm>
#include <cmath>
#include <queue>

#include "hppm/tune/Pipeline.h"

namespace hppm::tune::detail {

namespace {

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

}  // namespace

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

}  // namespace hppm::tune::detail
