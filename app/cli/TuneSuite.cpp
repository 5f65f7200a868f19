// hppm tune-suite: the auto-tuner on a generated suite of connected random scenarios. Reports how often
// plain planning (default aux rows, the generator's P) reaches a verified path, how often `hppm tune` does
// within its budget, the tuning time distribution, and OMPL RRTConnect on the same scenarios when built in.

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
#include "Progress.h"
#include "hppm/geometry/Validity.h"
#include "hppm/io/Save.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/sampling/Sampling.h"
#include "hppm/tune/AutoTune.h"
#include "hppm/tune/Suite.h"

namespace hppm::cli {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Nearest-rank percentile of a non-empty list, q in [0, 1].
double percentile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    const auto n = static_cast<double>(v.size());
    const auto k = static_cast<size_t>(std::clamp(std::ceil(q * n) - 1.0, 0.0, n - 1.0));
    return v[k];
}

struct Entry {
    int index = 0;
    std::string name;
    int links = 0, obstacles = 0;
    bool straightLineFree = false;
    int attempts = 0;
    double generateSeconds = 0;
    bool plainOk = false;
    std::string plainStatus;
    double plainSeconds = 0;
    bool tuneOk = false;
    double tuneSeconds = 0;
    int planesTried = 0, planesConnected = 0, candidates = 0;
    std::string tuneReason;
    int vias = 0;                            // via poses the tuner inserted
    double tuneLength = 0, tuneMaxStep = 0;  // the tuned path: joint-space length, largest joint step (rad)
    bool omplRun = false, omplOk = false;
    double omplSeconds = 0;
    int outside = 0;  // rows of the verified paths (plain, tuned, OMPL) outside the file's joint limits
    double omplLength = 0, omplMaxStep = 0;
    std::string omplStatus;
    tune::TuneStages stages;  // where the tuning time went
};

// Joint-space length (sum of 2-norms of the steps) and largest single-angle step of a path, radians.
std::pair<double, double> pathMeasures(const std::vector<Vec>& rows) {
    double len = 0, step = 0;
    for (size_t i = 0; i + 1 < rows.size(); ++i) {
        len += (rows[i + 1] - rows[i]).norm();
        step = std::max(step, (rows[i + 1] - rows[i]).lpNorm<Eigen::Infinity>());
    }
    return {len, step};
}

QJsonObject timeStats(const std::vector<double>& t) {
    QJsonObject o;
    o["n"] = static_cast<int>(t.size());
    if (t.empty()) return o;
    o["median_s"] = percentile(t, 0.5);
    o["p90_s"] = percentile(t, 0.9);
    o["max_s"] = *std::max_element(t.begin(), t.end());
    return o;
}

std::string timeText(const std::vector<double>& t) {
    if (t.empty()) return "n = 0";
    char buf[160];
    std::snprintf(buf, sizeof buf, "n = %zu, median %.2f s, p90 %.2f s, max %.2f s", t.size(),
                  percentile(t, 0.5), percentile(t, 0.9), *std::max_element(t.begin(), t.end()));
    return buf;
}

// Via poses, path length and largest joint step of the tuned paths, next to OMPL's on the same scenes.
void printTunedDetails(const std::vector<Entry>& entries) {
    int omplOk = 0, both = 0, viaScenes = 0, viaMax = 0;
    std::vector<double> vias, lenRatio, tStep, oStep;
    for (const auto& e : entries) {
        if (e.omplOk) ++omplOk;
        if (e.omplOk && e.tuneOk) ++both;
        if (!e.tuneOk) continue;
        vias.push_back(e.vias);
        viaScenes += e.vias > 0;
        viaMax = std::max(viaMax, e.vias);
        tStep.push_back(e.tuneMaxStep);
        if (e.omplOk && e.omplLength > 0) {
            lenRatio.push_back(e.tuneLength / e.omplLength);
            oStep.push_back(e.omplMaxStep);
        }
    }
    if (omplOk > 0)
        std::printf("hppm tune on the scenes OMPL solved: %d / %d (%.0f %%)\n", both, omplOk,
                    100.0 * both / omplOk);
    if (!vias.empty()) {
        std::printf("via poses inserted (tuned ones): median %.0f, max %d, %d scenes with any\n",
                    percentile(vias, 0.5), viaMax, viaScenes);
        std::printf("max joint step (tuned ones): median %.4f rad\n", percentile(tStep, 0.5));
    }
    if (!lenRatio.empty())
        std::printf(
            "path length tuned / OMPL (both verified, n = %zu): median %.2f, p90 %.2f; OMPL max joint "
            "step median %.4f rad\n",
            lenRatio.size(), percentile(lenRatio, 0.5), percentile(lenRatio, 0.9), percentile(oStep, 0.5));
}

