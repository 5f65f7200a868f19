// hppm bench: planning time (separately from verification), work counts, heap use and path quality of the
// HPPM planners and of OMPL's sampling planners, side by side in one run. Runs inside hppm-bench, the
// executable that carries the allocation hook (app/bench/AllocHook); `hppm bench` execs it.

#include <QDateTime>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSysInfo>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <map>
#include <optional>

#include "AllocHook.h"
#include "BenchScenarios.h"
#include "Cli.h"
#include "Progress.h"
#include "hppm/geometry/Validity.h"
#include "hppm/io/BenchmarkLog.h"
#include "hppm/io/Builtins.h"
#include "hppm/io/PathCsv.h"
#include "hppm/io/Save.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/method/Planner.h"
#include "hppm/sampling/Sampling.h"
#include "hppm/tune/AutoTune.h"

namespace hppm::cli {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}
// Process CPU time: on a shared machine wall time includes preemption by other processes; CPU time does not.
double cpuNow() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// One run of one planner on one scenario.
struct Run {
    bool verified = false;
    std::string status;
    double planSeconds = 0;    // planning (tracking or sampling + simplification + resampling)
    double verifySeconds = 0;  // exact verification of the final path
    double totalSeconds = 0;   // time to the first verified path (everything, validation included)
    double cpuSeconds = 0;     // process CPU time of the same span
    int steps = 0;             // spheres (hppm) or raw solution states (OMPL)
    long long correctorIterations = -1, hEvaluations = -1, jacobianEvaluations = -1;
    long long validityChecks = -1, motionChecks = -1;
    bench::AllocCounters heap;  // over the whole planner call
    long long retainedBytes = 0;
    long long trackerWorkingBytes = -1;  // hppm: the tracker's own peak heap, output buffer excluded
    std::size_t rows = 0, pathBytes = 0;
    double pathLength = 0, maxJointStep = 0, minClearance = std::numeric_limits<double>::quiet_NaN();
    unsigned long seed = 0;
    std::string reason;
    std::optional<tune::TuneStages> stages;  // hppm-tune: where the run's time went
};

struct Stats {
    double median = 0, min = 0, max = 0;
};
Stats stats(std::vector<double> v) {
    if (v.empty()) return {std::nan(""), std::nan(""), std::nan("")};
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    const double med = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    return {med, v.front(), v.back()};
}

double pathLength(const std::vector<Vec>& rows) {
    double L = 0;
    for (size_t i = 0; i + 1 < rows.size(); ++i) L += (rows[i + 1] - rows[i]).norm();
    return L;
}

VerifyOptions verifyOptions(double step) {
    VerifyOptions vo;
    vo.maxJointStep = step * (1 + 1e-9);
    return vo;
}

bool isHppm(const std::string& p) {
    return p.rfind("hppm", 0) == 0;
}

// hppm-tune: a new scene's first verified path, as a user meets it (the scene's own settings with the
// default planner, then hppm tune when they fail). Like an OMPL run it starts cold: no warm-up.
constexpr const char* kTunePlanner = "hppm-tune";
bool isCold(const std::string& p) {
    return !isHppm(p) || p == kTunePlanner;
}

// The path measures every planner's run reports, from its rows and their verification.
void setPath(Run& run, const Scenario& s, const std::vector<Vec>& rows, const VerifyResult& vr) {
    run.rows = rows.size();
    run.pathBytes = rows.size() * static_cast<size_t>(s.dof()) * sizeof(double);
    run.pathLength = pathLength(rows);
    run.maxJointStep = vr.maxJointStep;
}

// The HPPM planners. `step` is the max joint step the comparison is held to (the sphere radius).
Run runHppm(const Scenario& s, const std::string& planner, double step) {
    PlanOverrides o;
    o.sphereRadius = step;
    o.tracking = Tracking::FullBroyden;
    o.adaptiveRadius = false;
    if (planner == "hppm-newton") o.tracking = Tracking::FullNewton;
    if (planner == "hppm-plane") o.tracking = Tracking::Plane;
    if (planner == "hppm-fast") {
        o.adaptiveRadius = true;
        o.stepGuard = true;
        o.tracking = Tracking::Plane;
    }
    Run run;
    bench::allocStart();
    const double c0 = cpuNow();
    const auto t0 = Clock::now();
    // hppm-fast's large spheres are cut back to rows `step` apart inside plan(), and that path is verified.
    const PlanResult r = plan(s, o);
    run.totalSeconds = since(t0);
    run.cpuSeconds = cpuNow() - c0;
    run.heap = bench::allocStop();
    run.retainedBytes = run.heap.live;
    const bool verified = r.ok();
    const VerifyResult& vr = r.verify;
    const std::vector<Vec>& rows = r.path;
    run.verified = verified;
    run.status = verified ? "verified" : statusName(r.status);
    run.planSeconds = r.trackSeconds;
    run.verifySeconds = r.verifySeconds;
    run.steps = r.totals.steps;
    run.correctorIterations = r.totals.correctorIterations;
    run.hEvaluations = r.totals.hEvaluations;
    run.jacobianEvaluations = r.totals.jacobianEvaluations;
    setPath(run, s, rows, vr);
    run.minClearance = vr.minClearance.clearance;
    run.reason = verified ? std::string() : r.reason;
    // The tracker's working memory: its workspace and whatever a run on it allocates, on the first segment
    // once more. Not counted: the model (the Homotopy, const and shareable between threads) and the output
    // (points and result), which a first run sizes before counting starts.
    {
        const PlannerSettings settings = applied(s.planner, o);
        const Homotopy h = segmentHomotopy(s, 0);
        std::vector<double> flat;
        TrackResult tr;
        {
            TrackWorkspace sizing(h, settings);
            trackInto(h, sizing, settings, flat, tr);
        }
        bench::allocStart();
        {
            TrackWorkspace ws(h, settings);
            trackInto(h, ws, settings, flat, tr);
        }
        run.trackerWorkingBytes = bench::allocStop().peak;
    }
    return run;
}

