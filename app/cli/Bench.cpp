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
#include "BenchReport.h"
#include "BenchRun.h"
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

using benchcmd::Clock;
using benchcmd::csvOf;
using benchcmd::isCold;
using benchcmd::isHppm;
using benchcmd::kTunePlanner;
using benchcmd::printSummary;
using benchcmd::printTable;
using benchcmd::Row;
using benchcmd::rowJson;
using benchcmd::Run;
using benchcmd::runHppm;
using benchcmd::runOmpl;
using benchcmd::runTune;
using benchcmd::since;
using benchcmd::stats;
using benchcmd::summaryJson;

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
// hppm bench's options.
struct BenchFlags {
    const QCommandLineOption repeat{QStringLiteral("repeat"),
                                    QStringLiteral("measured runs per planner (default 50)"),
                                    QStringLiteral("N"), QStringLiteral("50")};
    const QCommandLineOption omplRepeat{
        QStringLiteral("ompl-repeat"),
        QStringLiteral("measured runs per OMPL planner and of hppm-tune (default: "
                       "--repeat)"),
        QStringLiteral("N")};
    const QCommandLineOption planner{QStringLiteral("planner"),
                                     QStringLiteral("planner to run (repeatable; default all)"),
                                     QStringLiteral("P")};
    const QCommandLineOption json{QStringLiteral("json"),
                                  QStringLiteral("write the results as JSON to FILE (- = stdout)"),
                                  QStringLiteral("FILE")};
    const QCommandLineOption csv{QStringLiteral("csv"), QStringLiteral("write the results as CSV to FILE"),
                                 QStringLiteral("FILE")};
    const QCommandLineOption timeLimit{QStringLiteral("time-limit"),
                                       QStringLiteral("OMPL time limit per run, seconds (default 10)"),
                                       QStringLiteral("S"), QStringLiteral("10")};
    const QCommandLineOption step{
        QStringLiteral("step"),
        QStringLiteral("max joint step every path is held to = the hppm sphere radius (default 0.02)"),
        QStringLiteral("RAD"), QStringLiteral("0.02")};
    const QCommandLineOption tuneBudget{
        QStringLiteral("tune-budget-s"),
        QStringLiteral("hppm-tune: the tuning budget per run, seconds (default 20)"), QStringLiteral("B"),
        QStringLiteral("20")};
    const QCommandLineOption seed{
        QStringLiteral("seed"),
        QStringLiteral("OMPL base seed; hppm-tune's run i uses tuner seed S + i (default 1)"),
        QStringLiteral("N"), QStringLiteral("1")};
    const QCommandLineOption scaling{
        QStringLiteral("scaling"),
        QStringLiteral("run the scaling family (corridor, links 3..80, obstacles 1..32)")};
    const QCommandLineOption plot{QStringLiteral("plot"),
                                  QStringLiteral("with --scaling: write a PNG plot to FILE"),
                                  QStringLiteral("FILE.png")};
    const QCommandLineOption paper{
        QStringLiteral("paper"),
        QStringLiteral("only the paper's fixed-radius hppm planners (hppm, hppm-newton, hppm-plane) besides "
                       "OMPL's; hppm-fast is the default planner's configuration (adaptive radius)")};
    const QCommandLineOption omplLog{
        QStringLiteral("ompl-log"),
        QStringLiteral("write the runs in OMPL's benchmark log format to FILE (ompl_benchmark_statistics, "
                       "Planner Arena); one file per scenario: FILE, or FILE-<scenario>.log with several"),
        QStringLiteral("FILE")};
    QList<QCommandLineOption> all() const {
        return {repeat,     omplRepeat, planner, json, csv,   timeLimit, step,
                tuneBudget, seed,       scaling, plot, paper, omplLog};
    }
};

QString benchHelp() {
    return QStringLiteral(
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
        "With several scenarios: per planner, the median over the scenarios of each one's median.");
}

std::optional<int> parseBenchArgs(const QStringList& args, BenchArgs& a) {
    QCommandLineParser p;
    addHelp(p, benchHelp());
    p.addPositionalArgument(QStringLiteral("scenario"), QStringLiteral("scenario files or built-in names"),
                            QStringLiteral("[SCENARIO...]"));
    const BenchFlags f;
    p.addOptions(f.all());
    p.process(args);

    Options o(p);
    a.repeat = o.number(f.repeat, 1, 100000);
    a.omplRepeat = o.number(f.omplRepeat, closed(1, 100000), a.repeat);
    a.timeLimit = o.number(f.timeLimit, leftOpen(0, 3600));
    a.tuneBudget = o.number(f.tuneBudget, leftOpen(0, 3600));
    a.maxStep = o.number(f.step, leftOpen(0, 1));
    a.seed = o.number(f.seed, atLeast<qulonglong>(1));
    a.scaling = o.flag(f.scaling);
    if (o.isSet(f.plot) && !a.scaling) o.reject(f.plot, "needs --scaling");
    if (o.isSet(f.omplLog) && a.scaling) o.reject(f.omplLog, "not with --scaling");
    a.paper = o.flag(f.paper);
    if (a.paper && o.isSet(f.planner)) o.reject(f.paper, "not with --planner");
    if (!o.ok()) return o.fail();
    if (const std::string e = parsePlanners(p.values(f.planner), a.planners); !e.empty())
        return inputError(e);
    if (a.paper) std::erase(a.planners, std::string("hppm-fast"));
    a.plot = p.value(f.plot);
    a.json = p.value(f.json);
    a.csv = p.value(f.csv);
    a.omplLog = p.value(f.omplLog);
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