// Per stage over all tuning runs: the sum, its share of all tuning time, and the median and p90 per run.
struct StageSummary {
    std::string key, name;
    double sum = 0, share = 0, median = 0, p90 = 0;
};

std::vector<StageSummary> stageSummary(const std::vector<Entry>& entries) {
    std::vector<StageSummary> out;
    if (entries.empty()) return out;
    double all = 0;
    for (const auto& e : entries) all += e.stages.total;
    const size_t n = entries.front().stages.rows().size();
    for (size_t k = 0; k < n; ++k) {
        StageSummary st;
        std::vector<double> v;
        for (const auto& e : entries) {
            const auto row = e.stages.rows()[k];
            st.key = row.key;
            st.name = row.name;
            v.push_back(row.seconds);
            st.sum += row.seconds;
        }
        st.share = all > 0 ? st.sum / all : 0;
        st.median = percentile(v, 0.5);
        st.p90 = percentile(v, 0.9);
        out.push_back(st);
    }
    return out;
}

// Time to the first verified path on a new scene: plain planning, then (when it fails) hppm tune; next to
// OMPL RRTConnect on the same scenes (its solve, interpolation and the exact check).
struct FirstPath {
    std::vector<double> hppm, ompl;  // seconds, verified runs only
    int hppmOk = 0, omplOk = 0;
    double overrun = 0;  // the largest tuning time beyond the budget (s; <= 0: the budget held)
};

FirstPath firstPath(const std::vector<Entry>& entries, double budget) {
    FirstPath f;
    f.overrun = -budget;
    for (const auto& e : entries) {
        f.overrun = std::max(f.overrun, e.tuneSeconds - budget);
        if (e.plainOk || e.tuneOk) {
            ++f.hppmOk;
            f.hppm.push_back(e.plainOk ? e.plainSeconds : e.plainSeconds + e.tuneSeconds);
        }
        if (e.omplOk) {
            ++f.omplOk;
            f.ompl.push_back(e.omplSeconds);
        }
    }
    return f;
}

void printFirstPath(const std::vector<Entry>& entries, double budget, bool ompl) {
    const FirstPath f = firstPath(entries, budget);
    const auto m = entries.size();
    std::printf("first verified path (plain, then tune): %d / %zu, %s\n", f.hppmOk, m,
                timeText(f.hppm).c_str());
    if (ompl) {
        std::printf("first verified path (OMPL RRTConnect):  %d / %zu, %s\n", f.omplOk, m,
                    timeText(f.ompl).c_str());
        if (!f.hppm.empty() && !f.ompl.empty())
            std::printf("median ratio hppm / OMPL: %.1fx\n",
                        percentile(f.hppm, 0.5) / percentile(f.ompl, 0.5));
    }
    std::printf("budget: the longest tuning run ended %.3f s %s the budget\n", std::abs(f.overrun),
                f.overrun > 0 ? "after" : "before");
}

void printStageSummary(const std::vector<Entry>& entries) {
    const auto rows = stageSummary(entries);
    if (rows.empty()) return;
    std::printf("where the tuning time went (all runs, wall):\n  %-48s %9s %7s %10s %10s\n", "stage", "sum s",
                "share", "median ms", "p90 ms");
    for (const auto& r : rows)
        std::printf("  %-48s %9.3f %6.1f%% %10.2f %10.2f\n", r.name.c_str(), r.sum, 100 * r.share,
                    1e3 * r.median, 1e3 * r.p90);
}

QJsonObject stageSummaryJson(const std::vector<Entry>& entries) {
    QJsonObject o;
    for (const auto& r : stageSummary(entries)) {
        QJsonObject st;
        st["sum_s"] = r.sum;
        st["share"] = r.share;
        st["median_s"] = r.median;
        st["p90_s"] = r.p90;
        o[QString::fromStdString(r.key)] = st;
    }
    return o;
}

struct SuiteArgs {
    int n = 50;
    qulonglong sd = 1;
    double b = 10, pl = 10, ol = 5;
    int rowCap = 3000;
    bool noSplit = false, noGuide = false;
    tune::SuiteFamily fam = tune::SuiteFamily::Connected;
    tune::FamilyOptions fo;
    QString json, save;  // empty = not asked for
};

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
    QCommandLineOption family(
        QStringLiteral("family"),
        QStringLiteral(
            "connected (plane-certified, the default), user (user-like scenes kept when OMPL\n"
            "RRTConnect solves them within --solvable-s), maze (10-20 link mazes built around a\n"
            "verified detour), clutter (the harder user family: 5-10 links, 5-9 obstacles, boxed-in\n"
            "start and goal; kept when OMPL solves them) or limits (3 links within the CataLyst-5\n"
            "profile's joint limits; kept when OMPL, with the same limits, solves them)"),
        QStringLiteral("F"), QStringLiteral("connected"));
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
                      {"limits", tune::SuiteFamily::Limits}},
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

