// hppm verify: the exact verifier on any path file.

#include <QJsonDocument>
#include <cmath>

#include "Cli.h"
#include "hppm/geometry/Validity.h"
#include "hppm/io/PathCsv.h"
#include "hppm/io/Report.h"
#include "hppm/io/Save.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/method/Planner.h"

namespace hppm::cli {

int cmdVerify(const QStringList& args) {
    QCommandLineParser p;
    addHelp(p,
            QStringLiteral(
                "hppm verify SCENARIO PATH.csv: the exact verifier on any path file.\n"
                "Exit 0 iff collision-free (continuous motion between rows), gap-free, from start to goal."));
    p.addPositionalArgument(QStringLiteral("scenario"), QStringLiteral("scenario file or built-in name"));
    p.addPositionalArgument(QStringLiteral("path"), QStringLiteral("path CSV"));
    QCommandLineOption maxStep(
        QStringLiteral("max-step"),
        QStringLiteral("largest joint change between rows before it is a gap (rad, default 0.1)"),
        QStringLiteral("RAD"), QStringLiteral("0.1"));
    QCommandLineOption report(QStringLiteral("report"), QStringLiteral("write the JSON report to FILE"),
                              QStringLiteral("FILE"));
    p.addOptions({maxStep, report});
    p.process(args);
    if (p.positionalArguments().size() != 2)
        return usageError(p, QStringLiteral("verify takes SCENARIO PATH.csv"));
    Options o(p);
    const double ms = o.number(maxStep, positive());
    if (!o.ok()) return o.fail();
    const auto load = io::loadScenario(p.positionalArguments()[0]);
    if (!load.ok()) {
        return inputError(load.error);
    }
    const auto& s = *load.scenario;
    const auto path = io::loadPathCsv(p.positionalArguments()[1], &s.arm);
    if (!path.ok()) {
        return inputError(path.error);
    }
    VerifyOptions vo;
    vo.maxJointStep = ms;
    const Validity validity = Validity::forScenario(s);
    const auto v = validity.verify(path.table.rows, &s.start, &s.goal, vo);
    if (p.isSet(report)) {
        const auto err = io::saveJson(QJsonDocument(io::verifyReport(s, v)).toJson(), p.value(report));
        if (!err.empty()) {
            return inputError(err);
        }
    }
    if (v.ok) {
        std::printf("ok: %zu rows, collision-free, min clearance %.6g at %s, max joint step %.6g rad\n",
                    path.table.rows.size(), v.minClearance.clearance,
                    validity.describe(v.minClearance).c_str(), v.maxJointStep);
        return kOk;
    }
    std::printf("rejected: %s\n", v.reason.c_str());
    return kFailed;
}

}  // namespace hppm::cli
