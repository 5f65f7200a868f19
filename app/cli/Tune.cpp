// hppm tune: find aux rows, repulsion values and point counts that make the plan reach the goal.

#include <unistd.h>

#include <QJsonDocument>
#include <cmath>
#include <cstdio>

#include "Cli.h"
#include "RobotPath.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/tune/AutoTune.h"

namespace hppm::cli {

int cmdTune(const QStringList& args) {
    QCommandLineParser p;
    addHelp(
        p,
        QStringLiteral(
            "hppm tune SCENARIO --out TUNED.json: search the homotopy planes (aux rows), repulsion values\n"
            "and singular points per link until the plan reaches the goal along a verified path.\n"
            "The tuned file plans with plain `hppm plan`. Exit 0 = tuned, 1 = not found, 2 = bad input."));
    p.addPositionalArgument(QStringLiteral("scenario"), QStringLiteral("scenario file or built-in name"));
    QCommandLineOption out(QStringLiteral("out"), QStringLiteral("write the tuned scenario to FILE"),
                           QStringLiteral("FILE"));
    QCommandLineOption budget(QStringLiteral("budget-s"),
                              QStringLiteral("time budget in seconds (default 30)"), QStringLiteral("S"),
                              QStringLiteral("30"));
    QCommandLineOption seed(QStringLiteral("seed"), QStringLiteral("random seed (default 1)"),
                            QStringLiteral("S"), QStringLiteral("1"));
    QCommandLineOption scramble(QStringLiteral("scramble"),
                                QStringLiteral("first forget the scenario's settings: all P = +0.01, default "
                                               "aux rows, no per-segment settings"));
    QCommandLineOption verbose(QStringLiteral("verbose"), QStringLiteral("print every candidate tried"));
    QCommandLineOption keep(
        QStringLiteral("keep"),
        QStringLiteral("first plan with the scenario's own settings; keep them if they verify"));
    QCommandLineOption lpRows(
        QStringLiteral("lp-rows"),
        QStringLiteral("cap on the LP's sign rows (default 0 = none; hppm tune-suite uses 3000)"),
        QStringLiteral("N"), QStringLiteral("0"));
    QCommandLineOption split(QStringLiteral("split"),
                             QStringLiteral("accepted for compatibility: via poses are inserted by default"));
    QCommandLineOption noSplit(
        QStringLiteral("no-split"),
        QStringLiteral("never insert via poses (by default a segment that no plane serves is split at a\n"
                       "vertex of its guide path)"));
    QCommandLineOption noGuide(QStringLiteral("no-guide"),
                               QStringLiteral("no OMPL guide path: random planes only, no via poses"));
    QCommandLineOption guideS(QStringLiteral("guide-s"),
                              QStringLiteral("guide planner time limit (default min(6, budget / 4))"),
                              QStringLiteral("S"), QStringLiteral("0"));
    QCommandLineOption guidePlanner(QStringLiteral("guide-planner"),
                                    QStringLiteral("OMPL planner of the guide path (default RRTConnect)"),
                                    QStringLiteral("NAME"), QStringLiteral("RRTConnect"));
    QCommandLineOption profile(QStringLiteral("profile"),
                               QStringLiteral("tune within the joint limits of this robot profile (JSON; the "
                                              "tuned file keeps them on its links)"),
                               QStringLiteral("FILE"));
    p.addOptions({out, budget, seed, scramble, verbose, keep, lpRows, split, noSplit, noGuide, guideS,
                  guidePlanner, profile});
    p.process(args);
    if (p.positionalArguments().size() != 1) return usageError(p, QStringLiteral("tune takes one SCENARIO"));
    Options opt(p);
    const double b = opt.number(budget, leftOpen(0, 86400));
    const auto sd = opt.number(seed, atLeast<qulonglong>(0));
    const int rowCap = opt.number(lpRows, atLeast(0));
    const double gs = opt.number(guideS, closed(0.0, 3600.0));
    if (!opt.ok()) return opt.fail();
    const auto load = io::loadScenario(p.positionalArguments()[0]);
    if (!load.ok()) return inputError(load.error);
    Scenario s = *load.scenario;
    if (p.isSet(profile)) {
        const std::string bad = applyProfileFile(p.value(profile), p.positionalArguments()[0], s);
        if (!bad.empty()) return inputError(bad);
    }
    if (p.isSet(scramble)) {
        for (auto& o : s.obstacles) o.repulsion = 0.01;
        s.planner.aux.reset();
        s.segments.clear();  // per-segment settings too
    }
    tune::TuneOptions o;
    o.budgetSeconds = b;
    o.seed = sd;
    o.keepWorkingSettings = p.isSet(keep);
    o.lpMaxRows = rowCap;
    o.insertVias = !p.isSet(noSplit);
    o.useGuide = !p.isSet(noGuide);
    o.guideSeconds = gs;
    o.guidePlanner = p.value(guidePlanner).toStdString();
    const bool tty = isatty(fileno(stderr));
    const auto res = tune::autoTune(s, o, {}, [&](const tune::TuneProgress& pr) {
        std::fprintf(stderr, "%s%.1f s  planes %d (connected %d)  candidates %d  vias %zu  %s%s",
                     tty ? "\r\033[K" : "", pr.seconds, pr.planesTried, pr.planesConnected,
                     pr.candidatesTracked, pr.vias.size(), pr.stage.c_str(), tty ? "" : "\n");
    });
    if (tty) std::fprintf(stderr, "\n");
    if (p.isSet(verbose)) {
        for (const auto& l : res.log) std::printf("  %s\n", l.c_str());
        std::printf("where the time went (wall seconds):\n%s", res.stages.table().c_str());
    }
    if (!res.ok) {
        std::printf("not tuned: %s\n", res.reason.c_str());
        return kFailed;
    }
    std::printf("tuned: %s\n", res.reason.c_str());
    if (p.isSet(out)) {
        Scenario t = res.scenario;
        t.description = (t.description.empty() ? std::string() : t.description + " ") +
                        "Tuned by `hppm tune` (seed " + std::to_string(sd) + "): " + res.reason;
        const std::string err = io::saveScenario(t, p.value(out));
        if (!err.empty()) return inputError(err);
        std::printf("wrote %s\n", qPrintable(p.value(out)));
    }
    return kOk;
}

}  // namespace hppm::cli