// hppm-tune with tuner seed `seed` (each run its own, as each OMPL run has its own): autoTune with
// keepWorkingSettings, so the scene's own settings are planned first within the same budget.
Run runTune(const Scenario& scene, double step, double budget, std::uint64_t seed) {
    Scenario s = scene;
    s.planner.sphereRadius = step;
    tune::TuneOptions to;
    to.seed = seed;
    to.budgetSeconds = budget;
    to.lpMaxRows = 3000;  // as hppm tune-suite
    to.keepWorkingSettings = true;
    Run run;
    bench::allocStart();
    const double c0 = cpuNow();
    const auto t0 = Clock::now();
    const tune::TuneResult tr = tune::autoTune(s, to);
    run.totalSeconds = since(t0);
    run.cpuSeconds = cpuNow() - c0;
    run.heap = bench::allocStop();
    run.retainedBytes = run.heap.live;
    run.verified = tr.ok && tr.plan.ok();
    run.status = run.verified ? "verified" : "not_tuned";
    run.planSeconds = run.totalSeconds - tr.plan.verifySeconds;
    run.verifySeconds = tr.plan.verifySeconds;
    run.steps = tr.plan.totals.steps;
    if (run.verified) {
        setPath(run, s, tr.plan.path, tr.plan.verify);
        run.minClearance = tr.plan.verify.minClearance.clearance;
    }
    run.seed = static_cast<unsigned long>(seed);
    run.reason = run.verified ? std::string() : tr.reason;
    run.stages = tr.stages;
    return run;
}

Run runOmpl(const Scenario& s, const std::string& planner, double step, double timeLimit) {
    Run run;
    sampling::BaselineOptions bo;
    bo.timeLimit = timeLimit;
    bo.maxJointStep = step;
    bench::allocStart();
    const double c0 = cpuNow();
    const auto t0 = Clock::now();
    const sampling::BaselineResult b = sampling::planBaseline(s, planner, bo);
    VerifyResult vr;
    double verifySeconds = 0;
    if (b.solved) {
        const auto tv = Clock::now();
        vr = Validity::forScenario(s).verify(b.path, &s.start, &s.goal, verifyOptions(step));
        verifySeconds = since(tv);
    }
    run.totalSeconds = since(t0);
    run.cpuSeconds = cpuNow() - c0;
    run.heap = bench::allocStop();
    run.retainedBytes = run.heap.live;
    run.verified = b.solved && vr.ok;
    run.status = run.verified ? "verified" : (b.solved ? "unsafe" : "not_solved");
    run.planSeconds = b.solveSeconds + b.simplifySeconds;
    run.verifySeconds = verifySeconds;
    run.steps = b.rawStates;
    run.validityChecks = b.validityChecks;
    run.motionChecks = b.motionChecks;
    setPath(run, s, b.path, vr);
    if (b.solved) run.minClearance = vr.minClearance.clearance;
    run.seed = b.seed;
    run.reason = b.solved ? (vr.ok ? std::string() : vr.reason) : b.reason;
    return run;
}

struct Row {
    std::string scenario, planner;
    int dof = 0, obstacles = 0;
    std::vector<Run> runs;  // measured runs (the warm-up is not kept)
};

QJsonValue num(double d) {
    return std::isfinite(d) ? QJsonValue(d) : QJsonValue();
}

