// hppm tune: find aux rows, repulsion values and point counts that make the plan reach the goal.

#include <unistd.h>

#include <QJsonDocument>
#include <cmath>
#include <cstdio>
#include <optional>

#include "Cli.h"
#include "RobotPath.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/tune/AutoTune.h"

namespace hppm::cli {

namespace {

struct TuneArgs {
    QString scenario, out;  // out empty: not asked for
    QString profile;        // empty: the scenario's own limits
    bool scramble = false, verbose = false;
    tune::TuneOptions options;
};

// Parses and checks the options; an exit code when the command must stop here.
std::optional<int> parseTuneArgs(const QStringList& args, TuneArgs& a) {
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
    tune::TuneOptions& o = a.options;
    o.budgetSeconds = opt.number(budget, leftOpen(0, 86400));
    o.seed = opt.number(seed, atLeast<qulonglong>(0));
    o.lpMaxRows = opt.number(lpRows, atLeast(0));
    o.guideSeconds = opt.number(guideS, closed(0.0, 3600.0));
    if (!opt.ok()) return opt.fail();
    o.keepWorkingSettings = p.isSet(keep);
    o.insertVias = !p.isSet(noSplit);
    o.useGuide = !p.isSet(noGuide);
    o.guidePlanner = p.value(guidePlanner).toStdString();
    a.scenario = p.positionalArguments()[0];
    a.out = p.value(out);
    a.profile = p.value(profile);
    a.scramble = p.isSet(scramble);
    a.verbose = p.isSet(verbose);
    return std::nullopt;
}

// The tuned scenario, described, into a.out.
int writeTuned(const TuneArgs& a, const tune::TuneResult& res) {
    Scenario t = res.scenario;
    t.description = (t.description.empty() ? std::string() : t.description + " ") +
                    "Tuned by `hppm tune` (seed " + std::to_string(a.options.seed) + "): " + res.reason;
    const std::string err = io::saveScenario(t, a.out);
    if (!err.empty()) return inputError(err);
    std::printf("wrote %s\n", qPrintable(a.out));
    return kOk;
}

}  // namespace

int cmdTune(const QStringList& args) {
    TuneArgs a;
    if (const auto code = parseTuneArgs(args, a)) return *code;
    const auto load = io::loadScenario(a.scenario);
    if (!load.ok()) return inputError(load.error);
    Scenario s = *load.scenario;
    if (!a.profile.isEmpty()) {
        const std::string bad = applyProfileFile(a.profile, a.scenario, s);
        if (!bad.empty()) return inputError(bad);
    }
    printTipChoices(s);
    if (a.scramble) {
        for (auto& o : s.obstacles) o.repulsion = 0.01;
        s.planner.aux.reset();
        s.segments.clear();  // per-segment settings too
    }
    const bool tty = isatty(fileno(stderr));
    const auto res = tune::autoTune(s, a.options, {}, [&](const tune::TuneProgress& pr) {
        std::fprintf(stderr, "%s%.1f s  planes %d (connected %d)  candidates %d  vias %zu  %s%s",
                     tty ? "\r\033[K" : "", pr.seconds, pr.planesTried, pr.planesConnected,
                     pr.candidatesTracked, pr.vias.size(), pr.stage.c_str(), tty ? "" : "\n");
    });
    if (tty) std::fprintf(stderr, "\n");
    if (a.verbose) {
        for (const auto& l : res.log) std::printf("  %s\n", l.c_str());
        std::printf("where the time went (wall seconds):\n%s", res.stages.table().c_str());
    }
    if (!res.ok) {
        std::printf("not tuned: %s\n", res.reason.c_str());
        return kFailed;
    }
    std::printf("tuned: %s\n", res.reason.c_str());
    return a.out.isEmpty() ? kOk : writeTuned(a, res);
}

}  // namespace hppm::cli
