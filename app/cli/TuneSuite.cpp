// hppm tune-suite: the auto-tuner on a generated suite of connected random scenarios. Reports how often
// plain planning (default aux rows, the generator's P) reaches a verified path, how often `hppm tune` does
// within its budget, the tuning time distribution, and OMPL RRTConnect on the same scenarios when built in.

#include "TuneSuite.h"

#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <tuple>

#include "Cli.h"
#include "PlainChecks.h"
#include "Progress.h"
#include "hppm/geometry/Validity.h"
#include "hppm/io/Save.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/sampling/Sampling.h"
#include "hppm/tune/AutoTune.h"
#include "hppm/tune/Suite.h"

namespace hppm::cli {

using suite::Entry;
using suite::printRow;
using suite::printSummary;
using suite::SuiteArgs;
using suite::tally;
using suite::Totals;
using suite::writeJson;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Joint-space length (sum of 2-norms of the steps) and largest single-angle step of a path, radians.
std::pair<double, double> pathMeasures(const std::vector<Vec>& rows) {
    double len = 0, step = 0;
    for (size_t i = 0; i + 1 < rows.size(); ++i) {
        len += (rows[i + 1] - rows[i]).norm();
        step = std::max(step, (rows[i + 1] - rows[i]).lpNorm<Eigen::Infinity>());
    }
    return {len, step};
}

// --family's help: the families of scenes (tune::SuiteFamily).
QString familyHelp() {
    return QStringLiteral(
        "connected (plane-certified, the default), user (user-like scenes kept when OMPL\n"
        "RRTConnect solves them within --solvable-s), maze (10-20 link mazes built around a\n"
        "verified detour), clutter (the harder user family: 5-10 links, 5-9 obstacles, boxed-in\n"
        "start and goal; kept when OMPL solves them), limits (3 links within the CataLyst-5\n"
        "profile's joint limits; kept when OMPL, with the same limits, solves them) or self (4-8\n"
        "folded links with self-collision on; kept when OMPL, with the same rule, solves them)");
}

// Parses and checks the options; an exit code when the command must stop here.
std::optional<int> parseSuiteArgs(const QStringList& args, SuiteArgs& a) {
    QCommandLineParser p;
    addHelp(
        p, QStringLiteral(
               "hppm tune-suite --count N --seed S: generate N random scenarios (3-12 links, 1-6 obstacles,\n"
               "start and goal connected by an exactly verified path), then plan each with plain settings\n"
               "(default aux rows, the generator's P), tune it with `hppm tune` within --budget-s, and run\n"
               "OMPL RRTConnect when built in. Prints the success rates and the tuning time distribution.\n"
               "Exit 0 = the suite ran (whatever the rates), 2 = bad input."));
    QCommandLineOption count(QStringLiteral("count"), QStringLiteral("scenarios (default 50)"),
                             QStringLiteral("N"), QStringLiteral("50"));
    QCommandLineOption seed(QStringLiteral("seed"), QStringLiteral("suite seed (default 1)"),
                            QStringLiteral("S"), QStringLiteral("1"));
    QCommandLineOption budget(QStringLiteral("budget-s"),
                              QStringLiteral("tuning budget per scenario in seconds (default 10)"),
                              QStringLiteral("B"), QStringLiteral("10"));
    QCommandLineOption planLimit(QStringLiteral("plan-s"),
                                 QStringLiteral("time limit of a plain plan in seconds (default 10)"),
                                 QStringLiteral("T"), QStringLiteral("10"));
    QCommandLineOption omplLimit(
        QStringLiteral("ompl-s"),
        QStringLiteral("OMPL RRTConnect time limit per scenario in seconds (default 5)"), QStringLiteral("T"),
        QStringLiteral("5"));
    QCommandLineOption lpRows(
        QStringLiteral("lp-rows"),
        QStringLiteral("cap on the tuner's LP rows (default 3000; see hppm tune --lp-rows)"),
        QStringLiteral("N"), QStringLiteral("3000"));
    QCommandLineOption split(QStringLiteral("split"),
                             QStringLiteral("accepted for compatibility: via poses are inserted by default"));
    QCommandLineOption noSplit(QStringLiteral("no-split"),
                               QStringLiteral("tune without inserting via poses (hppm tune --no-split)"));
    QCommandLineOption noGuide(QStringLiteral("no-guide"),
                               QStringLiteral("tune without OMPL guide paths (hppm tune --no-guide)"));
    QCommandLineOption family(QStringLiteral("family"), familyHelp(), QStringLiteral("F"),
                              QStringLiteral("connected"));
    QCommandLineOption solvable(
        QStringLiteral("solvable-s"),
        QStringLiteral("user, clutter and limits: OMPL's time limit for keeping a scene (default 10)"),
        QStringLiteral("T"), QStringLiteral("10"));
    QCommandLineOption json(QStringLiteral("json"),
                            QStringLiteral("write every result and the summary to FILE"),
                            QStringLiteral("FILE"));
    QCommandLineOption save(QStringLiteral("save"), QStringLiteral("write each generated scenario to DIR"),
                            QStringLiteral("DIR"));
    p.addOptions({count, seed, budget, planLimit, omplLimit, lpRows, split, noSplit, noGuide, family,
                  solvable, json, save});
    p.process(args);
    if (!p.positionalArguments().isEmpty())
        return usageError(p, QStringLiteral("tune-suite takes no arguments"));
    Options o(p);
    a.n = o.number(count, 1, 10000);
    a.sd = o.number(seed, atLeast<qulonglong>(0));
    a.b = o.number(budget, leftOpen(0, 86400));
    a.pl = o.number(planLimit, leftOpen(0, 86400));
    a.ol = o.number(omplLimit, leftOpen(0, 86400));
    a.rowCap = o.number(lpRows, atLeast(0));
    a.fam = o.choice(family,
                     {{"connected", tune::SuiteFamily::Connected},
                      {"user", tune::SuiteFamily::UserLike},
                      {"maze", tune::SuiteFamily::Maze},
                      {"clutter", tune::SuiteFamily::Clutter},
                      {"limits", tune::SuiteFamily::Limits},
                      {"self", tune::SuiteFamily::SelfCollision}},
                     tune::SuiteFamily::Connected);
    a.fo.omplSeconds = o.number(solvable, leftOpen(0, 3600));
    if (!o.ok()) return o.fail();
    if (p.isSet(save) && !QDir().mkpath(p.value(save)))
        return inputError("--save: cannot create " + p.value(save).toStdString());
    a.noSplit = p.isSet(noSplit);
    a.noGuide = p.isSet(noGuide);
    if (p.isSet(json)) a.json = p.value(json);
    if (p.isSet(save)) a.save = p.value(save);
    return std::nullopt;
}

// Plain planning with the scenario's own (untuned) settings, within the plain time limit.
void runPlain(const Scenario& s, const SuiteArgs& a, Entry& e) {
    const auto tp = Clock::now();
    const PlanResult pr = plan(s, {}, [&] { return since(tp) > a.pl; });
    e.plainSeconds = since(tp);
    e.plainOk = pr.ok();
    e.plainStatus = since(tp) > a.pl && !pr.ok() ? "time_limit" : statusName(pr.status);
    if (pr.ok()) {
        e.outside += rowsOutsideLimits(s, pr.path);
        e.crossing += placesWhereLinksCross(s, pr.path);
    }
}

// hppm tune within the budget.
void runTune(const Scenario& s, const SuiteArgs& a, Entry& e) {
    tune::TuneOptions to;
    to.seed = a.sd;
    to.budgetSeconds = a.b;
    to.lpMaxRows = a.rowCap;
    to.insertVias = !a.noSplit;
    to.useGuide = !a.noGuide;
    const auto tt = Clock::now();
    const tune::TuneResult tr = tune::autoTune(s, to);
    e.tuneSeconds = since(tt);
    e.tuneOk = tr.ok;
    e.planesTried = tr.counts.planesTried;
    e.planesConnected = tr.counts.planesConnected;
    e.candidates = tr.counts.candidatesTracked;
    e.tuneReason = tr.reason;
    e.vias = tr.viasInserted;
    e.stages = tr.stages;
    if (tr.ok) std::tie(e.tuneLength, e.tuneMaxStep) = pathMeasures(tr.plan.path);
    if (tr.ok) {  // the suite's limits and rule, not the tuned copy's
        e.outside += rowsOutsideLimits(s, tr.plan.path);
        e.crossing += placesWhereLinksCross(s, tr.plan.path);
    }
}

// OMPL RRTConnect, its path checked by the same exact verifier.
void runOmpl(const Scenario& s, const SuiteArgs& a, Entry& e) {
    sampling::BaselineOptions bo;
    bo.timeLimit = a.ol;
    bo.maxJointStep = s.planner.sphereRadius;
    const auto to0 = Clock::now();
    const sampling::BaselineResult br = sampling::planBaseline(s, "RRTConnect", bo);
    bool verified = false;
    if (br.solved) {
        VerifyOptions vo;
        vo.maxJointStep = bo.maxJointStep * (1 + 1e-9);
        verified = Validity::forScenario(s).verify(br.path, &s.start, &s.goal, vo).ok;
    }
    e.omplRun = true;
    e.omplSeconds = since(to0);
    e.omplOk = verified;
    e.omplStatus = verified ? "verified" : (br.solved ? "unsafe" : "not_solved");
    if (verified) std::tie(e.omplLength, e.omplMaxStep) = pathMeasures(br.path);
    if (verified) {
        e.outside += rowsOutsideLimits(s, br.path);
        e.crossing += placesWhereLinksCross(s, br.path);
    }
}

}  // namespace