QJsonObject rowJson(const Row& row) {
    QJsonObject o;
    o["scenario"] = QString::fromStdString(row.scenario);
    o["planner"] = QString::fromStdString(row.planner);
    o["dof"] = row.dof;
    o["obstacles"] = row.obstacles;
    const int n = static_cast<int>(row.runs.size());
    int ok = 0;
    std::vector<double> tot, pl, ve, cpu;
    for (const Run& r : row.runs) {
        if (!r.verified) continue;
        ++ok;
        tot.push_back(r.totalSeconds * 1e3);
        cpu.push_back(r.cpuSeconds * 1e3);
        pl.push_back(r.planSeconds * 1e3);
        ve.push_back(r.verifySeconds * 1e3);
    }
    o["runs"] = n;
    o["verified"] = ok;
    auto st = [](const std::vector<double>& v) {
        const Stats s = stats(v);
        return QJsonObject{{"median", num(s.median)}, {"min", num(s.min)}, {"max", num(s.max)}};
    };
    o["time_to_verified_path_ms"] = st(tot);
    o["cpu_ms"] = st(cpu);
    o["plan_ms"] = st(pl);
    o["verify_ms"] = st(ve);
    // Counts and path quality from the first verified run (deterministic for hppm), else the first run.
    const Run* rep = &row.runs.front();
    for (const Run& r : row.runs) {
        if (r.verified) {
            rep = &r;
            break;
        }
    }
    o["status"] = QString::fromStdString(rep->status);
    if (!rep->reason.empty()) o["reason"] = QString::fromStdString(rep->reason);
    o["steps"] = rep->steps;
    if (rep->correctorIterations >= 0) {
        o["corrector_iterations"] = static_cast<double>(rep->correctorIterations);
        o["h_evaluations"] = static_cast<double>(rep->hEvaluations);
        o["jacobian_evaluations"] = static_cast<double>(rep->jacobianEvaluations);
    }
    if (rep->validityChecks >= 0) {
        o["validity_checks"] = static_cast<double>(rep->validityChecks);
        o["motion_checks"] = static_cast<double>(rep->motionChecks);
    }
    if (rep->validityChecks >= 0 || rep->stages) {  // OMPL's seeds, hppm-tune's tuner seeds
        QJsonArray seeds;
        for (const Run& r : row.runs) seeds.append(static_cast<double>(r.seed));
        o["seeds"] = seeds;
    }
    o["heap_allocations"] = static_cast<double>(rep->heap.allocations);
    o["heap_bytes_allocated"] = static_cast<double>(rep->heap.bytes);
    o["heap_peak_bytes"] = static_cast<double>(rep->heap.peak);
    o["heap_retained_bytes"] = static_cast<double>(rep->retainedBytes);
    o["working_bytes"] = static_cast<double>(std::max(0LL, rep->heap.peak - rep->retainedBytes));
    if (rep->trackerWorkingBytes >= 0)
        o["tracker_working_bytes"] = static_cast<double>(rep->trackerWorkingBytes);
    o["rows"] = static_cast<double>(rep->rows);
    o["path_bytes"] = static_cast<double>(rep->pathBytes);
    o["path_length_rad"] = num(rep->pathLength);
    o["max_joint_step_rad"] = num(rep->maxJointStep);
    o["min_clearance"] = num(rep->minClearance);
    // hppm-tune: each stage's seconds summed over the runs (the calling thread's stages add up to the total;
    // the lanes' tracking and verification and the guide planner ran beside it).
    if (rep->stages) {
        QJsonObject sums;
        for (const Run& r : row.runs) {
            for (const auto& sr : r.stages->rows()) sums[sr.key] = sums[sr.key].toDouble() + sr.seconds;
        }
        o["tune_stages_s"] = sums;
    }
    return o;
}

std::string fmtMs(double ms) {
    if (!std::isfinite(ms)) return "-";
    char b[32];
    if (ms < 1) {
        std::snprintf(b, sizeof b, "%.4f", ms);
    } else if (ms < 100) {
        std::snprintf(b, sizeof b, "%.2f", ms);
    } else {
        std::snprintf(b, sizeof b, "%.0f", ms);
    }
    return b;
}

void printTable(const QJsonArray& rows) {
    // total = wall time to the first verified path (median, min, max); cpu = its process CPU time (median).
    // For OMPL rows "iters" and "H" hold validity and motion checks.
    // work KB: the whole call's peak heap minus what it returns; track KB: the tracker's own (see runHppm).
    std::printf(
        "%-10s %-16s %7s %10s %10s %10s %10s %10s %10s %6s %7s %7s %7s %8s %8s %8s %8s %7s %8s %8s %9s\n",
        "scenario", "planner", "ok/N", "total ms", "min", "max", "cpu ms", "plan ms", "verify ms", "steps",
        "iters", "H", "J", "allocs", "heap KB", "work KB", "track KB", "path KB", "length", "maxstep",
        "clearance");
    for (const auto& rv : rows) {
        const QJsonObject o = rv.toObject();
        auto med = [&](const char* k, const char* f = "median") { return o[k].toObject()[f].toDouble(NAN); };
        auto cnt = [&](const char* k) {
            return o.contains(k) ? QString::number(static_cast<qint64>(o[k].toDouble()))
                                 : QStringLiteral("-");
        };
        const QString okn = QString("%1/%2").arg(o["verified"].toInt()).arg(o["runs"].toInt());
        std::printf(
            "%-10s %-16s %7s %10s %10s %10s %10s %10s %10s %6d %7s %7s %7s %8s %8.1f %8.1f %8s %7.1f %8.3f "
            "%8.4f %9.4g\n",
            qPrintable(o["scenario"].toString()), qPrintable(o["planner"].toString()), qPrintable(okn),
            fmtMs(med("time_to_verified_path_ms")).c_str(),
            fmtMs(med("time_to_verified_path_ms", "min")).c_str(),
            fmtMs(med("time_to_verified_path_ms", "max")).c_str(), fmtMs(med("cpu_ms")).c_str(),
            fmtMs(med("plan_ms")).c_str(), fmtMs(med("verify_ms")).c_str(), o["steps"].toInt(),
            qPrintable(o.contains("corrector_iterations") ? cnt("corrector_iterations")
                                                          : cnt("validity_checks")),
            qPrintable(o.contains("h_evaluations") ? cnt("h_evaluations") : cnt("motion_checks")),
            qPrintable(cnt("jacobian_evaluations")), qPrintable(cnt("heap_allocations")),
            o["heap_bytes_allocated"].toDouble() / 1024, o["working_bytes"].toDouble() / 1024,
            o.contains("tracker_working_bytes")
                ? qPrintable(QString::number(o["tracker_working_bytes"].toDouble() / 1024, 'f', 1))
                : "-",
            o["path_bytes"].toDouble() / 1024, o["path_length_rad"].toDouble(NAN),
            o["max_joint_step_rad"].toDouble(NAN), o["min_clearance"].toDouble(NAN));
    }
}

// A value at quantile q (0..1) of v, by the nearest rank; NaN when empty.
double quantile(std::vector<double> v, double q) {
    if (v.empty()) return std::nan("");
    std::sort(v.begin(), v.end());
    const auto k = static_cast<size_t>(std::ceil(q * static_cast<double>(v.size())));
    return v[std::min(v.size() - 1, k == 0 ? 0 : k - 1)];
}

