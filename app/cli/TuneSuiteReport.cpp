#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "Cli.h"
#include "TuneSuite.h"
#include "hppm/io/Save.h"

namespace hppm::cli::suite {

double percentile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    const auto n = static_cast<double>(v.size());
    const auto k = static_cast<size_t>(std::clamp(std::ceil(q * n) - 1.0, 0.0, n - 1.0));
    return v[k];
}

namespace {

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

}  // namespace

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
        t.crossing += e.crossing;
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
    std::printf(
        "independent self-collision check (plain geometry, rows and 16 poses per motion): %d places where "
        "links cross, in the verified paths\n",
        t.crossing);
    std::printf("total %.1f s\n", seconds);
}

namespace {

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
    r["places_links_cross"] = e.crossing;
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

}  // namespace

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
    sum["places_links_cross"] = t.crossing;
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

}  // namespace hppm::cli::suite
