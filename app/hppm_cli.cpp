// hppm — the command-line planner: plan, verify, list, cat.
// Exit codes: 0 success, 1 planning/verification failed, 2 bad input or usage.

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QJsonDocument>
#include <cstdio>
#include <iostream>

#include "hppm/Planner.h"
#include "hppm/io/Builtins.h"
#include "hppm/io/PathCsv.h"
#include "hppm/io/Report.h"
#include "hppm/io/ScenarioJson.h"

namespace {

constexpr int kOk = 0, kFailed = 1, kBadInput = 2;

int usageError(QCommandLineParser& p, const QString& msg) {
    std::fprintf(stderr, "hppm: %s\n\n%s", qPrintable(msg), qPrintable(p.helpText()));
    return kBadInput;
}

void addHelp(QCommandLineParser& p) {
    p.setApplicationDescription(QStringLiteral("HPPM-PRA path planner for planar arms"));
    p.addHelpOption();
}

int cmdList(const QStringList& args) {
    QCommandLineParser p;
    addHelp(p);
    p.setApplicationDescription(QStringLiteral("hppm list: the built-in scenarios"));
    p.process(args);
    for (const QString& n : hppm::io::builtinScenarioNames()) {
        const auto j = hppm::io::builtinScenarioJson(n);
        const auto s = hppm::io::parseScenario(*j, n.toStdString(), false);
        std::printf("%-16s %s\n", qPrintable(n), s.ok() ? s.scenario->name.c_str() : s.error.c_str());
    }
    return kOk;
}

int cmdCat(const QStringList& args) {
    QCommandLineParser p;
    addHelp(p);
    p.setApplicationDescription(QStringLiteral("hppm cat NAME: print a built-in scenario's JSON"));
    p.addPositionalArgument(QStringLiteral("name"), QStringLiteral("built-in scenario name (see hppm list)"));
    p.process(args);
    if (p.positionalArguments().size() != 1) return usageError(p, QStringLiteral("cat takes one NAME"));
    const auto j = hppm::io::builtinScenarioJson(p.positionalArguments()[0]);
    if (!j) {
        std::fprintf(stderr, "hppm: no built-in scenario '%s' (see hppm list)\n", qPrintable(p.positionalArguments()[0]));
        return kBadInput;
    }
    std::fwrite(j->constData(), 1, static_cast<size_t>(j->size()), stdout);
    return kOk;
}

int cmdPlan(const QStringList& args) {
    QCommandLineParser p;
    addHelp(p);
    p.setApplicationDescription(QStringLiteral(
        "hppm plan SCENARIO: plan a path by homotopy continuation and verify it exactly.\n"
        "SCENARIO is a file or a built-in name (hppm list). Exit 0 = verified path to the goal,\n"
        "1 = planning failed (status and reason printed), 2 = bad input or usage."));
    p.addPositionalArgument(QStringLiteral("scenario"), QStringLiteral("scenario file or built-in name"));
    QCommandLineOption out(QStringLiteral("out"), QStringLiteral("write the path CSV (lambda,<links>) to PATH"),
                           QStringLiteral("PATH"));
    QCommandLineOption report(QStringLiteral("report"), QStringLiteral("write the JSON report to FILE"),
                              QStringLiteral("FILE"));
    QCommandLineOption corr(QStringLiteral("corrector"), QStringLiteral("broyden (default) or newton"),
                            QStringLiteral("NAME"));
    QCommandLineOption adaptive(QStringLiteral("adaptive"), QStringLiteral("adaptive sphere radius (guarded)"));
    QCommandLineOption first(QStringLiteral("first-crossing"),
                             QStringLiteral("stop at the first lambda = 1 crossing (the paper's rule)"));
    QCommandLineOption noGuard(QStringLiteral("no-guard"), QStringLiteral("disable the step guard"));
    QCommandLineOption radius(QStringLiteral("radius"), QStringLiteral("sphere radius"), QStringLiteral("R"));
    QCommandLineOption quiet(QStringLiteral("quiet"), QStringLiteral("print only the status line"));
    p.addOptions({out, report, corr, adaptive, first, noGuard, radius, quiet});
    p.process(args);
    if (p.positionalArguments().size() != 1) return usageError(p, QStringLiteral("plan takes one SCENARIO"));

    hppm::PlanOverrides ov;
    if (p.isSet(corr)) {
        const QString c = p.value(corr);
        if (c == QLatin1String("broyden")) {
            ov.corrector = hppm::Corrector::Broyden;
        } else if (c == QLatin1String("newton")) {
            ov.corrector = hppm::Corrector::Newton;
        } else {
            return usageError(p, QStringLiteral("--corrector: must be broyden or newton, is '%1'").arg(c));
        }
    }
    if (p.isSet(adaptive)) ov.adaptive = true;
    if (p.isSet(first)) ov.firstCrossing = true;
    if (p.isSet(noGuard)) ov.stepGuard = false;
    if (p.isSet(radius)) {
        bool ok = false;
        const double r = p.value(radius).toDouble(&ok);
        if (!ok || !(r > 0) || r > 1) return usageError(p, QStringLiteral("--radius: must be a number in (0, 1]"));
        ov.radius = r;
    }

    const auto load = hppm::io::loadScenario(p.positionalArguments()[0]);
    if (!load.ok()) {
        std::fprintf(stderr, "hppm: %s\n", load.error.c_str());
        return kBadInput;
    }
    const hppm::Scenario& s = *load.scenario;
    const hppm::PlanResult r = hppm::plan(s, ov);
    if (r.status == hppm::Status::InvalidInput) {
        std::fprintf(stderr, "hppm: %s\n", r.reason.c_str());
        return kBadInput;
    }
    if (p.isSet(out)) {
        const auto err = hppm::io::saveBytes(hppm::io::pathCsv(s.arm, r.path, r.lambda), p.value(out));
        if (!err.empty()) {
            std::fprintf(stderr, "hppm: %s\n", err.c_str());
            return kBadInput;
        }
    }
    if (p.isSet(report)) {
        const QByteArray j = QJsonDocument(hppm::io::planReport(s, r)).toJson(QJsonDocument::Indented);
        const auto err = hppm::io::saveBytes(j, p.value(report));
        if (!err.empty()) {
            std::fprintf(stderr, "hppm: %s\n", err.c_str());
            return kBadInput;
        }
    }
    std::printf("%s: %s\n", hppm::statusName(r.status), r.reason.c_str());
    if (!p.isSet(quiet)) {
        std::printf("  scenario      %s\n", s.name.c_str());
        std::printf("  spheres       %d (rejected %d, guard %d)\n", r.totals.steps, r.totals.rejected,
                    r.totals.guardRejections);
        std::printf("  crossings     %d\n", r.crossings);
        std::printf("  rows          %zu\n", r.path.size());
        std::printf("  time          %.3f ms\n", r.seconds * 1e3);
        if (std::isfinite(r.verify.minClearance.clearance)) {
            std::printf("  clearance     %.6g at %s\n", r.verify.minClearance.clearance,
                        hppm::describe(s.arm, s.obstacles, r.verify.minClearance).c_str());
        }
        std::printf("  max step      %.6g rad\n", r.verify.maxJointStep);
        if (!r.path.empty()) {
            std::printf("  goal error    %.3g rad\n", (r.path.back() - s.goal).lpNorm<Eigen::Infinity>());
        }
    }
    return r.ok() ? kOk : kFailed;
}

int cmdVerify(const QStringList& args) {
    QCommandLineParser p;
    addHelp(p);
    p.setApplicationDescription(QStringLiteral(
        "hppm verify SCENARIO PATH.csv: the exact verifier on any path file.\n"
        "Exit 0 iff collision-free (continuous motion between rows), gap-free, from start to goal."));
    p.addPositionalArgument(QStringLiteral("scenario"), QStringLiteral("scenario file or built-in name"));
    p.addPositionalArgument(QStringLiteral("path"), QStringLiteral("path CSV"));
    QCommandLineOption maxStep(QStringLiteral("max-step"),
                               QStringLiteral("largest joint change between rows before it is a gap (rad, default 0.1)"),
                               QStringLiteral("RAD"), QStringLiteral("0.1"));
    QCommandLineOption report(QStringLiteral("report"), QStringLiteral("write the JSON report to FILE"),
                              QStringLiteral("FILE"));
    p.addOptions({maxStep, report});
    p.process(args);
    if (p.positionalArguments().size() != 2) return usageError(p, QStringLiteral("verify takes SCENARIO PATH.csv"));
    bool ok = false;
    const double ms = p.value(maxStep).toDouble(&ok);
    if (!ok || !(ms > 0)) return usageError(p, QStringLiteral("--max-step: must be a positive number"));
    const auto load = hppm::io::loadScenario(p.positionalArguments()[0]);
    if (!load.ok()) {
        std::fprintf(stderr, "hppm: %s\n", load.error.c_str());
        return kBadInput;
    }
    const auto& s = *load.scenario;
    const auto path = hppm::io::loadPathCsv(p.positionalArguments()[1], &s.arm);
    if (!path.ok()) {
        std::fprintf(stderr, "hppm: %s\n", path.error.c_str());
        return kBadInput;
    }
    hppm::VerifyOptions vo;
    vo.margin = s.planner.safetyMargin;
    vo.maxJointStep = ms;
    const auto v = hppm::verifyPath(s.arm, s.obstacles, path.table.rows, &s.start, &s.goal, vo);
    if (p.isSet(report)) {
        const auto err = hppm::io::saveBytes(QJsonDocument(hppm::io::verifyReport(s, v)).toJson(), p.value(report));
        if (!err.empty()) {
            std::fprintf(stderr, "hppm: %s\n", err.c_str());
            return kBadInput;
        }
    }
    if (v.ok) {
        std::printf("ok: %zu rows, collision-free, min clearance %.6g at %s, max joint step %.6g rad\n",
                    path.table.rows.size(), v.minClearance.clearance,
                    hppm::describe(s.arm, s.obstacles, v.minClearance).c_str(), v.maxJointStep);
        return kOk;
    }
    std::printf("rejected: %s\n", v.reason.c_str());
    return kFailed;
}

void printUsage() {
    std::printf(
        "usage: hppm <command> [options]\n\n"
        "commands:\n"
        "  plan SCENARIO      plan a path (file or built-in name) and verify it\n"
        "  verify SCENARIO PATH.csv   check a path with the exact verifier\n"
        "  list               list the built-in scenarios\n"
        "  cat NAME           print a built-in scenario's JSON\n\n"
        "hppm <command> --help shows each command's options.\n");
}

}  // namespace

int main(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    QCoreApplication::setApplicationName(QStringLiteral("hppm"));
    QCoreApplication::setApplicationVersion(QStringLiteral(HPPM_VERSION));
    QStringList args = QCoreApplication::arguments();
    if (args.size() < 2 || args[1] == QLatin1String("--help") || args[1] == QLatin1String("-h") ||
        args[1] == QLatin1String("help")) {
        printUsage();
        return args.size() < 2 ? kBadInput : kOk;
    }
    if (args[1] == QLatin1String("--version")) {
        std::printf("hppm %s\n", HPPM_VERSION);
        return kOk;
    }
    const QString cmd = args[1];
    args.removeAt(1);
    args[0] = QStringLiteral("hppm ") + cmd;
    if (cmd == QLatin1String("plan")) return cmdPlan(args);
    if (cmd == QLatin1String("verify")) return cmdVerify(args);
    if (cmd == QLatin1String("list")) return cmdList(args);
    if (cmd == QLatin1String("cat")) return cmdCat(args);
    std::fprintf(stderr, "hppm: unknown command '%s'\n\n", qPrintable(cmd));
    printUsage();
    return kBadInput;
}