// Over the scenarios, per planner: scenarios with a verified run, the median and p90 of the scenarios'
// median times to the first verified path, and (hppm-tune) the stages summed over every run.
QJsonArray summaryJson(const std::vector<std::string>& planners, const QJsonArray& rows) {
    QJsonArray out;
    for (const auto& pl : planners) {
        const QString name = QString::fromStdString(pl);
        std::vector<double> wall, cpu;
        int scenes = 0, runs = 0, verified = 0;
        QJsonObject stages;
        for (const auto& rv : rows) {
            const QJsonObject o = rv.toObject();
            if (o["planner"].toString() != name) continue;
            ++scenes;
            runs += o["runs"].toInt();
            verified += o["verified"].toInt();
            if (o["verified"].toInt() > 0) {
                wall.push_back(o["time_to_verified_path_ms"].toObject()["median"].toDouble());
                cpu.push_back(o["cpu_ms"].toObject()["median"].toDouble());
            }
            const QJsonObject st = o["tune_stages_s"].toObject();
            for (auto it = st.begin(); it != st.end(); ++it)
                stages[it.key()] = stages[it.key()].toDouble() + it.value().toDouble();
        }
        QJsonObject s{{"planner", name},
                      {"scenarios", scenes},
                      {"scenarios_verified", static_cast<int>(wall.size())},
                      {"runs", runs},
                      {"runs_verified", verified},
                      {"median_ms", num(quantile(wall, 0.5))},
                      {"p90_ms", num(quantile(wall, 0.9))},
                      {"max_ms", num(quantile(wall, 1.0))},
                      {"cpu_median_ms", num(quantile(cpu, 0.5))}};
        if (!stages.isEmpty()) s["tune_stages_s"] = stages;
        out.append(s);
    }
    return out;
}

void printSummary(const QJsonArray& summary) {
    std::printf("\nover the scenarios (each scenario's median time to the first verified path):\n");
    std::printf("%-16s %12s %12s %10s %10s %10s %12s\n", "planner", "scenarios", "runs", "median ms",
                "p90 ms", "max ms", "cpu med ms");
    for (const auto& v : summary) {
        const QJsonObject o = v.toObject();
        const QString sc = QString("%1/%2").arg(o["scenarios_verified"].toInt()).arg(o["scenarios"].toInt());
        const QString rn = QString("%1/%2").arg(o["runs_verified"].toInt()).arg(o["runs"].toInt());
        std::printf("%-16s %12s %12s %10s %10s %10s %12s\n", qPrintable(o["planner"].toString()),
                    qPrintable(sc), qPrintable(rn), fmtMs(o["median_ms"].toDouble(NAN)).c_str(),
                    fmtMs(o["p90_ms"].toDouble(NAN)).c_str(), fmtMs(o["max_ms"].toDouble(NAN)).c_str(),
                    fmtMs(o["cpu_median_ms"].toDouble(NAN)).c_str());
    }
    for (const auto& v : summary) {
        const QJsonObject o = v.toObject();
        if (!o.contains("tune_stages_s")) continue;
        std::printf("\n%s, where the time went (s, summed over every run):\n",
                    qPrintable(o["planner"].toString()));
        const QJsonObject st = o["tune_stages_s"].toObject();
        tune::TuneStages order;  // the stages in pipeline order, named as hppm tune --verbose names them
        for (const auto& r : order.rows())
            std::printf("  %-44s %9.3f\n", r.name, st[QString::fromLatin1(r.key)].toDouble());
    }
}

QByteArray csvOf(const QJsonArray& rows) {
    QByteArray out(
        "scenario,planner,dof,obstacles,runs,verified,total_ms_median,total_ms_min,total_ms_max,plan_ms_"
        "median,"
        "verify_ms_median,cpu_ms_median,steps,corrector_iterations,h_evaluations,jacobian_evaluations,"
        "validity_checks,"
        "motion_checks,heap_allocations,heap_bytes_allocated,heap_peak_bytes,working_bytes,rows,path_bytes,"
        "path_length_rad,max_joint_step_rad,min_clearance\n");
    for (const auto& rv : rows) {
        const QJsonObject o = rv.toObject();
        auto d = [&](const QJsonValue& v) {
            return v.isDouble() ? QByteArray::number(v.toDouble(), 'g', 10) : QByteArray();
        };
        QList<QByteArray> c{o["scenario"].toString().toUtf8(),
                            o["planner"].toString().toUtf8(),
                            d(o["dof"]),
                            d(o["obstacles"]),
                            d(o["runs"]),
                            d(o["verified"]),
                            d(o["time_to_verified_path_ms"].toObject()["median"]),
                            d(o["time_to_verified_path_ms"].toObject()["min"]),
                            d(o["time_to_verified_path_ms"].toObject()["max"]),
                            d(o["plan_ms"].toObject()["median"]),
                            d(o["verify_ms"].toObject()["median"]),
                            d(o["cpu_ms"].toObject()["median"])};
        for (const char* k :
             {"steps", "corrector_iterations", "h_evaluations", "jacobian_evaluations", "validity_checks",
              "motion_checks", "heap_allocations", "heap_bytes_allocated", "heap_peak_bytes", "working_bytes",
              "rows", "path_bytes", "path_length_rad", "max_joint_step_rad", "min_clearance"}) {
            c.push_back(d(o[k]));
        }
        out += c.join(',') + '\n';
    }
    return out;
}

}  // namespace

