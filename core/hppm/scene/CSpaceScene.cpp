#include "hppm/scene/CSpaceScene.h"

#include <QStringList>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <numbers>
#include <thread>

#include "hppm/io/Save.h"

namespace hppm {

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

// Wraps an angle into [lo, lo + 2 pi) when the axis spans a full turn (the C-space is a torus there).
double wrapInto(double a, double lo, double hi) {
    if (hi - lo < kTwoPi - 1e-9) return a;
    return lo + std::fmod(std::fmod(a - lo, kTwoPi) + kTwoPi, kTwoPi);
}

QString angleName(const Scenario& s, int k) {
    return QStringLiteral("w%1 (%2), rad").arg(k + 1).arg(QString::fromStdString(s.arm.link(k).name));
}

}  // namespace

std::string checkRequest(const Scenario& s, const CSpaceRequest& r) {
    const int v = s.dof();
    const int nseg = static_cast<int>(s.waypoints().size()) - 1;
    if (r.segment < 0 || r.segment >= nseg) {
        return "segment: must be 1.." + std::to_string(nseg) + ", is " + std::to_string(r.segment + 1);
    }
    if (!r.plane) {
        if (r.i < 0 || r.i >= v || r.j < 0 || r.j >= v) {
            return "joints: angles must be 1.." + std::to_string(v) + ", are " + std::to_string(r.i + 1) +
                   "," + std::to_string(r.j + 1);
        }
        if (r.i == r.j) return "joints: the two angles must differ";
        if (r.at && (r.at->size() != v || !r.at->allFinite()))
            return "at: must be " + std::to_string(v) + " finite angles";
    }
    if (r.spec) {
        const GridSpec& g = *r.spec;
        if (!(g.nx >= 2 && g.ny >= 2 && g.nx <= kMaxGridSide && g.ny <= kMaxGridSide)) {
            return "size: must be 2.." + std::to_string(kMaxGridSide) + " nodes per side";
        }
        if (!std::isfinite(g.x0) || !std::isfinite(g.x1) || !std::isfinite(g.y0) || !std::isfinite(g.y1) ||
            !(g.x1 > g.x0) || !(g.y1 > g.y0) || g.x1 - g.x0 > 1e4 || g.y1 - g.y0 > 1e4) {
            return "range: must be finite x0 < x1 and y0 < y1 (spans up to 1e4)";
        }
    } else if (!(r.size >= 2 && r.size <= kMaxGridSide)) {
        return "size: must be 2.." + std::to_string(kMaxGridSide) + " nodes per side";
    }
    return {};
}

Vec2 sliceCoordinates(const CSpaceScene& scene, const Vec& w, double lambda) {
    const CSpaceRequest& r = scene.request;
    if (r.plane) return Vec2(scene.slice.ux.dot(w - scene.slice.origin - lambda * scene.slice.uy), lambda);
    const GridSpec& g = scene.grid.spec;
    return Vec2(wrapInto(w[r.i], g.x0, g.x1), wrapInto(w[r.j], g.y0, g.y1));
}

