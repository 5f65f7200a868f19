// hppm export: write a checked path as a RAPL-3 program for the C500C controller.

#include "Cli.h"
#include "RobotPath.h"
#include "hppm/io/PathCsv.h"
#include "hppm/io/ProfileJson.h"
#include "hppm/io/Save.h"
#include "hppm/robot/Rapl3.h"

namespace hppm::cli {

int cmdExport(const QStringList& args) {
    QCommandLineParser p;
    addHelp(p,
            QStringLiteral(
                "hppm export SCENARIO|PATH.csv --rapl3 FILE.r3: plan (or read) the path, map it to joint "
                "degrees, check it\n"
                "against the robot profile and write a RAPL-3 program (speed_set, online(ON), joint_to_motor "
                "+ move,\n"
                "finish()). Exit 0 = written, 1 = planning failed, 2 = bad input or refused by the checks."));
    p.addPositionalArgument(QStringLiteral("scenario"),
                            QStringLiteral("scenario (file or built-in name) or path CSV"));
    const QCommandLineOption rapl3(QStringLiteral("rapl3"), QStringLiteral("RAPL-3 output file"),
                                   QStringLiteral("FILE"));
    const QCommandLineOption speed(QStringLiteral("speed"), QStringLiteral("speed, percent (1..profile cap)"),
                                   QStringLiteral("N"));
    const QCommandLineOption profile(QStringLiteral("profile"), QStringLiteral("robot profile JSON"),
                                     QStringLiteral("FILE"));
    const QCommandLineOption scenarioOpt(QStringLiteral("scenario"),
                                         QStringLiteral("verify a path CSV against this scenario first"),
                                         QStringLiteral("S"));
    const QCommandLineOption unverified(QStringLiteral("unverified"),
                                        QStringLiteral("accept a path CSV without a collision check"));
    p.addOptions({scenarioOpt, unverified, rapl3, speed, profile});
    p.process(args);
    if (p.positionalArguments().size() != 1)
        return usageError(p, QStringLiteral("export takes one SCENARIO"));
    if (!p.isSet(rapl3)) return usageError(p, QStringLiteral("--rapl3 FILE is required"));
    const auto prof = robot::loadProfile(p.value(profile));
    if (!prof.ok()) return inputError(prof.error);
    Options o(p);
    // The profile's speed cap is checked by preparePath (with the cap in its message).
    const int pct = o.number(speed, closed(1, 100), prof.profile->defaultSpeedPct);
    if (!o.ok()) return o.fail();
    if (isPathCsv(p.positionalArguments()[0]) && !p.isSet(scenarioOpt) && !p.isSet(unverified)) {
        return usageError(p, QStringLiteral("a path CSV needs --scenario S (to verify it) or --unverified"));
    }
    const RobotPathInput in = loadRobotPath(p.positionalArguments()[0], p.value(scenarioOpt), &*prof.profile);
    if (!in.error.empty()) {
        std::fprintf(stderr, "hppm: %s\n", in.error.c_str());
        return in.planFailed ? kFailed : kBadInput;
    }
    const robot::PrepareResult pr = robot::preparePath(*prof.profile, in.rows, pct);
    if (!pr.ok()) return inputError("refused: " + pr.error);
    const std::string profName =
        prof.profile->name + (p.isSet(profile) ? " (" + p.value(profile).toStdString() + ")" : " (built-in)");
    const std::string text = robot::rapl3Program(*prof.profile, *pr.path, {in.source, profName});
    const auto err = io::saveBytes(QByteArray::fromStdString(text), p.value(rapl3));
    if (!err.empty()) return inputError(err);
    std::printf("wrote %s: %zu waypoints, predicted %.1f s at %d %%\n", qPrintable(p.value(rapl3)),
                pr.path->waypoints.size(), pr.path->seconds, pct);
    return kOk;
}

}  // namespace hppm::cli