// The scaling family: time per sphere vs links (4 obstacles) and vs obstacles (10 links).
int runScaling(const std::vector<std::string>& planners, int repeat, const QString& plotFile,
               const QString& jsonFile) {
    struct Point {
        int sweep;  // 0 = links sweep, 1 = obstacles sweep
        int links, obstacles;
        std::string planner;
        int steps;
        double planMs, usPerStep, verifyMs;
        bool verified;
    };
    std::vector<Point> pts;
    auto measure = [&](int sweep, int v, int m) {
        const Scenario s = corridorScenario(v, m);
        if (auto issue = validateScenario(s)) {
            std::fprintf(stderr, "hppm: %s: %s\n", s.name.c_str(), issue->text().c_str());
            return;
        }
        for (const auto& pl : planners) {
            runHppm(s, pl, 0.02);
            std::vector<double> t, tv;
            Run last;
            for (int i = 0; i < repeat; ++i) {
                last = runHppm(s, pl, 0.02);
                t.push_back(last.planSeconds * 1e3);
                tv.push_back(last.verifySeconds * 1e3);
            }
            const double med = stats(t).median;
            pts.push_back({sweep, v, m, pl, last.steps, med, med * 1e3 / std::max(1, last.steps),
                           stats(tv).median, last.verified});
        }
    };
    const std::vector<int> linkCounts{3, 5, 10, 20, 40, 80}, obstacleCounts{1, 2, 4, 8, 16, 32};
    for (int v : linkCounts) measure(0, v, 4);
    for (int m : obstacleCounts) measure(1, 10, m);
    std::printf("%-7s %-9s %-12s %6s %10s %10s %10s %8s\n", "links", "obstacles", "planner", "steps",
                "plan ms", "us/step", "verify ms", "verified");
    for (const auto& q : pts) {
        std::printf("%-7d %-9d %-12s %6d %10.4f %10.3f %10.4f %8s\n", q.links, q.obstacles, q.planner.c_str(),
                    q.steps, q.planMs, q.usPerStep, q.verifyMs, q.verified ? "yes" : "no");
    }
    if (!jsonFile.isEmpty()) {
        QJsonArray a;
        for (const auto& q : pts) {
            a.append(QJsonObject{{"links", q.links},
                                 {"obstacles", q.obstacles},
                                 {"planner", QString::fromStdString(q.planner)},
                                 {"steps", q.steps},
                                 {"plan_ms_median", q.planMs},
                                 {"us_per_step", q.usPerStep},
                                 {"verify_ms_median", q.verifyMs},
                                 {"verified", q.verified}});
        }
        const QByteArray j =
            QJsonDocument(QJsonObject{{"format", "hppm-bench-scaling"}, {"repeat", repeat}, {"results", a}})
                .toJson(QJsonDocument::Indented);
        if (jsonFile == QLatin1String("-")) {
            std::fwrite(j.constData(), 1, static_cast<size_t>(j.size()), stdout);
        } else if (const auto err = io::saveJson(j, jsonFile); !err.empty()) {
            return inputError(err);
        }
    }
    if (!plotFile.isEmpty()) {
        std::vector<ScalingSeries> series;
        for (const auto& pl : planners) {
            ScalingSeries byLinks{pl + " vs links (4 obstacles)", true, {}, {}};
            ScalingSeries byObs{pl + " vs obstacles (10 links)", false, {}, {}};
            for (const auto& q : pts) {
                if (q.planner != pl) continue;
                ScalingSeries& ser = q.sweep == 0 ? byLinks : byObs;
                ser.x.push_back(q.sweep == 0 ? q.links : q.obstacles);
                ser.y.push_back(q.usPerStep);
            }
            series.push_back(byLinks);
            series.push_back(byObs);
        }
        const std::string err = plotScaling(series, plotFile);
        if (!err.empty()) return inputError(err);
    }
    return kOk;
}

