// hppm plan: plan a scenario, verify the path, write CSV and report.

#include <QJsonDocument>
#include <cmath>

#include "Cli.h"
#include "RobotPath.h"
#include "RunOptions.h"
#include "hppm/geometry/Validity.h"
#include "hppm/io/PathCsv.h"
#include "hppm/io/Report.h"
#include "hppm/io/Save.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/method/Planner.h"

namespace hppm::cli {

namespace {
// The lines after the status line: what the run did and what the verifier found.
void printSummary(const Scenario& s, const PlanResult& r) {
    std::printf("  scenario      %s\n", s.name.c_str());
    std::printf("  spheres       %d (rejected %d, guard %d)\n", r.totals.steps, r.totals.rejected,
                r.totals.guardRejections);
    std::printf("  crossings     %d\n", r.crossings);
    if (r.lambdaMinReached < 0) {
        std::printf("  below zero    down to lambda = %.6g (band lambda >= %g)\n", r.lambdaMinReached,
                    r.lambdaMin);
    }
    std::printf("  rows          %zu\n", r.path.size());
    std::printf("  time          %.3f ms\n", r.seconds * 1e3);
    if (std::isfinite(r.verify.minClearance.clearance)) {
        std::printf("  clearance     %.6g at %s\n", r.verify.minClearance.clearance,
                    Validity::forScenario(s).describe(r.verify.minClearance).c_str());
    }
    std::printf("  max step      %.6g rad\n", r.verify.maxJointStep);
    if (!r.path.empty()) {
        std::printf("  goal error    %.3g rad\n", (r.path.back() - s.goal).lpNorm<Eigen::Infinity>());
    }
    printTipChoices(s);
}
}  // namespace

int cmdPlan(const QStringList& args) {
    QCommandLineParser p;
    addHelp(p, QStringLiteral(
                   "hppm plan SCENARIO: plan a path by homotopy continuation and verify it exactly.\n"
                   "SCENARIO is a file or a built-in name (hppm list). Exit 0 = verified path to the goal,\n"
                   "1 = planning failed (status and reason printed), 2 = bad input or usage."));
    p.addPositionalArgument(QStringLiteral("scenario"), QStringLiteral("scenario file or built-in name"));
    QCommandLineOption out(QStringLiteral("out"),
                           QStringLiteral("write the path CSV (lambda,<links>) to PATH"),
                           QStringLiteral("PATH"));
    QCommandLineOption report(QStringLiteral("report"), QStringLiteral("write the JSON report to FILE"),
                              QStringLiteral("FILE"));
    QCommandLineOption quiet(QStringLiteral("quiet"), QStringLiteral("print only the status line"));
    QCommandLineOption profile(QStringLiteral("profile"),
                               QStringLiteral("plan within the joint limits of this robot profile (JSON; the "
                                              "scenario's links get the profile's axis limits)"),
                               QStringLiteral("FILE"));
    p.addOptions({out, report, quiet, profile});
    const RunOptions runOptions(p);
    p.process(args);
    if (p.positionalArguments().size() != 1) return usageError(p, QStringLiteral("plan takes one SCENARIO"));

    Options o(p);
    PlanOverrides ov;
    runOptions.read(o, ov);
    if (!o.ok()) return o.fail();

    const auto load = io::loadScenario(p.positionalArguments()[0]);
    if (!load.ok()) {
        return inputError(load.error);
    }
    Scenario s = *load.scenario;
    if (p.isSet(profile)) {
        const std::string bad = applyProfileFile(p.value(profile), p.positionalArguments()[0], s);
        if (!bad.empty()) return inputError(bad);
    }
    const PlanResult r = plan(s, ov);
    if (r.status == Status::InvalidInput) {
        return inputError(r.reason);
    }
    if (p.isSet(out)) {
        const auto err = io::saveBytes(io::pathCsv(s.arm, r.path, r.lambda), p.value(out));
        if (!err.empty()) {
            return inputError(err);
        }
    }
    if (p.isSet(report)) {
        const QByteArray j = QJsonDocument(io::planReport(s, r)).toJson(QJsonDocument::Indented);
        const auto err = io::saveJson(j, p.value(report));
        if (!err.empty()) {
            return inputError(err);
        }
    }
    std::printf("%s: %s\n", statusName(r.status), r.reason.c_str());
    if (!p.isSet(quiet)) printSummary(s, r);
    return r.ok() ? kOk : kFailed;
}

}  // namespace hppm::cli