// Rows outside the file's joint limits, by plain arithmetic (the relative angle w[k] - w[parent] against
// Link::limits, no validity seam). Rows inside certify the motions between them (the limits are linear in
// the angles).
int rowsOutsideLimits(const Scenario& s, const std::vector<Vec>& rows) {
    int n = 0;
    for (const Vec& w : rows) {
        for (int k = 0; k < s.dof(); ++k) {
            const Link& l = s.arm.link(k);
            if (!l.limits) continue;
            const double r = w[k] - (l.parent < 0 ? 0.0 : w[l.parent]);
            if (!(r > l.limits->lo && r < l.limits->hi)) {
                ++n;
                break;
            }
        }
    }
    return n;
}

// Plain planning with the scenario's own (untuned) settings, within the plain time limit.
void runPlain(const Scenario& s, const SuiteArgs& a, Entry& e) {
    const auto tp = Clock::now();
    const PlanResult pr = plan(s, {}, [&] { return since(tp) > a.pl; });
    e.plainSeconds = since(tp);
    e.plainOk = pr.ok();
    e.plainStatus = since(tp) > a.pl && !pr.ok() ? "time_limit" : statusName(pr.status);
    if (pr.ok()) e.outside += rowsOutsideLimits(s, pr.path);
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
    if (tr.ok) e.outside += rowsOutsideLimits(s, tr.plan.path);  // the suite's limits, not the tuned copy's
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
    if (verified) e.outside += rowsOutsideLimits(s, br.path);
}

void printRow(const Entry& e) {
    char plain[64], tuned[64], om[64];
    std::snprintf(plain, sizeof plain, "%s %.2fs", e.plainOk ? "verified" : e.plainStatus.c_str(),
                  e.plainSeconds);
    std::snprintf(tuned, sizeof tuned, "%s %.2fs (%d planes, %d via)", e.tuneOk ? "tuned" : "not tuned",
                  e.tuneSeconds, e.planesTried, e.vias);
    std::snprintf(om, sizeof om, "%s %.2fs", e.omplRun ? e.omplStatus.c_str() : "-", e.omplSeconds);
    std::printf("%-18s %5d %4d %5s  %-22s %-34s %s\n", e.name.c_str(), e.links, e.obstacles,
                e.straightLineFree ? "free" : "hit", plain, tuned, om);
    std::fflush(stdout);
}

struct Totals {
    int m = 0, missing = 0, plainOk = 0, tuneOk = 0, omplOk = 0, lineFree = 0, rescued = 0, either = 0;
    int outside = 0;
    std::vector<double> tuneAll, tuneOkTimes;
};

Totals tally(const std::vector<Entry>& entries, int missing) {
    Totals t;
    t.m = static_cast<int>(entries.size());
    t.missing = missing;
    for (const auto& e : entries) {
        t.plainOk += e.plainOk;
        t.tuneOk += e.tuneOk;
        t.omplOk += e.omplOk;
        t.lineFree += e.straightLineFree;
        t.rescued += e.tuneOk && !e.plainOk;
        t.either += e.tuneOk || e.plainOk;
        t.outside += e.outside;
        t.tuneAll.push_back(e.tuneSeconds);
        if (e.tuneOk) t.tuneOkTimes.push_back(e.tuneSeconds);
    }
    return t;
}

void printSummary(const SuiteArgs& a, const std::vector<Entry>& entries, const Totals& t, bool ompl,
                  double seconds) {
    const int m = t.m;
    auto pct = [&](int k) { return m ? 100.0 * k / m : 0.0; };
    std::printf(
        "\nsuite: %d scenarios (%d indices skipped: no connected scene found), %d with a free straight "
        "line\n",
        m, t.missing, t.lineFree);
    std::printf("plain planning (default aux, generator's P): %d / %d verified (%.0f %%)\n", t.plainOk, m,
                pct(t.plainOk));
    std::printf("hppm tune%s (budget %g s): %d / %d verified (%.0f %%), %d that plain planning missed\n",
                a.noSplit ? " --no-split" : "", a.b, t.tuneOk, m, pct(t.tuneOk), t.rescued);
    std::printf("plain planning, else hppm tune: %d / %d verified (%.0f %%)\n", t.either, m, pct(t.either));
    printTunedDetails(entries);
    printFirstPath(entries, a.b, ompl);
    printStageSummary(entries);
    std::printf("tuning time, tuned ones: %s\n", timeText(t.tuneOkTimes).c_str());
    std::printf("tuning time, all runs:   %s\n", timeText(t.tuneAll).c_str());
    if (ompl) {
        std::printf("OMPL RRTConnect (%g s): %d / %d verified (%.0f %%)\n", a.ol, t.omplOk, m, pct(t.omplOk));
    } else {
        std::printf("OMPL: not built in\n");
    }
    std::printf(
        "independent limit check (plain arithmetic on the file's limits): %d rows outside, in the "
        "verified paths\n",
        t.outside);
    std::printf("total %.1f s\n", seconds);
}