namespace {

const std::vector<std::string> kHppmPlanners{"hppm", "hppm-newton", "hppm-fast", "hppm-plane"};

struct BenchArgs {
    int repeat = 50, omplRepeat = 50;
    double timeLimit = 10, maxStep = 0.02;
    double tuneBudget = 20;  // hppm-tune's budget per run
    qulonglong seed = 1;
    std::vector<std::string> planners;
    bool scaling = false;
    bool paper = false;                // --paper: only the fixed-radius hppm planners
    QString plot, json, csv, omplLog;  // empty = not asked for
    QStringList names;                 // the scenarios (default: every built-in)
};

// The planners asked for by name (default: every one this build has); "" or the error.
std::string parsePlanners(const QStringList& asked, std::vector<std::string>& out) {
    if (asked.isEmpty()) {
        out = kHppmPlanners;
        for (const auto& b : sampling::baselinePlanners()) out.push_back("ompl:" + b);
        return {};
    }
    const auto bl = sampling::baselinePlanners();
    for (const QString& name : asked) {
        const std::string n = name.toStdString();
        const bool known = std::find(kHppmPlanners.begin(), kHppmPlanners.end(), n) != kHppmPlanners.end() ||
                           n == kTunePlanner;
        const bool ompl = n.rfind("ompl:", 0) == 0;
        if (!known && !(ompl && std::find(bl.begin(), bl.end(), n.substr(5)) != bl.end())) {
            if (ompl && !sampling::baselinesAvailable())
                return "--planner: " + n + ": this build has no OMPL (install libompl-dev, reconfigure)";
            return "--planner: unknown planner '" + n +
                   "' (hppm, hppm-newton, hppm-fast, hppm-plane, hppm-tune, ompl:RRTConnect, ompl:RRT, "
                   "ompl:PRM, ompl:KPIECE1, ompl:BiTRRT, ompl:EST)";
        }
        out.push_back(n);
    }
    return {};
}

// Parses and checks the options; an exit code when the command must stop here.
std::optional<int> parseBenchArgs(const QStringList& args, BenchArgs& a) {
    QCommandLineParser p;
    addHelp(
        p,
        QStringLiteral(
            "hppm bench [SCENARIO...]: time the planners side by side (default: every built-in, every "
            "planner).\n"
            "Per scenario and planner: verified runs, time to the first verified path (median/min/max), "
            "planning\n"
            "and verification time, spheres, corrector iterations, H and Jacobian evaluations, heap "
            "allocations\n"
            "and working memory (allocation hook), path bytes, joint-space length, max joint step, exact "
            "clearance.\n"
            "Planners: hppm, hppm-newton, hppm-fast, hppm-plane, and ompl:RRTConnect, ompl:RRT, ompl:PRM,\n"
            "ompl:KPIECE1, ompl:BiTRRT, ompl:EST when built with OMPL. --scaling runs the generated corridor "
            "family instead.\n"
            "hppm-tune (only when asked for): a new scene's first verified path, its own settings planned "
            "first,\n"
            "then hppm tune within --tune-budget-s; cold like OMPL (no warm-up), its per-stage times in the "
            "JSON.\n"
            "With several scenarios: per planner, the median over the scenarios of each one's median."));
    p.addPositionalArgument(QStringLiteral("scenario"), QStringLiteral("scenario files or built-in names"),
                            QStringLiteral("[SCENARIO...]"));
    QCommandLineOption repeat(QStringLiteral("repeat"),
                              QStringLiteral("measured runs per planner (default 50)"), QStringLiteral("N"),
                              QStringLiteral("50"));
    QCommandLineOption omplRepeat(QStringLiteral("ompl-repeat"),
                                  QStringLiteral("measured runs per OMPL planner and of hppm-tune (default: "
                                                 "--repeat)"),
                                  QStringLiteral("N"));
    QCommandLineOption planner(QStringLiteral("planner"),
                               QStringLiteral("planner to run (repeatable; default all)"),
                               QStringLiteral("P"));
    QCommandLineOption json(QStringLiteral("json"),
                            QStringLiteral("write the results as JSON to FILE (- = stdout)"),
                            QStringLiteral("FILE"));
    QCommandLineOption csv(QStringLiteral("csv"), QStringLiteral("write the results as CSV to FILE"),
                           QStringLiteral("FILE"));
    QCommandLineOption timeLimit(QStringLiteral("time-limit"),
                                 QStringLiteral("OMPL time limit per run, seconds (default 10)"),
                                 QStringLiteral("S"), QStringLiteral("10"));
    QCommandLineOption step(
        QStringLiteral("step"),
        QStringLiteral("max joint step every path is held to = the hppm sphere radius (default 0.02)"),
        QStringLiteral("RAD"), QStringLiteral("0.02"));
    QCommandLineOption tuneBudget(
        QStringLiteral("tune-budget-s"),
        QStringLiteral("hppm-tune: the tuning budget per run, seconds (default 20)"), QStringLiteral("B"),
        QStringLiteral("20"));
    QCommandLineOption seed(
        QStringLiteral("seed"),
        QStringLiteral("OMPL base seed; hppm-tune's run i uses tuner seed S + i (default 1)"),
        QStringLiteral("N"), QStringLiteral("1"));
    QCommandLineOption scaling(
        QStringLiteral("scaling"),
        QStringLiteral("run the scaling family (corridor, links 3..80, obstacles 1..32)"));
    QCommandLineOption plot(QStringLiteral("plot"),
                            QStringLiteral("with --scaling: write a PNG plot to FILE"),
                            QStringLiteral("FILE.png"));
    QCommandLineOption paper(
        QStringLiteral("paper"),
        QStringLiteral("only the paper's fixed-radius hppm planners (hppm, hppm-newton, hppm-plane) besides "
                       "OMPL's; hppm-fast is the default planner's configuration (adaptive radius)"));
    QCommandLineOption omplLog(
        QStringLiteral("ompl-log"),
        QStringLiteral("write the runs in OMPL's benchmark log format to FILE (ompl_benchmark_statistics, "
                       "Planner Arena); one file per scenario: FILE, or FILE-<scenario>.log with several"),
        QStringLiteral("FILE"));
    p.addOptions({repeat, omplRepeat, planner, json, csv, timeLimit, tuneBudget, step, seed, scaling, plot,
                  paper, omplLog});
    p.process(args);

    Options o(p);
    a.repeat = o.number(repeat, 1, 100000);
    a.omplRepeat = o.number(omplRepeat, closed(1, 100000), a.repeat);
    a.timeLimit = o.number(timeLimit, leftOpen(0, 3600));
    a.tuneBudget = o.number(tuneBudget, leftOpen(0, 3600));
    a.maxStep = o.number(step, leftOpen(0, 1));
    a.seed = o.number(seed, atLeast<qulonglong>(1));
    a.scaling = o.flag(scaling);
    if (o.isSet(plot) && !a.scaling) o.reject(plot, "needs --scaling");
    if (o.isSet(omplLog) && a.scaling) o.reject(omplLog, "not with --scaling");
    a.paper = o.flag(paper);
    if (a.paper && o.isSet(planner)) o.reject(paper, "not with --planner");
    if (!o.ok()) return o.fail();
    if (const std::string e = parsePlanners(p.values(planner), a.planners); !e.empty()) return inputError(e);
    if (a.paper) std::erase(a.planners, std::string("hppm-fast"));
    a.plot = p.value(plot);
    a.json = p.value(json);
    a.csv = p.value(csv);
    a.omplLog = p.value(omplLog);
    a.names = p.positionalArguments();
    if (a.names.isEmpty()) a.names = io::builtinScenarioNames();
    return std::nullopt;
}

// Loads and validates every scenario; "" or the error.
std::string loadScenarios(const QStringList& names, std::vector<Scenario>& out) {
    for (const QString& n : names) {
        const auto load = io::loadScenario(n);
        if (!load.ok()) return load.error;
        if (auto issue = validateScenario(*load.scenario)) return n.toStdString() + ": " + issue->text();
        out.push_back(*load.scenario);
        if (out.back().name.empty()) out.back().name = n.toStdString();
    }
    return {};
}

// One row: `planner` on `s`, N measured runs after a warm-up (hppm), or up to N OMPL runs.
Row benchRow(const BenchArgs& a, const QString& name, const Scenario& s, const std::string& pl) {
    Row row;
    row.scenario = name.toStdString();
    row.planner = pl;
    row.dof = s.dof();
    row.obstacles = static_cast<int>(s.obstacles.size());
    const bool hppm = isHppm(pl);
    const int reps = isCold(pl) ? a.omplRepeat : a.repeat;
    if (!isCold(pl)) runHppm(s, pl, a.maxStep);  // warm-up (caches, lazy initialisation)
    const bool tuner = pl == kTunePlanner;
    for (int i = 0; i < reps; ++i) {
        if (tuner) {
            row.runs.push_back(runTune(s, a.maxStep, a.tuneBudget, a.seed + static_cast<qulonglong>(i)));
        } else {
            row.runs.push_back(hppm ? runHppm(s, pl, a.maxStep)
                                    : runOmpl(s, pl.substr(5), a.maxStep, a.timeLimit));
        }
        // A planner that cannot solve within the limit will not in the next runs either: stop early.
        const double limit = tuner ? a.tuneBudget : a.timeLimit;
        if (isCold(pl) && !row.runs.back().verified && row.runs.back().totalSeconds >= limit && i >= 2) break;
    }
    return row;
}

// Every scenario x planner, with the progress line on a terminal. `raw` gets the runs, `seconds` the time
// spent on each scenario.
QJsonArray runTable(const BenchArgs& a, const std::vector<Scenario>& scenarios, std::vector<Row>& raw,
                    std::vector<double>& seconds) {
    QJsonArray rows;
    Progress progress("bench", static_cast<long long>(scenarios.size() * a.planners.size()));
    long long done = 0;
    for (size_t si = 0; si < scenarios.size(); ++si) {
        const QString& name = a.names[static_cast<qsizetype>(si)];
        const auto t0 = Clock::now();
        for (const auto& pl : a.planners) {
            progress.update(done, name.toStdString() + " / " + pl);
            raw.push_back(benchRow(a, name, scenarios[si], pl));
            rows.append(rowJson(raw.back()));
            ++done;
        }
        seconds.push_back(since(t0));
    }
    progress.finish();
    return rows;
}

// OMPL's benchmark log of one scenario's rows (io/BenchmarkLog.h); docs/bench.md lists the properties.
const std::vector<std::string> kLogStatuses{
    "verified", "unsafe",           "not_solved", "other_root", "returned_below_zero",
    "diverged", "corrector_failed", "max_steps",  "cancelled",  "invalid_input"};

io::BenchmarkLog omplLog(const BenchArgs& a, const Scenario& s, const QString& name,
                         const std::vector<Row>& rows, double seconds, const std::string& date) {
    io::BenchmarkLog log;
    log.version = HPPM_VERSION;
    log.experiment = name.toStdString();
    log.experimentProperties = {{"links INTEGER", std::to_string(s.dof())},
                                {"obstacles INTEGER", std::to_string(s.obstacles.size())}};
    log.host = QSysInfo::machineHostName().toStdString();
    log.date = date;
    log.setup = "hppm bench " + name.toStdString() + ": --repeat " + std::to_string(a.repeat) +
                " --ompl-repeat " + std::to_string(a.omplRepeat) + " --step " + io::logNumber(a.maxStep) +
                " --time-limit " + io::logNumber(a.timeLimit) + " --seed " + std::to_string(a.seed) +
                "; OMPL " + (sampling::baselineVersion().empty() ? "none" : sampling::baselineVersion()) +
                "\n" + io::toJson(s).toStdString();
    log.cpuinfo = (QSysInfo::prettyProductName() + " " + QSysInfo::currentCpuArchitecture()).toStdString();
    log.seed = static_cast<unsigned long>(a.seed);
    log.timeLimit = a.timeLimit;
    log.runsPerPlanner = a.repeat;
    log.totalSeconds = seconds;
    log.enums = {{"hppm_status", kLogStatuses}};
    for (const Row& row : rows) {
        io::BenchmarkLog::Planner p;
        p.name = row.planner;
        p.common = {{"max_joint_step", io::logNumber(a.maxStep)}};
        if (!isHppm(row.planner)) p.common.push_back({"time_limit", io::logNumber(a.timeLimit)});
        p.properties = {"time REAL",
                        "solved BOOLEAN",
                        "approximate solution BOOLEAN",
                        "correct solution BOOLEAN",
                        "hppm_status ENUM",
                        "plan time REAL",
                        "verify time REAL",
                        "cpu time REAL",
                        "memory REAL",
                        "solution length REAL",
                        "solution clearance REAL",
                        "solution segments INTEGER",
                        "steps INTEGER"};
        for (const Run& r : row.runs) {
            const auto st = std::find(kLogStatuses.begin(), kLogStatuses.end(), r.status);
            const std::string ok = r.verified ? "1" : "0";
            p.runs.push_back({io::logNumber(r.totalSeconds), ok, "0", ok,
                              std::to_string(st - kLogStatuses.begin()), io::logNumber(r.planSeconds),
                              io::logNumber(r.verifySeconds), io::logNumber(r.cpuSeconds),
                              io::logNumber(static_cast<double>(r.heap.peak) / (1024.0 * 1024.0)),
                              r.verified ? io::logNumber(r.pathLength) : "",
                              r.verified ? io::logNumber(r.minClearance) : "",
                              r.rows > 0 ? std::to_string(r.rows - 1) : "", std::to_string(r.steps)});
        }
        log.planners.push_back(std::move(p));
    }
    return log;
}

// Where scenario k's log goes: the file itself for one scenario, FILE-<name>.log for several.
QString omplLogPath(const QString& file, const QString& name, size_t scenarios) {
    if (scenarios == 1) return file;
    QString stem = file;
    if (stem.endsWith(QLatin1String(".log"))) stem.chop(4);
    QString safe = QFileInfo(name).completeBaseName();
    for (QChar& c : safe) {
        if (!c.isLetterOrNumber() && c != QLatin1Char('-') && c != QLatin1Char('_')) c = QLatin1Char('_');
    }
    return stem + QLatin1Char('-') + safe + QStringLiteral(".log");
}

std::string writeOmplLogs(const BenchArgs& a, const std::vector<Scenario>& scenarios,
                          const std::vector<Row>& raw, const std::vector<double>& seconds,
                          const std::string& date) {
    const size_t per = a.planners.size();
    for (size_t si = 0; si < scenarios.size(); ++si) {
        const QString& name = a.names[static_cast<qsizetype>(si)];
        const std::vector<Row> rows(raw.begin() + static_cast<long>(si * per),
                                    raw.begin() + static_cast<long>((si + 1) * per));
        const QString path = omplLogPath(a.omplLog, name, scenarios.size());
        const auto text = io::benchmarkLogText(omplLog(a, scenarios[si], name, rows, seconds[si], date));
        if (auto err = io::saveBytes(text, path); !err.empty()) return err;
        std::printf("wrote %s (OMPL benchmark log)\n", qPrintable(path));
    }
    return {};
}

// The JSON and CSV files asked for; "" or the error.
std::string writeBenchFiles(const BenchArgs& a, const QJsonArray& rows) {
    QJsonObject doc;
    doc["format"] = "hppm-bench";
    doc["repeat"] = a.repeat;
    doc["ompl_repeat"] = a.omplRepeat;
    doc["max_joint_step_rad"] = a.maxStep;
    doc["ompl_time_limit_s"] = a.timeLimit;
    doc["tune_budget_s"] = a.tuneBudget;
    if (a.names.size() > 1) doc["summary"] = summaryJson(a.planners, rows);
    doc["ompl_seed"] = static_cast<double>(a.seed);
    doc["ompl_version"] = QString::fromStdString(sampling::baselineVersion());
    doc["machine"] = QSysInfo::prettyProductName() + " " + QSysInfo::currentCpuArchitecture();
    doc["results"] = rows;
    if (!a.json.isEmpty()) {
        const QByteArray j = QJsonDocument(doc).toJson(QJsonDocument::Indented);
        if (a.json == QLatin1String("-")) {
            std::fwrite(j.constData(), 1, static_cast<size_t>(j.size()), stdout);
        } else if (auto err = io::saveJson(j, a.json); !err.empty()) {
            return err;
        }
    }
    if (!a.csv.isEmpty()) return io::saveBytes(csvOf(rows), a.csv);
    return {};
}

}  // namespace