int cmdTuneSuite(const QStringList& args) {
    SuiteArgs a;
    if (const auto exit = parseSuiteArgs(args, a)) return *exit;
    const bool ompl = sampling::baselinesAvailable();
    if (ompl) sampling::seedBaselines(static_cast<unsigned long>(a.sd) + 1);
    std::vector<Entry> entries;
    int missing = 0;
    const auto tAll = Clock::now();
    char omplText[64] = "not built in";
    if (ompl) std::snprintf(omplText, sizeof omplText, "RRTConnect %g s", a.ol);
    std::printf(
        "suite %s, seed %llu, %d scenarios, tuning budget %g s, plain plan limit %g s, LP rows <= %d, OMPL "
        "%s\n",
        tune::familyName(a.fam), a.sd, a.n, a.b, a.pl, a.rowCap, omplText);
    std::printf("%-18s %5s %4s %5s  %-22s %-34s %s\n", "scenario", "links", "obst", "line", "plain", "tuned",
                "ompl");
    // Entries whose generator found no scene within its caps are skipped and replaced by the next index, so
    // that the suite has `count` scenarios (up to 2 * count indices are tried).
    Progress progress("tune-suite", a.n);
    progress.setMinInterval(0);  // a stage takes seconds: show each
    for (int i = 0; static_cast<int>(entries.size()) < a.n && i < 2 * a.n; ++i) {
        Entry e;
        e.index = i;
        const auto tg = Clock::now();
        const auto gen = tune::familyScenario(a.fam, a.sd, i, a.fo);
        e.generateSeconds = since(tg);
        if (!gen) {
            ++missing;
            std::printf("%s-%llu-%d: no scenario found\n", tune::familyName(a.fam), a.sd, i);
            continue;
        }
        const Scenario& s = gen->scenario;
        e.name = s.name;
        e.links = s.dof();
        e.obstacles = static_cast<int>(s.obstacles.size());
        e.straightLineFree = gen->straightLineFree;
        e.attempts = gen->attempts;
        if (!a.save.isEmpty()) {
            const std::string err = io::saveScenario(
                s, QDir(a.save).filePath(QString::fromStdString(s.name) + QStringLiteral(".json")));
            if (!err.empty()) return inputError(err);
        }
        auto progressLine = [&](const char* what) {
            progress.update(static_cast<long long>(entries.size()), e.name + ": " + what);
        };
        progressLine("plain plan");
        runPlain(s, a, e);
        progressLine("tuning");
        runTune(s, a, e);
        if (ompl) {
            progressLine("OMPL");
            runOmpl(s, a, e);
        }
        progress.clear();
        printRow(e);
        entries.push_back(e);
    }
    progress.finish();
    const Totals t = tally(entries, missing);
    printSummary(a, entries, t, ompl, since(tAll));
    return a.json.isEmpty() ? kOk : writeJson(a, entries, t, ompl, since(tAll));
}

}  // namespace hppm::cli