QJsonObject entryJson(const Entry& e) {
    QJsonObject r;
    r["name"] = QString::fromStdString(e.name);
    r["links"] = e.links;
    r["obstacles"] = e.obstacles;
    r["straight_line_free"] = e.straightLineFree;
    r["generator_attempts"] = e.attempts;
    r["generate_s"] = e.generateSeconds;
    r["plain_ok"] = e.plainOk;
    r["plain_status"] = QString::fromStdString(e.plainStatus);
    r["plain_s"] = e.plainSeconds;
    r["tune_ok"] = e.tuneOk;
    r["tune_s"] = e.tuneSeconds;
    r["planes_tried"] = e.planesTried;
    r["planes_connected"] = e.planesConnected;
    r["candidates_tracked"] = e.candidates;
    r["tune_reason"] = QString::fromStdString(e.tuneReason);
    r["vias_inserted"] = e.vias;
    r["tune_path_length"] = e.tuneLength;
    r["tune_max_joint_step"] = e.tuneMaxStep;
    r["rows_outside_limits"] = e.outside;
    QJsonObject st;
    for (const auto& row : e.stages.rows())
        st[QString::fromLatin1(row.key) + QStringLiteral("_s")] = row.seconds;
    st["total_s"] = e.stages.total;
    st["planes"] = e.stages.planes;
    st["lps"] = e.stages.lps;
    st["lp_rows"] = e.stages.lpRows;
    st["lp_failed"] = e.stages.lpFailed;
    st["candidates"] = e.stages.candidates;
    r["stages"] = st;
    if (e.omplRun) {
        r["ompl_ok"] = e.omplOk;
        r["ompl_status"] = QString::fromStdString(e.omplStatus);
        r["ompl_s"] = e.omplSeconds;
        r["ompl_path_length"] = e.omplLength;
        r["ompl_max_joint_step"] = e.omplMaxStep;
    }
    return r;
}

int writeJson(const SuiteArgs& a, const std::vector<Entry>& entries, const Totals& t, bool ompl,
              double seconds) {
    QJsonArray rows;
    for (const auto& e : entries) rows.append(entryJson(e));
    QJsonObject sum;
    sum["scenarios"] = t.m;
    sum["missing"] = t.missing;
    sum["straight_line_free"] = t.lineFree;
    sum["plain_ok"] = t.plainOk;
    sum["tune_ok"] = t.tuneOk;
    sum["tune_rescued"] = t.rescued;
    sum["plain_or_tune_ok"] = t.either;
    sum["rows_outside_limits"] = t.outside;
    sum["tune_time_tuned"] = timeStats(t.tuneOkTimes);
    sum["tune_time_all"] = timeStats(t.tuneAll);
    if (ompl) sum["ompl_ok"] = t.omplOk;
    sum["stages"] = stageSummaryJson(entries);
    const FirstPath fp = firstPath(entries, a.b);
    QJsonObject first;
    first["hppm_ok"] = fp.hppmOk;
    first["hppm"] = timeStats(fp.hppm);
    first["ompl_ok"] = fp.omplOk;
    first["ompl"] = timeStats(fp.ompl);
    first["budget_overrun_s"] = fp.overrun;
    sum["first_verified_path"] = first;
    sum["total_s"] = seconds;
    QJsonObject root;
    root["seed"] = QString::number(a.sd);
    root["count"] = a.n;
    root["budget_s"] = a.b;
    root["split"] = !a.noSplit;
    root["guide"] = !a.noGuide;
    root["family"] = QString::fromLatin1(tune::familyName(a.fam));
    root["plan_s"] = a.pl;
    root["ompl"] = ompl ? QStringLiteral("RRTConnect") : QString();
    root["ompl_s"] = a.ol;
    root["summary"] = sum;
    root["scenarios"] = rows;
    if (const std::string err = io::saveJson(QJsonDocument(root).toJson(), a.json); !err.empty())
        return inputError(err);
    return kOk;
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