int cmdBench(const QStringList& args) {
    BenchArgs a;
    if (const auto exit = parseBenchArgs(args, a)) return *exit;
    sampling::seedBaselines(static_cast<unsigned long>(a.seed));
    if (a.scaling) {
        std::vector<std::string> hp;
        for (const auto& n : a.planners) {
            if (isHppm(n)) hp.push_back(n);
        }
        return runScaling(hp.empty() ? kHppmPlanners : hp, a.repeat, a.plot, a.json);
    }
    std::vector<Scenario> scenarios;
    if (const std::string e = loadScenarios(a.names, scenarios); !e.empty()) return inputError(e);
    const std::string date = QDateTime::currentDateTime().toString(Qt::ISODate).toStdString();
    std::vector<Row> raw;
    std::vector<double> seconds;
    const QJsonArray rows = runTable(a, scenarios, raw, seconds);
    printTable(rows);
    if (a.names.size() > 1) printSummary(summaryJson(a.planners, rows));
    if (const std::string e = writeBenchFiles(a, rows); !e.empty()) return inputError(e);
    if (!a.omplLog.isEmpty()) {
        if (const std::string e = writeOmplLogs(a, scenarios, raw, seconds, date); !e.empty())
            return inputError(e);
    }
    return kOk;
}

}  // namespace hppm::cli
