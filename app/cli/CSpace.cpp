// hppm cspace: a C-space slice (a joint pair or the homotopy plane) as PNG and CSV, and grid benchmarks.

#include "hppm/CSpace.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <numbers>

#include "Cli.h"
#include "hppm/Planner.h"
#include "hppm/io/ScenarioJson.h"

#ifdef HPPM_WITH_CSPACE_PLOT
#include <qcustomplot.h>

#include <QApplication>

#include "CSpacePlot.h"
#include "CSpaceScene.h"
#endif

namespace hppm::cli {

std::unique_ptr<QCoreApplication> makeApplication(int& argc, char** argv) {
#ifdef HPPM_WITH_CSPACE_PLOT
    // QCustomPlot draws with widgets: cspace needs a QApplication, offscreen when there is no display.
    if (argc >= 2 && std::string(argv[1]) == "cspace") {
        if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM") && qEnvironmentVariableIsEmpty("DISPLAY") &&
            qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY")) {
            qputenv("QT_QPA_PLATFORM", "offscreen");
        }
        return std::make_unique<QApplication>(argc, argv);
    }
#endif
    return std::make_unique<QCoreApplication>(argc, argv);
}

#ifdef HPPM_WITH_CSPACE_PLOT

namespace {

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

bool parseNumbers(const QString& text, int count, std::vector<double>& out) {
    const QStringList parts = text.split(QLatin1Char(','));
    if (parts.size() != count) return false;
    out.clear();
    for (const QString& p : parts) {
        bool ok = false;
        const double v = p.trimmed().toDouble(&ok);
        if (!ok || !std::isfinite(v)) return false;
        out.push_back(v);
    }
    return true;
}

// Times one grid layer set: the median and best of `reps` runs, in milliseconds.
void bench(const Scenario& s, const ui::CSpaceRequest& r, const GridSpec& spec, unsigned layers, int threads,
           int reps, const char* what) {
    const Homotopy h = segmentHomotopy(s, r.plane ? r.segment : 0);
    const CSpaceSampler sampler = CSpaceSampler::forScenario(s);
    const CSpaceSlice slice =
        r.plane ? CSpaceSlice::homotopyPlane(h) : CSpaceSlice::jointPair(r.at ? *r.at : s.start, r.i, r.j);
    std::vector<double> ms, cpu;
    CSpaceGrid grid;
    long collisions = 0;
    for (int k = 0; k < reps; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        const std::clock_t c0 = std::clock();  // process CPU time: what the grid costs when cores are shared
        computeGrid(sampler, slice, spec, layers, grid, threads);
        cpu.push_back(1e3 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    for (auto m : grid.mask) collisions += m;
    std::sort(ms.begin(), ms.end());
    std::sort(cpu.begin(), cpu.end());
    std::printf(
        "  %-18s %dx%d  threads %d  wall median %7.1f ms  best %7.1f ms  cpu median %7.1f ms  (%d runs, "
        "%.1f%% in collision)\n",
        what, spec.nx, spec.ny, threads, ms[ms.size() / 2], ms.front(), cpu[cpu.size() / 2], reps,
        grid.mask.empty() ? 0.0
                          : 100.0 * static_cast<double>(collisions) / static_cast<double>(grid.mask.size()));
}

}  // namespace

int cmdCSpace(const QStringList& args) {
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
    if (!p.isSet(png) && !p.isSet(csv) && !p.isSet(benchOpt)) {
        return usageError(p, QStringLiteral("nothing to do: give --png, --csv or --bench"));
    }

    const auto load = io::loadScenario(p.positionalArguments()[0]);
    if (!load.ok()) return inputError(load.error);
    const Scenario& s = *load.scenario;

    ui::CSpaceRequest req;
    req.plane = p.isSet(plane);
    std::string err;
    if (p.isSet(joints) && !parseJoints(s, p.value(joints), req.i, req.j, err)) return inputError(err);
    if (p.isSet(joints) && req.i == req.j) return inputError("--joints: the two angles must differ");
    if (p.isSet(segment)) {
        bool ok = false;
        req.segment = p.value(segment).toInt(&ok) - 1;
        if (!ok)
            return inputError("--segment: must be a whole number, is '" + p.value(segment).toStdString() +
                              "'");
    }
    int nx = 256, ny = 256;
    if (p.isSet(size)) {
        const QStringList parts = p.value(size).toLower().split(QLatin1Char('x'));
        bool ok1 = false, ok2 = true;
        nx = parts[0].toInt(&ok1);
        ny = parts.size() == 2 ? parts[1].toInt(&ok2) : nx;
        if (parts.size() > 2 || !ok1 || !ok2 || nx < 2 || ny < 2 || nx > kMaxGridSide || ny > kMaxGridSide) {
            return inputError("--size: must be N or NXxNY with 2.." + std::to_string(kMaxGridSide) +
                              " nodes, is '" + p.value(size).toStdString() + "'");
        }
    }
    req.size = nx;
    int nThreads = 2;
    if (p.isSet(threads)) {
        bool ok = false;
        nThreads = p.value(threads).toInt(&ok);
        if (!ok || nThreads < 1 || nThreads > 64) return inputError("--threads: must be 1..64");
    }
    int pxW = 1000, pxH = 800;
    for (auto [opt, val] : {std::pair{&width, &pxW}, std::pair{&height, &pxH}}) {
        if (!p.isSet(*opt)) continue;
        bool ok = false;
        *val = p.value(*opt).toInt(&ok);
        if (!ok || *val < 200 || *val > 8000) {
            return inputError("--" + opt->names()[0].toStdString() + ": must be 200..8000 pixels");
        }
    }
    ui::CSpaceLayers layers;
    if (p.isSet(heat)) {
        const QString h = p.value(heat);
        if (h == QLatin1String("field")) {
            layers.heat = ui::Heat::Field;
        } else if (h == QLatin1String("gsign")) {
            layers.heat = ui::Heat::GSign;
        } else if (h == QLatin1String("none")) {
            layers.heat = ui::Heat::None;
        } else {
            return inputError("--heat: must be field, gsign or none, is '" + h.toStdString() + "'");
        }
    }

    std::optional<PlanResult> planned;
    if (!p.isSet(noPlan)) planned = plan(s);
    if (p.isSet(frame)) {
        bool ok = false;
        const int row = p.value(frame).toInt(&ok);
        if (!planned || !ok || row < 0 || row >= static_cast<int>(planned->path.size())) {
            return inputError("--frame: must be a path row 0.." +
                              std::to_string(planned ? static_cast<int>(planned->path.size()) - 1 : -1));
        }
        req.at = planned->path[static_cast<size_t>(row)];
    }
    {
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
            spec = defaultPlaneSpec(h.plane(), rows, lam, nx, ny);
        }
        spec.nx = nx;
        spec.ny = ny;
        if (p.isSet(range)) {
            std::vector<double> v;
            if (!parseNumbers(p.value(range), 4, v)) {
                return inputError("--range: expected four numbers x0,x1,y0,y1, got '" +
                                  p.value(range).toStdString() + "'");
            }
            spec.x0 = v[0];
            spec.x1 = v[1];
            spec.y0 = v[2];
            spec.y1 = v[3];
        }
        req.spec = spec;
    }
    if (const std::string e = ui::checkRequest(s, req); !e.empty()) return inputError("--" + e);

    if (p.isSet(benchOpt)) {
        bool ok = false;
        const int reps = p.value(benchOpt).toInt(&ok);
        if (!ok || reps < 1 || reps > 1000) return inputError("--bench: must be 1..1000 runs");
        const GridSpec spec = *req.spec;
        std::printf("hppm cspace --bench: %s, %s, window [%g, %g] x [%g, %g]\n", s.name.c_str(),
                    req.plane ? "homotopy plane" : "joint pair", spec.x0, spec.x1, spec.y0, spec.y1);
        bench(s, req, spec, kLayerMask | kLayerField, nThreads, reps, "mask + field");
        bench(s, req, spec, kLayerMask, nThreads, reps, "mask");
        if (req.plane) bench(s, req, spec, kLayerAll, nThreads, reps, "mask + field + g");
        if (nThreads != 1) bench(s, req, spec, kLayerMask | kLayerField, 1, reps, "mask + field");
        if (!p.isSet(png) && !p.isSet(csv)) return kOk;
    }

    const auto t0 = std::chrono::steady_clock::now();
    const ui::CSpaceScene scene = ui::computeScene(s, planned ? &*planned : nullptr, req, nThreads);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    long collisions = 0;
    for (auto m : scene.grid.mask) collisions += m;
    std::printf("%s: %dx%d grid in %.1f ms, %.1f%% in collision, %zu zero-set polylines",
                req.plane ? "plane" : "joints", scene.grid.spec.nx, scene.grid.spec.ny, ms,
                100.0 * static_cast<double>(collisions) /
                    static_cast<double>(std::max<size_t>(scene.grid.mask.size(), 1)),
                scene.zeroSet.size());
    if (planned) std::printf(", plan %s", statusName(planned->status));
    if (req.plane) {
        const bool connects = gridConnects(scene.grid, Vec2(0, 0), Vec2(0, 1));
        std::printf(", start-goal %s", connects ? "connected in free cells" : "NOT connected in free cells");
    }
    std::printf("\n");
    if (p.isSet(csv)) {
        if (const auto e = ui::writeSceneCsv(scene, p.value(csv)); !e.empty()) return inputError(e);
    }
    if (p.isSet(png)) {
        QCustomPlot plot;
        plot.resize(pxW, pxH);
        ui::CSpacePlot drawer(&plot);
        drawer.show(scene, layers);
        if (!plot.savePng(p.value(png), pxW, pxH))
            return inputError(p.value(png).toStdString() + ": cannot write PNG");
    }
    return kOk;
}

#else

int cmdCSpace(const QStringList&) {
    return inputError(
        "cspace: this hppm was built without the GUI libraries (configure with HPPM_BUILD_GUI=ON)");
}

#endif

}  // namespace hppm::cli
