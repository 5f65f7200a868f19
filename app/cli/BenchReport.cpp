#include "BenchReport.h"

#include <QJsonValue>
#include <QString>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hppm::cli::benchcmd {

namespace {

QJsonValue num(double d) {
    return std::isfinite(d) ? QJsonValue(d) : QJsonValue();
}

}  // namespace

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

namespace {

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

}  // namespace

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

namespace {

// A value at quantile q (0..1) of v, by the nearest rank; NaN when empty.
double quantile(std::vector<double> v, double q) {
    if (v.empty()) return std::nan("");
    std::sort(v.begin(), v.end());
    const auto k = static_cast<size_t>(std::ceil(q * static_cast<double>(v.size())));
    return v[std::min(v.size() - 1, k == 0 ? 0 : k - 1)];
}

}  // namespace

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

}  // namespace hppm::cli::benchcmd