namespace {

// The tracked rows of the segment shown (the plane) or of the whole path (a joint pair).
void trackedRows(const PlanResult* plan, const CSpaceRequest& r, std::vector<Vec>& rows,
                 std::vector<double>& lambdas) {
    if (!plan) return;
    for (size_t k = 0; k < plan->path.size() && k < plan->lambda.size() && k < plan->segment.size(); ++k) {
        if (r.plane && plan->segment[k] != r.segment) continue;
        rows.push_back(plan->path[k]);
        lambdas.push_back(plan->lambda[k]);
    }
}

// The grid window: the request's, or the plane around the path (with the band below lambda = 0), or a full
// turn of both angles.
GridSpec sceneSpec(const Scenario& s, const Homotopy& h, const CSpaceRequest& r, const std::vector<Vec>& rows,
                   const std::vector<double>& lambdas) {
    GridSpec spec;
    if (r.spec) {
        spec = *r.spec;
    } else if (r.plane) {
        spec = defaultPlaneSpec(h.plane(), rows, lambdas, r.size, r.size);
        // The whole band below lambda = 0 in the window, with a margin (the default window shows 0.25).
        const double band = s.planner.lambdaMin, margin = 0.05 * (spec.y1 - spec.y0);
        if (band - margin < spec.y0) spec.y0 = band - margin;
    } else {
        spec.nx = spec.ny = r.size;
    }
    return spec;
}

// The slice, its axis labels and the title.
void describeSlice(const Scenario& s, const Homotopy& h, const CSpaceRequest& r, CSpaceScene& sc) {
    if (r.plane) {
        sc.slice = CSpaceSlice::homotopyPlane(h);
        sc.xLabel = QStringLiteral("s (rad, along d)");
        sc.yLabel = QStringLiteral("λ");
        sc.planeLines = true;
        sc.bandMin = s.planner.lambdaMin;
        sc.title = QStringLiteral("%1 — homotopy plane of segment %2")
                       .arg(QString::fromStdString(s.name))
                       .arg(r.segment + 1);
        return;
    }
    const Vec at = r.at ? *r.at : s.waypoints()[0];
    sc.slice = CSpaceSlice::jointPair(at, r.i, r.j);
    sc.xLabel = angleName(s, r.i);
    sc.yLabel = angleName(s, r.j);
    sc.title = QStringLiteral("%1 — joint pair w%2, w%3")
                   .arg(QString::fromStdString(s.name))
                   .arg(r.i + 1)
                   .arg(r.j + 1);
    if (s.dof() > 2) sc.title += QStringLiteral(" (other angles held)");
}

// The zero set g = 0 as polylines, split into free branches and those in a cell with a corner in collision.
void splitZeroSet(CSpaceScene& sc) {
    std::vector<ZeroSegment> freeSegs, blockedSegs;
    const GridSpec& sp = sc.grid.spec;
    for (const ZeroSegment& z : zeroSet(sc.grid)) {
        const Vec2 mid = 0.5 * (z[0] + z[1]);
        const int ix = std::clamp(static_cast<int>(std::floor((mid.x() - sp.x0) / sp.dx())), 0, sp.nx - 2);
        const int iy = std::clamp(static_cast<int>(std::floor((mid.y() - sp.y0) / sp.dy())), 0, sp.ny - 2);
        bool blocked = false;
        if (!sc.grid.mask.empty()) {
            for (int dy = 0; dy < 2; ++dy) {
                for (int dx = 0; dx < 2; ++dx)
                    blocked = blocked || sc.grid.mask[sc.grid.index(ix + dx, iy + dy)];
            }
        }
        (blocked ? blockedSegs : freeSegs).push_back(z);
    }
    sc.zeroSet = joinSegments(freeSegs);
    sc.zeroSetBlocked = joinSegments(blockedSegs);
}

// The path in slice coordinates, in pieces split where a wrapped angle jumps, and its lambda = 1 crossings.
void tracePath(const std::vector<Vec>& rows, const std::vector<double>& lambdas, CSpaceScene& sc) {
    std::vector<Vec2> piece;
    for (size_t k = 0; k < rows.size(); ++k) {
        const Vec2 p = sliceCoordinates(sc, rows[k], lambdas[k]);
        if (!piece.empty() && ((p - piece.back()).cwiseAbs().maxCoeff() > std::numbers::pi)) {
            sc.path.push_back(std::move(piece));
            piece.clear();
        }
        piece.push_back(p);
    }
    if (!piece.empty()) sc.path.push_back(std::move(piece));
    if (!sc.request.plane) return;
    for (size_t k = 1; k < rows.size(); ++k) {
        const double a = lambdas[k - 1] - 1.0, b = lambdas[k] - 1.0;
        if ((a < 0) == (b < 0)) continue;
        const double t = a / (a - b);
        const Vec2 pa = sliceCoordinates(sc, rows[k - 1], lambdas[k - 1]);
        const Vec2 pb = sliceCoordinates(sc, rows[k], lambdas[k]);
        sc.crossings.push_back(pa + t * (pb - pa));
    }
}

// Plane: start (0, 0), goal (0, 1) and the note (the segment's status, start-goal connectivity).
void planeMarkers(const PlanResult* plan, CSpaceScene& sc) {
    const int segment = sc.request.segment;
    QStringList parts;
    if (plan) {
        const SegmentResult* seg = segment < static_cast<int>(plan->segments.size())
                                       ? &plan->segments[static_cast<size_t>(segment)]
                                       : nullptr;
        parts << QStringLiteral("tracked: %1")
                     .arg(QString::fromLatin1(statusName(seg ? seg->status : plan->status)));
        if (seg) parts << QStringLiteral("%1 λ = 1 crossing(s)").arg(seg->crossings);
    }
    if (!sc.grid.mask.empty()) {
        parts << (gridConnects(sc.grid, Vec2(0, 0), Vec2(0, 1))
                      ? QStringLiteral("start and goal connected in free cells")
                      : QStringLiteral("start and goal NOT connected in free cells"));
    }
    sc.note = parts.join(QStringLiteral("; "));
    sc.start = Vec2(0.0, 0.0);
    sc.goal = Vec2(0.0, 1.0);
}

// Joint pair: start, goal and via poses, and on a 2-link arm the aux lines l_k = 0.
void jointMarkers(const Scenario& s, CSpaceScene& sc) {
    const CSpaceRequest& r = sc.request;
    const auto wp = s.waypoints();
    sc.start = sliceCoordinates(sc, wp.front(), 0.0);
    sc.goal = sliceCoordinates(sc, wp.back(), 1.0);
    for (const Vec& v : s.via) sc.via.push_back(sliceCoordinates(sc, v, 0.0));
    if (s.dof() != 2) return;
    // l_k(w) = a_k . w + a0_k with a0 = -A goal (every line passes through the goal, Fig. 7b).
    const Mat A = effectiveAux(s);
    // The lines of the chosen segment: they cross at that segment's goal (a via pose or the goal).
    const int seg = std::clamp(r.segment, 0, static_cast<int>(wp.size()) - 2);
    const Vec& goal = wp[static_cast<size_t>(seg) + 1];
    for (int k = 0; k < 2; ++k) {
        SceneLine line;
        line.a = A(k, r.i);
        line.b = A(k, r.j);
        line.c = -(A.row(k).dot(goal));
        line.label = QStringLiteral("l%1 = 0").arg(k + 1);
        sc.auxLines.push_back(line);
    }
}

// The joint limits' lines: the relative angle r_k = w_k - w_parent is affine in (x, y) on the slice.
void limitMarkers(const Scenario& s, CSpaceScene& sc) {
    const CSpaceSlice& sl = sc.slice;
    auto degrees = [](double rad) {
        const double d = rad * 180.0 / std::numbers::pi;
        const double whole = std::round(d);
        return std::abs(d - whole) < 0.05 ? QString::number(whole, 'f', 0) : QString::number(d, 'f', 1);
    };
    for (int k = 0; k < s.dof(); ++k) {
        const Link& l = s.arm.link(k);
        if (!l.limits) continue;
        const int p = l.parent;
        auto rel = [&](const Vec& v) { return p < 0 ? v[k] : v[k] - v[p]; };
        const double a = rel(sl.ux), b = rel(sl.uy), r0 = rel(sl.origin);
        if (std::abs(a) < 1e-12 && std::abs(b) < 1e-12) continue;  // constant here: the mask says it all
        const QString name = QString::fromStdString(l.name);
        sc.limitLines.push_back(
            {a, b, r0 - l.limits->lo, QStringLiteral("%1 min %2°").arg(name, degrees(l.limits->lo))});
        sc.limitLines.push_back(
            {-a, -b, l.limits->hi - r0, QStringLiteral("%1 max %2°").arg(name, degrees(l.limits->hi))});
    }
}

// Does every row of the path shown lie in the slice? Then its segments are motions in the slice.
bool pathInSlice(const CSpaceScene& sc, const std::vector<Vec>& rows, const std::vector<double>& lambdas) {
    if (rows.empty()) return false;
    for (size_t k = 0; k < rows.size(); ++k) {
        const Vec2 p = sliceCoordinates(sc, rows[k], lambdas[k]);
        // Angles of a joint pair are wrapped into the window: the same pose a turn away.
        const Vec d = sc.slice.point(p.x(), p.y()) - rows[k];
        for (Eigen::Index i = 0; i < d.size(); ++i) {
            const double e = sc.request.plane ? d[i] : std::remainder(d[i], kTwoPi);
            if (std::abs(e) > 1e-7) return false;
        }
    }
    return true;
}

// The node whose cell holds slice point p (clamped to the grid).
std::pair<int, int> cellOf(const GridSpec& sp, const Vec2& p) {
    const int ix = std::clamp(static_cast<int>(std::lround((p.x() - sp.x0) / sp.dx())), 0, sp.nx - 1);
    const int iy = std::clamp(static_cast<int>(std::lround((p.y() - sp.y0) / sp.dy())), 0, sp.ny - 1);
    return {ix, iy};
}

// Calls f(x, y) at points along every path piece, at most a quarter sub-cell apart.
template <class F>
void alongPath(const CSpaceScene& sc, int k, F&& f) {
    const GridSpec& sp = sc.grid.spec;
    const double h = 0.25 * std::min(sp.dx(), sp.dy()) / k;
    for (const auto& piece : sc.path) {
        for (size_t i = 0; i + 1 < piece.size(); ++i) {
            const Vec2 a = piece[i], b = piece[i + 1];
            const int n = std::clamp(static_cast<int>(std::ceil((b - a).norm() / h)), 1, 1 << 20);
            for (int j = 0; j <= n; ++j) f(a + (static_cast<double>(j) / n) * (b - a));
        }
        if (piece.size() == 1) f(piece.front());
    }
}

// The cells to refine: at the boundary of the collision region (a node whose 8 neighbours do not all agree
// with it) and along the path.
std::vector<std::pair<int, int>> cellsToRefine(const CSpaceScene& sc, int k) {
    const CSpaceGrid& g = sc.grid;
    const GridSpec& sp = g.spec;
    std::vector<char> pick(g.mask.size(), 0);
    for (int iy = 0; iy < sp.ny; ++iy) {
        for (int ix = 0; ix < sp.nx; ++ix) {
            const std::uint8_t m = g.mask[g.index(ix, iy)];
            for (int dy = -1; dy <= 1 && !pick[g.index(ix, iy)]; ++dy) {
                for (int dx = -1; dx <= 1; ++dx) {
                    const int jx = ix + dx, jy = iy + dy;
                    if (jx < 0 || jy < 0 || jx >= sp.nx || jy >= sp.ny) continue;
                    if (g.mask[g.index(jx, jy)] != m) pick[g.index(ix, iy)] = 1;
                }
            }
        }
    }
    alongPath(sc, k, [&](const Vec2& p) {
        const auto [ix, iy] = cellOf(sp, p);
        pick[g.index(ix, iy)] = 1;
    });
    std::vector<std::pair<int, int>> cells;
    for (int iy = 0; iy < sp.ny; ++iy) {
        for (int ix = 0; ix < sp.nx; ++ix)
            if (pick[g.index(ix, iy)]) cells.emplace_back(ix, iy);
    }
    return cells;
}

// Samples the cells' sub-cells with `threads` workers; false when stopped.
bool sampleCells(const CSpaceSampler& sampler, CSpaceScene& sc, const std::vector<std::pair<int, int>>& cells,
                 int k, int threads, const StopFn& stop) {
    const GridSpec& sp = sc.grid.spec;
    sc.refined.assign(cells.size(), RefinedCell{});
    std::atomic<size_t> next{0};
    std::atomic<bool> stopped{false};
    auto work = [&] {
        for (size_t c = next++; c < cells.size() && !stopped; c = next++) {
            if ((c & 63) == 0 && stop && stop()) stopped = true;
            RefinedCell& cell = sc.refined[c];
            cell.ix = cells[c].first;
            cell.iy = cells[c].second;
            cell.sub.resize(static_cast<size_t>(k * k));
            for (int b = 0; b < k; ++b) {
                const double y = sp.y(cell.iy) + ((b + 0.5) / k - 0.5) * sp.dy();
                for (int a = 0; a < k; ++a) {
                    const double x = sp.x(cell.ix) + ((a + 0.5) / k - 0.5) * sp.dx();
                    cell.sub[static_cast<size_t>(b * k + a)] = sampler.collides(sc.slice.point(x, y)) ? 1 : 0;
                }
            }
        }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
    return !stopped;
}

// Refines the mask (CSpaceScene::maskRefine); a verified path in the slice marks the sub-cells it crosses
// free. Leaves the scene unrefined when stopped.
void refineMask(const CSpaceSampler& sampler, const PlanResult* plan, const std::vector<Vec>& rows,
                const std::vector<double>& lambdas, CSpaceScene& sc, int threads, const StopFn& stop) {
    const int k = kMaskRefine;
    const GridSpec& sp = sc.grid.spec;
    if (sc.grid.mask.empty() || sp.nx < 2 || sp.ny < 2) return;
    const std::vector<std::pair<int, int>> cells = cellsToRefine(sc, k);
    if (!sampleCells(sampler, sc, cells, k, std::max(1, threads), stop)) {
        sc.refined.clear();
        return;
    }
    sc.maskRefine = k;
    const bool inSlice = sc.request.plane || sc.slice.origin.size() == 2;
    if (!plan || !plan->ok() || !inSlice || !pathInSlice(sc, rows, lambdas)) return;
    std::map<std::pair<int, int>, size_t> where;
    for (size_t c = 0; c < sc.refined.size(); ++c) where[{sc.refined[c].ix, sc.refined[c].iy}] = c;
    alongPath(sc, k, [&](const Vec2& p) {
        const auto [ix, iy] = cellOf(sp, p);
        const auto it = where.find({ix, iy});
        if (it == where.end()) return;
        const int a =
            std::clamp(static_cast<int>(std::floor(((p.x() - sp.x(ix)) / sp.dx() + 0.5) * k)), 0, k - 1);
        const int b =
            std::clamp(static_cast<int>(std::floor(((p.y() - sp.y(iy)) / sp.dy() + 0.5) * k)), 0, k - 1);
        std::uint8_t& v = sc.refined[it->second].sub[static_cast<size_t>(b * k + a)];
        if (v) ++sc.witnessedFree;
        v = 0;
    });
}

}  // namespace

CSpaceScene computeScene(const Scenario& s, const PlanResult* plan, const CSpaceRequest& r, int threads,
                         const StopFn& stop) {
    CSpaceScene sc;
    sc.request = r;
    const Homotopy h = segmentHomotopy(s, r.plane ? r.segment : 0);
    std::vector<Vec> rows;
    std::vector<double> lambdas;
    trackedRows(plan, r, rows, lambdas);
    const GridSpec spec = sceneSpec(s, h, r, rows, lambdas);
    describeSlice(s, h, r, sc);
    limitMarkers(s, sc);
    const CSpaceSampler sampler = CSpaceSampler::forScenario(s);
    unsigned layers = r.layers;
    if (!r.plane) layers &= ~static_cast<unsigned>(kLayerG);
    sc.rowsDone = computeGrid(sampler, sc.slice, spec, layers, sc.grid, threads, stop);
    if (!sc.complete()) return sc;
    if (layers & kLayerG) splitZeroSet(sc);
    tracePath(rows, lambdas, sc);
    if (layers & kLayerMask) refineMask(sampler, plan, rows, lambdas, sc, threads, stop);
    if (r.plane) {
        planeMarkers(plan, sc);
    } else {
        jointMarkers(s, sc);
    }
    return sc;
}

std::vector<std::vector<Vec2>> joinSegments(const std::vector<ZeroSegment>& segments) {
    // End points computed from the same grid edge are bit-identical, so exact keys join them.
    using Key = std::pair<double, double>;
    std::multimap<Key, size_t> ends;
    for (size_t k = 0; k < segments.size(); ++k) {
        for (const auto& p : segments[k]) ends.emplace(Key{p.x(), p.y()}, k);
    }
    std::vector<char> used(segments.size(), 0);
    std::vector<std::vector<Vec2>> out;
    auto nextFrom = [&](const Vec2& p) -> long {
        auto [lo, hi] = ends.equal_range(Key{p.x(), p.y()});
        for (auto it = lo; it != hi; ++it) {
            if (!used[it->second]) return static_cast<long>(it->second);
        }
        return -1;
    };
    for (size_t k = 0; k < segments.size(); ++k) {
        if (used[k]) continue;
        used[k] = 1;
        std::vector<Vec2> line{segments[k][0], segments[k][1]};
        for (int dir = 0; dir < 2; ++dir) {
            for (;;) {
                const Vec2 tip = line.back();
                const long n = nextFrom(tip);
                if (n < 0) break;
                used[static_cast<size_t>(n)] = 1;
                const auto& sg = segments[static_cast<size_t>(n)];
                line.push_back(sg[0] == tip ? sg[1] : sg[0]);
            }
            std::reverse(line.begin(), line.end());
        }
        out.push_back(std::move(line));
    }
    return out;
}

std::string writeSceneCsv(const CSpaceScene& scene, const QString& path) {
    const CSpaceGrid& g = scene.grid;
    const bool hasG = !g.g.empty();
    QByteArray out;
    out.reserve(static_cast<qsizetype>(g.spec.nx) * g.spec.ny * 48);
    out += scene.request.plane ? "s,lambda" : "wi,wj";
    out += ",collision,log10W";
    if (hasG) out += ",g";
    out += '\n';
    for (int iy = 0; iy < g.spec.ny; ++iy) {
        for (int ix = 0; ix < g.spec.nx; ++ix) {
            const size_t k = g.index(ix, iy);
            out += QByteArray::number(g.spec.x(ix), 'g', 10) + ',' +
                   QByteArray::number(g.spec.y(iy), 'g', 10) + ',';
            out += g.mask.empty() ? "" : (g.mask[k] ? "1" : "0");
            out += ',';
            if (!g.logField.empty()) out += QByteArray::number(static_cast<double>(g.logField[k]), 'g', 7);
            if (hasG) out += ',' + QByteArray::number(g.g[k], 'g', 12);
            out += '\n';
        }
    }
    return io::saveBytes(out, path);
}

}  // namespace hppm
