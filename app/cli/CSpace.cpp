// hppm cspace: a C-space slice (a joint pair or the homotopy plane) as PNG and CSV, and grid benchmarks.
// The scene is computed by hppm::scene (no widgets). The PNG is drawn with QCustomPlot, like the studio's
// C-space dock, by hppm-cspace-png (this file built with HPPM_CSPACE_PNG and CSpacePng.cpp): `hppm cspace
// --png` runs it with the same arguments, so hppm itself does not link Qt Widgets.

#include "hppm/tools/CSpace.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <optional>

#include "CSpacePng.h"
#include "Cli.h"
#include "Progress.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/method/Planner.h"
#include "hppm/scene/CSpaceScene.h"

namespace hppm::cli {

namespace {

struct CSpaceArgs {
    QString scenario;
    bool plane = false;
    QString joints;  // "i,j" (joint pair)
    int segment = 0;
    int nx = 256, ny = 256;
    std::optional<std::vector<double>> range;  // x0,x1,y0,y1
    std::optional<int> frame;
    QString png, csv;  // empty = not asked for
    int width = 1000, height = 800;
    CSpaceHeat heat = CSpaceHeat::Field;
    bool noPlan = false;
    int threads = 2;
    int benchRuns = 0;  // 0 = no --bench
};

// "256" or "256x128": nodes per side; false when malformed or out of 2..kMaxGridSide.
bool parseSize(const QString& text, int& nx, int& ny) {
    const QStringList parts = text.toLower().split(QLatin1Char('x'));
    bool ok1 = false, ok2 = true;
    nx = parts[0].toInt(&ok1);
    ny = parts.size() == 2 ? parts[1].toInt(&ok2) : nx;
    return parts.size() <= 2 && ok1 && ok2 && nx >= 2 && ny >= 2 && nx <= kMaxGridSide && ny <= kMaxGridSide;
}

// Parses and checks the options (all but those that need the scenario); an exit code when it must stop.
std::optional<int> parseCSpaceArgs(const QStringList& args, CSpaceArgs& a) {
    QCommandLineParser p;
    addHelp(p, QStringLiteral("hppm cspace SCENARIO --plane|--joints i,j: draw a 2-D slice of C-space.\n"
                              "--plane: the (s, lambda) plane that holds the homotopy curve of a segment; "
                              "shows the zero set g = 0\n"
                              "(every branch), the tracked path, lambda = 0 and 1. --joints i,j: angles w_i, "
                              "w_j (1-based or link\n"
                              "names) over [-pi, pi], other angles held at the segment's start (or --frame "
                              "ROW of the path); on a\n"
                              "2-link arm this is the whole C-space, with the aux lines l_k = 0. Grey = the "
                              "exact collision mask.\n"
                              "Exit 0 = written, 2 = bad input."));
    p.addPositionalArgument(QStringLiteral("scenario"), QStringLiteral("scenario file or built-in name"));
    QCommandLineOption plane(QStringLiteral("plane"), QStringLiteral("the homotopy (s, lambda) plane"));
    QCommandLineOption joints(QStringLiteral("joints"), QStringLiteral("joint pair, e.g. 1,2 or L1,L2"),
                              QStringLiteral("i,j"));
    QCommandLineOption segment(QStringLiteral("segment"), QStringLiteral("segment K (1-based, default 1)"),
                               QStringLiteral("K"));
    QCommandLineOption size(QStringLiteral("size"), QStringLiteral("nodes per side (default 256) or NXxNY"),
                            QStringLiteral("N"));
    QCommandLineOption range(QStringLiteral("range"),
                             QStringLiteral("window x0,x1,y0,y1 (s, lambda or angles in rad)"),
                             QStringLiteral("x0,x1,y0,y1"));
    QCommandLineOption frame(
        QStringLiteral("frame"),
        QStringLiteral("joint pair: hold the other angles at path row ROW (default: start)"),
        QStringLiteral("ROW"));
    QCommandLineOption png(QStringLiteral("png"), QStringLiteral("write the picture to FILE"),
                           QStringLiteral("FILE"));
    QCommandLineOption csv(QStringLiteral("csv"), QStringLiteral("write the grid to FILE"),
                           QStringLiteral("FILE"));
    QCommandLineOption width(QStringLiteral("width"), QStringLiteral("PNG width in pixels (default 1000)"),
                             QStringLiteral("PX"));
    QCommandLineOption height(QStringLiteral("height"), QStringLiteral("PNG height in pixels (default 800)"),
                              QStringLiteral("PX"));
    QCommandLineOption heat(QStringLiteral("heat"),
                            QStringLiteral("heatmap: field (log10|W|, default), gsign, none"),
                            QStringLiteral("NAME"));
    QCommandLineOption noPlan(QStringLiteral("no-plan"), QStringLiteral("do not plan (no tracked path)"));
    QCommandLineOption threads(QStringLiteral("threads"), QStringLiteral("grid worker threads (default 2)"),
                               QStringLiteral("N"));
    QCommandLineOption benchOpt(QStringLiteral("bench"),
                                QStringLiteral("time the grid (mask + field, and mask alone) over N runs"),
                                QStringLiteral("N"));
    p.addOptions({plane, joints, segment, size, range, frame, png, csv, width, height, heat, noPlan, threads,
                  benchOpt});
    p.process(args);
    if (p.positionalArguments().size() != 1)
        return usageError(p, QStringLiteral("cspace takes one SCENARIO"));
    if (p.isSet(plane) == p.isSet(joints))
        return usageError(p, QStringLiteral("give exactly one of --plane and --joints"));
    if (!p.isSet(png) && !p.isSet(csv) && !p.isSet(benchOpt))
        return usageError(p, QStringLiteral("nothing to do: give --png, --csv or --bench"));

    Options o(p);
    a.scenario = p.positionalArguments()[0];
    a.plane = o.flag(plane);
    a.joints = o.text(joints);
    a.segment = o.number(segment, Range<int>{}, 1) - 1;  // its range needs the scenario (checkRequest)
    if (o.isSet(size) && !parseSize(o.text(size), a.nx, a.ny)) {
        o.reject(size, "must be N or NXxNY with 2.." + std::to_string(kMaxGridSide) + " nodes, is '" +
                           o.text(size).toStdString() + "'");
    }
    a.range = o.numbers(range, 4, "x0,x1,y0,y1");
    a.frame = o.maybe(frame, atLeast(0));
    a.threads = o.number(threads, closed(1, 64), 2);
    a.width = o.number(width, closed(200, 8000), 1000);
    a.height = o.number(height, closed(200, 8000), 800);
    a.heat = o.choice(
        heat, {{"field", CSpaceHeat::Field}, {"gsign", CSpaceHeat::GSign}, {"none", CSpaceHeat::None}},
        CSpaceHeat::Field);
    a.benchRuns = o.number(benchOpt, closed(1, 1000), 0);
    a.noPlan = o.flag(noPlan);
    a.png = o.text(png);
    a.csv = o.text(csv);
    if (!o.ok()) return o.fail();
    return std::nullopt;
}

// "1,2" or "L1,L2": two angles by 1-based number or link name.
bool parseJoints(const Scenario& s, const QString& text, int& i, int& j, std::string& err) {
    const QStringList parts = text.split(QLatin1Char(','));
    if (parts.size() != 2) {
        err = "--joints: expected two angles 'i,j' (1-based numbers or link names), got '" +
              text.toStdString() + "'";
        return false;
    }
    int out[2];
    for (int k = 0; k < 2; ++k) {
        const QString t = parts[k].trimmed();
        out[k] = -1;
        for (int l = 0; l < s.dof(); ++l) {
            if (QString::fromStdString(s.arm.link(l).name) == t) out[k] = l;
        }
        bool ok = false;
        const int n = t.toInt(&ok);
        if (out[k] < 0 && ok) out[k] = n - 1;
        if (out[k] < 0 || out[k] >= s.dof()) {
            err = "--joints: '" + t.toStdString() + "' is not an angle of this arm (1.." +
                  std::to_string(s.dof()) + " or a link name)";
            return false;
        }
    }
    i = out[0];
    j = out[1];
    return true;
}

// The grid window: the given --range, or the plane around the tracked path, or [-pi, pi]^2.
GridSpec gridSpec(const Scenario& s, const CSpaceArgs& a, const CSpaceRequest& req,
                  const std::optional<PlanResult>& planned) {
    GridSpec spec;
    if (req.plane) {
        const Homotopy h =
            segmentHomotopy(s, std::clamp(req.segment, 0, static_cast<int>(s.waypoints().size()) - 2));
        std::vector<Vec> rows;
        std::vector<double> lam;
        if (planned) {
            for (size_t k = 0; k < planned->path.size(); ++k) {
                if (planned->segment[k] != req.segment) continue;
                rows.push_back(planned->path[k]);
                lam.push_back(planned->lambda[k]);
            }
        }
        spec = defaultPlaneSpec(h.plane(), rows, lam, a.nx, a.ny);
    }
    spec.nx = a.nx;
    spec.ny = a.ny;
    if (a.range) {
        spec.x0 = (*a.range)[0];
        spec.x1 = (*a.range)[1];
        spec.y0 = (*a.range)[2];
        spec.y1 = (*a.range)[3];
    }
    return spec;
}

// The request the options describe for this scenario (and its plan); "" or the error.
std::string makeRequest(const Scenario& s, const CSpaceArgs& a, const std::optional<PlanResult>& planned,
                        CSpaceRequest& req) {
    req.plane = a.plane;
    req.segment = a.segment;
    req.size = a.nx;
    std::string err;
    if (!a.plane && !parseJoints(s, a.joints, req.i, req.j, err)) return err;
    if (!a.plane && req.i == req.j) return "--joints: the two angles must differ";
    if (a.frame) {
        const int rows = planned ? static_cast<int>(planned->path.size()) : 0;
        if (*a.frame >= rows) return "--frame: must be a path row 0.." + std::to_string(rows - 1);
        req.at = planned->path[static_cast<size_t>(*a.frame)];
    }
    req.spec = gridSpec(s, a, req, planned);
    if (const std::string e = checkRequest(s, req); !e.empty()) return "--" + e;
    return {};
}

// Times one grid layer set: the median and best of `reps` runs, in milliseconds.
void benchGrid(const Scenario& s, const CSpaceRequest& r, unsigned layers, int threads, int reps,
               const char* what, Progress& progress, long long& done) {
    const GridSpec& spec = *r.spec;
    const Homotopy h = segmentHomotopy(s, r.plane ? r.segment : 0);
    const CSpaceSampler sampler = CSpaceSampler::forScenario(s);
    const CSpaceSlice slice =
        r.plane ? CSpaceSlice::homotopyPlane(h) : CSpaceSlice::jointPair(r.at ? *r.at : s.start, r.i, r.j);
    std::vector<double> ms, cpu;
    CSpaceGrid grid;
    for (int k = 0; k < reps; ++k) {
        progress.update(done++, what);
        const auto t0 = std::chrono::steady_clock::now();
        const std::clock_t c0 = std::clock();  // process CPU time: what the grid costs when cores are shared
        computeGrid(sampler, slice, spec, layers, grid, threads);
        cpu.push_back(1e3 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    long collisions = 0;
    for (auto m : grid.mask) collisions += m;
    std::sort(ms.begin(), ms.end());
    std::sort(cpu.begin(), cpu.end());
    progress.clear();
    std::printf(
        "  %-18s %dx%d  threads %d  wall median %7.1f ms  best %7.1f ms  cpu median %7.1f ms  (%d runs, "
        "%.1f%% in collision)\n",
        what, spec.nx, spec.ny, threads, ms[ms.size() / 2], ms.front(), cpu[cpu.size() / 2], reps,
        grid.mask.empty() ? 0.0
                          : 100.0 * static_cast<double>(collisions) / static_cast<double>(grid.mask.size()));
    std::fflush(stdout);
}

// --bench: the grid timed with and without the field (and g on the plane), and on one thread.
void runBench(const Scenario& s, const CSpaceRequest& req, int threads, int reps) {
    const GridSpec& spec = *req.spec;
    std::printf("hppm cspace --bench: %s, %s, window [%g, %g] x [%g, %g]\n", s.name.c_str(),
                req.plane ? "homotopy plane" : "joint pair", spec.x0, spec.x1, spec.y0, spec.y1);
    const int sets = 2 + (req.plane ? 1 : 0) + (threads != 1 ? 1 : 0);
    Progress progress("cspace --bench", static_cast<long long>(sets) * reps);
    long long done = 0;
    benchGrid(s, req, kLayerMask | kLayerField, threads, reps, "mask + field", progress, done);
    benchGrid(s, req, kLayerMask, threads, reps, "mask", progress, done);
    if (req.plane) benchGrid(s, req, kLayerAll, threads, reps, "mask + field + g", progress, done);
    if (threads != 1) benchGrid(s, req, kLayerMask | kLayerField, 1, reps, "mask + field", progress, done);
    progress.finish();
}

// The one line that says what the scene holds.
void printSceneLine(const CSpaceScene& scene, const std::optional<PlanResult>& planned, double ms) {
    long collisions = 0;
    for (auto m : scene.grid.mask) collisions += m;
    std::printf("%s: %dx%d grid in %.1f ms, %.1f%% in collision, %zu zero-set polylines",
                scene.request.plane ? "plane" : "joints", scene.grid.spec.nx, scene.grid.spec.ny, ms,
                100.0 * static_cast<double>(collisions) /
                    static_cast<double>(std::max<size_t>(scene.grid.mask.size(), 1)),
                scene.zeroSet.size());
    if (planned) std::printf(", plan %s", statusName(planned->status));
    if (scene.request.plane) {
        const bool connects = gridConnects(scene.grid, Vec2(0, 0), Vec2(0, 1));
        std::printf(", start-goal %s", connects ? "connected in free cells" : "NOT connected in free cells");
    }
    std::printf("\n");
}

// Computes the scene and writes the CSV and the PNG asked for; "" or the error.
std::string writeScene(const Scenario& s, const CSpaceArgs& a, const CSpaceRequest& req,
                       const std::optional<PlanResult>& planned) {
    const auto t0 = std::chrono::steady_clock::now();
    const CSpaceScene scene = computeScene(s, planned ? &*planned : nullptr, req, a.threads);
    printSceneLine(scene, planned,
                   std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (!a.csv.isEmpty()) {
        if (auto e = writeSceneCsv(scene, a.csv); !e.empty()) return e;
    }
#ifdef HPPM_CSPACE_PNG
    if (!a.png.isEmpty()) return writeCSpacePng(scene, a.heat, a.width, a.height, a.png);
#endif
    return {};
}

}  // namespace

int cmdCSpace(const QStringList& args) {
    CSpaceArgs a;
    if (const auto exit = parseCSpaceArgs(args, a)) return *exit;
#ifndef HPPM_CSPACE_PNG
    // The picture is drawn by hppm-cspace-png (QCustomPlot needs Qt Widgets, which hppm does not link).
    if (!a.png.isEmpty()) return execSibling("hppm-cspace-png", args, "cspace --png");
#endif
    const auto load = io::loadScenario(a.scenario);
    if (!load.ok()) return inputError(load.error);
    const Scenario& s = *load.scenario;
    std::optional<PlanResult> planned;
    if (!a.noPlan) planned = plan(s);
    CSpaceRequest req;
    if (const std::string e = makeRequest(s, a, planned, req); !e.empty()) return inputError(e);
    if (a.benchRuns > 0) {
        runBench(s, req, a.threads, a.benchRuns);
        if (a.png.isEmpty() && a.csv.isEmpty()) return kOk;
    }
    if (const std::string e = writeScene(s, a, req, planned); !e.empty()) return inputError(e);
    return kOk;
}

}  // namespace hppm::cli
