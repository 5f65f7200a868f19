// hppm send: checks a path against the robot profile and sends it, one `ma` per waypoint, over a serial port.

#include <unistd.h>

#include <QFile>
#include <QTimer>

#include "Cli.h"
#include "RobotPath.h"
#include "hppm/robot/ProfileJson.h"
#include "hppm/robot/Sender.h"
#include "hppm/robot/SerialTransport.h"

namespace hppm::cli {

int cmdSend(const QStringList& args) {
    QCommandLineParser p;
    addHelp(p, QStringLiteral("hppm send SCENARIO|PATH.csv --port DEV: map the path to joint degrees, check "
                              "every waypoint against the\n"
                              "profile's joint limits and speed cap, and send it (speed, then one ma per "
                              "waypoint, each acknowledged by\n"
                              "the prompt). Running this command is the explicit request to move the arm. "
                              "Exit 0 = the arm reached the\n"
                              "goal, 1 = the transfer stopped (the last acknowledged waypoint is printed; "
                              "resume with --from), 2 = bad\n"
                              "input or refused by the checks (nothing was sent)."));
    p.addPositionalArgument(QStringLiteral("path"),
                            QStringLiteral("scenario (file or built-in name) or path CSV"));
    const QCommandLineOption port(QStringLiteral("port"), QStringLiteral("serial device"),
                                  QStringLiteral("DEV"));
    const QCommandLineOption speed(QStringLiteral("speed"), QStringLiteral("speed, percent (1..profile cap)"),
                                   QStringLiteral("N"));
    const QCommandLineOption profile(QStringLiteral("profile"), QStringLiteral("robot profile JSON"),
                                     QStringLiteral("FILE"));
    const QCommandLineOption from(QStringLiteral("from"), QStringLiteral("resume: first waypoint to send"),
                                  QStringLiteral("K"));
    const QCommandLineOption approach(
        QStringLiteral("approach"),
        QStringLiteral("allow an unplanned joint move from where the arm is to the start"));
    const QCommandLineOption log(QStringLiteral("log"), QStringLiteral("write the transfer log to FILE"),
                                 QStringLiteral("FILE"));
    const QCommandLineOption baud(QStringLiteral("baud"), QStringLiteral("override the profile's baud rate"),
                                  QStringLiteral("N"));
    const QCommandLineOption dry(QStringLiteral("dry-run"),
                                 QStringLiteral("check and print the summary; send nothing"));
    const QCommandLineOption scenarioOpt(QStringLiteral("scenario"),
                                         QStringLiteral("verify a path CSV against this scenario first"),
                                         QStringLiteral("S"));
    const QCommandLineOption unverified(QStringLiteral("unverified"),
                                        QStringLiteral("accept a path CSV without a collision check"));
    p.addOptions({scenarioOpt, unverified, port, speed, profile, from, approach, log, baud, dry});
    p.process(args);
    if (p.positionalArguments().size() != 1)
        return usageError(p, QStringLiteral("send takes one SCENARIO or PATH.csv"));
    if (!p.isSet(port) && !p.isSet(dry)) return usageError(p, QStringLiteral("--port is required"));

    const auto prof = robot::loadProfile(p.value(profile));
    if (!prof.ok()) return inputError(prof.error);
    robot::RobotProfile rp = *prof.profile;
    int pct = rp.defaultSpeedPct;
    if (p.isSet(speed)) {
        bool ok = false;
        pct = p.value(speed).toInt(&ok);
        if (!ok) return usageError(p, QStringLiteral("--speed: must be an integer"));
    }
    if (p.isSet(baud)) {
        bool ok = false;
        rp.serial.baud = p.value(baud).toInt(&ok);
        if (const auto issue = robot::validateProfile(rp); !ok || issue) {
            return usageError(p, QStringLiteral("--baud: must be 9600, 19200, 38400, 57600 or 115200"));
        }
    }
    if (isPathCsv(p.positionalArguments()[0]) && !p.isSet(scenarioOpt) && !p.isSet(unverified)) {
        return usageError(p, QStringLiteral("a path CSV needs --scenario S (to verify it) or --unverified"));
    }
    const RobotPathInput in = loadRobotPath(p.positionalArguments()[0], p.value(scenarioOpt));
    if (!in.error.empty()) {
        std::fprintf(stderr, "hppm: %s\n", in.error.c_str());
        return in.planFailed ? kFailed : kBadInput;
    }
    const robot::PrepareResult pr = robot::preparePath(rp, in.rows, pct);
    if (!pr.ok()) return inputError("refused, nothing sent: " + pr.error);
    const robot::PreparedPath& path = *pr.path;
    int first = 0;
    if (p.isSet(from)) {
        bool ok = false;
        first = p.value(from).toInt(&ok);
        if (!ok || first < 0 || first >= static_cast<int>(path.waypoints.size())) {
            return usageError(
                p, QStringLiteral("--from: must be a waypoint index 0..%1").arg(path.waypoints.size() - 1));
        }
    }
    std::printf("path: %s\n", in.source.c_str());
    std::printf(
        "checks: %zu waypoints (from %d rows), joint limits OK, max step %.3f deg, speed %d %% (cap %d %%)\n",
        path.waypoints.size(), path.sourceRows, path.maxStepDeg, pct, rp.speedCapPct);
    std::printf("predicted duration: %.1f s\n", path.seconds);
    std::fflush(stdout);
    if (p.isSet(dry)) return kOk;

    robot::SerialTransport transport(p.value(port), rp.serial);
    robot::RobotLink link(&transport);
    robot::Sender sender(&link, rp);
    const bool tty = isatty(STDOUT_FILENO) != 0;
    int result = kFailed;
    QObject::connect(&transport, &robot::Transport::failed, [&](const QString& m) {
        std::fprintf(stderr, "hppm: cannot open %s\n", qPrintable(m));
        result = kBadInput;
        QCoreApplication::quit();
    });
    QObject::connect(&transport, &robot::Transport::opened,
                     [&] { sender.start(path, first, p.isSet(approach)); });
    QObject::connect(&sender, &robot::Sender::progress, [&](int acked, int total, double el, double rem) {
        // One line that rewrites itself on a terminal; every 10th waypoint (and the last) in a log.
        if (tty) {
            std::printf("\rwaypoint %d/%d  elapsed %.1f s  remaining %.1f s   ", acked, total, el, rem);
        } else if (acked % 10 == 0 || acked == total) {
            std::printf("waypoint %d/%d  elapsed %.1f s  remaining %.1f s\n", acked, total, el, rem);
        }
        std::fflush(stdout);
    });
    QObject::connect(&sender, &robot::Sender::finished, [&](bool ok, const QString& msg, int last) {
        if (tty) std::printf("\n");
        if (ok) {
            std::printf("done: %s\n", qPrintable(msg));
            result = kOk;
        } else {
            std::printf("stopped: %s\n", qPrintable(msg));
            if (last + 1 < sender.total()) {
                std::printf("resume: hppm send %s --port DEV --from %d\n",
                            qPrintable(p.positionalArguments()[0]), last + 1);
            }
            result = kFailed;
        }
        std::fflush(stdout);
        QCoreApplication::quit();
    });
    QTimer::singleShot(0, &transport, [&] { transport.open(); });
    QCoreApplication::exec();
    if (p.isSet(log)) {
        QFile f(p.value(log));
        if (f.open(QIODevice::WriteOnly | QIODevice::Text)) {
            f.write(sender.transferLog().join(QLatin1Char('\n')).toUtf8() + '\n');
        } else {
            std::fprintf(stderr, "hppm: cannot write the transfer log %s\n", qPrintable(p.value(log)));
        }
    }
    return result;
}

}  // namespace hppm::cli
