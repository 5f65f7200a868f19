// hppm send: checks a path against the robot profile and sends it, one `ma` per waypoint, over a serial port.
// The command line is parsed into a struct, the path is loaded and prepared (joint limits, speed cap), and
// the transfer runs on a robot::RobotSession, the same one the studio's robot dock drives.

#include <unistd.h>

#include <QFile>
#include <QTimer>

#include "Cli.h"
#include "RobotPath.h"
#include "hppm/io/ProfileJson.h"
#include "hppm/io/Save.h"
#include "hppm/serial/RobotSession.h"
#include "hppm/serial/SerialTransport.h"

namespace hppm::cli {

namespace {

// What the command line asks for.
struct SendArgs {
    QString input;     // SCENARIO or PATH.csv
    QString scenario;  // --scenario: verify a path CSV against it
    QString port;
    QString log;              // --log FILE ("" = none)
    std::optional<int> from;  // --from K: first waypoint to send (checked against the path once loaded)
    bool approach = false;
    bool dry = false;
    robot::RobotProfile profile;  // with --baud applied
    int speedPct = 0;
};

// Parses the command line into `a`; returns -1 to go on, else the exit code (bad input, --help).
int parseSendArgs(QCommandLineParser& p, const QStringList& args, SendArgs& a) {
    addHelp(p, QStringLiteral("hppm send SCENARIO|PATH.csv --port DEV: map the path to joint degrees, check "
                              "every waypoint against the\n"
                              "profile's joint limits and speed cap, and send it (speed, then one ma per "
                              "waypoint, each acknowledged by\n"
                              "the prompt). Running this command is the explicit request to move the arm. "
                              "Exit 0 = the arm reached the\n"
                              "goal, 1 = the transfer stopped after moves went out (the last acknowledged "
                              "waypoint is printed; resume\n"
                              "with --from), 2 = nothing was sent: bad input, refused by a check (limits, "
                              "speed cap, verification,\n"
                              "power, homing, the arm not where the path starts) or no robot answering. "
                              "With --from K --approach an arm\n"
                              "that is elsewhere first moves back to waypoint K-1, the last acknowledged."));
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
    Options o(p);
    if (!o.isSet(port) && !o.flag(dry)) o.reject(port, "required (or --dry-run)");
    if (!o.ok()) return o.fail();

    const auto prof = robot::loadProfile(p.value(profile));
    if (!prof.ok()) return inputError(prof.error);
    a.profile = *prof.profile;
    // Any integer here: preparePath() refuses a speed outside the profile's cap, naming the cap.
    a.speedPct = o.number(speed, Range<int>{}, a.profile.defaultSpeedPct);
    const auto b = o.maybeChoice<int>(
        baud, {{"9600", 9600}, {"19200", 19200}, {"38400", 38400}, {"57600", 57600}, {"115200", 115200}});
    if (b) a.profile.serial.baud = *b;
    a.from = o.maybe(from, atLeast(0));
    a.input = p.positionalArguments()[0];
    if (isPathCsv(a.input) && !o.isSet(scenarioOpt) && !o.flag(unverified))
        o.reject(scenarioOpt, "a path CSV needs a scenario to be verified against (or --unverified)");
    if (!o.ok()) return o.fail();
    a.scenario = p.value(scenarioOpt);
    a.port = p.value(port);
    a.log = p.value(log);
    a.approach = o.flag(approach);
    a.dry = o.flag(dry);
    return -1;
}

void printChecks(const RobotPathInput& in, const robot::PreparedPath& path, const SendArgs& a) {
    std::printf("path: %s\n", in.source.c_str());
    std::printf(
        "checks: %zu waypoints (from %d rows), joint limits OK, max step %.3f deg, speed %d %% (cap %d %%)\n",
        path.waypoints.size(), path.sourceRows, path.maxStepDeg, a.speedPct, a.profile.speedCapPct);
    std::printf("predicted duration: %.1f s\n", path.seconds);
    std::fflush(stdout);
}

// One line that rewrites itself on a terminal; every 10th waypoint (and the last) in a log.
void printProgress(bool tty, int acked, int total, double elapsedS, double remainingS) {
    if (tty) {
        std::printf("\rwaypoint %d/%d  elapsed %.1f s  remaining %.1f s   ", acked, total, elapsedS,
                    remainingS);
    } else if (acked % 10 == 0 || acked == total) {
        std::printf("waypoint %d/%d  elapsed %.1f s  remaining %.1f s\n", acked, total, elapsedS, remainingS);
    }
    std::fflush(stdout);
}

// The outcome line (and how to resume); returns the exit code: 0 at the goal, 2 when no motion command
// went out (refused by a check, or no robot answering), 1 when the transfer stopped after moves went out.
int printOutcome(const SendArgs& a, bool tty, robot::Sender::Outcome outcome, const QString& msg, int last,
                 int total) {
    using O = robot::Sender::Outcome;
    if (tty) std::printf("\n");
    std::fflush(stdout);
    if (outcome == O::Done) {
        std::printf("done: %s\n", qPrintable(msg));
        std::fflush(stdout);
        return kOk;
    }
    if (outcome == O::NothingSent) {
        std::fprintf(stderr, "hppm: not sent: %s\n", qPrintable(msg));
        return kBadInput;
    }
    std::printf("stopped: %s\n", qPrintable(msg));
    if (last + 1 < total)
        std::printf("resume: hppm send %s --port DEV --from %d\n", qPrintable(a.input), last + 1);
    std::fflush(stdout);
    return kFailed;
}

void writeTransferLog(const QString& file, const QStringList& lines) {
    if (file.isEmpty()) return;
    if (const std::string err = io::saveBytes(lines.join(QLatin1Char('\n')).toUtf8() + '\n', file);
        !err.empty())
        std::fprintf(stderr, "hppm: transfer log: %s\n", err.c_str());
}

// Opens the port and sends waypoints first..N-1; returns the exit code.
int runTransfer(const SendArgs& a, const robot::PreparedPath& path, int first) {
    robot::RobotSession session(a.profile);
    const bool tty = isatty(STDOUT_FILENO) != 0;
    int result = kFailed;
    QObject::connect(&session, &robot::RobotSession::connectFailed, [&](const QString& m) {
        std::fprintf(stderr, "hppm: cannot open %s\n", qPrintable(m));
        result = kBadInput;
        QCoreApplication::quit();
    });
    // Running this command is the user's explicit request to send.
    QObject::connect(&session, &robot::RobotSession::connected,
                     [&] { session.start(path, first, a.approach); });
    QObject::connect(&session, &robot::RobotSession::transferNotice, [&](const QString& text) {
        std::printf("%s\n", qPrintable(text));
        std::fflush(stdout);
    });
    QObject::connect(
        &session, &robot::RobotSession::progress,
        [&](int acked, int total, double el, double rem) { printProgress(tty, acked, total, el, rem); });
    QObject::connect(&session, &robot::RobotSession::transferFinished,
                     [&](bool, const QString& msg, int last) {
                         result = printOutcome(a, tty, session.transferOutcome(), msg, last,
                                               static_cast<int>(path.waypoints.size()));
                         QCoreApplication::quit();
                     });
    QTimer::singleShot(0, &session, [&] {
        session.open(std::make_unique<robot::SerialTransport>(a.port, a.profile.serial));
    });
    QCoreApplication::exec();
    writeTransferLog(a.log, session.transferLog());
    return result;
}

}  // namespace

int cmdSend(const QStringList& args) {
    QCommandLineParser p;
    SendArgs a;
    if (const int exit = parseSendArgs(p, args, a); exit >= 0) return exit;
    // The path is planned (or a CSV certified) within the profile's joint limits: the sender's own limit
    // check below is the second line of defence, never the first.
    const RobotPathInput in = loadRobotPath(a.input, a.scenario, &a.profile);
    // A path that does not plan or verify is refused like any other check: nothing is sent (exit 2).
    if (!in.error.empty()) return inputError("refused, nothing sent: " + in.error);
    const robot::PrepareResult pr = robot::preparePath(a.profile, in.rows, a.speedPct);
    if (!pr.ok()) return inputError("refused, nothing sent: " + pr.error);
    const robot::PreparedPath& path = *pr.path;
    const int last = static_cast<int>(path.waypoints.size()) - 1;
    if (a.from && *a.from > last) {
        return inputError("--from: expected a waypoint index in [0, " + std::to_string(last) + "], got '" +
                          std::to_string(*a.from) + "'");
    }
    const int first = a.from.value_or(0);
    printChecks(in, path, a);
    if (a.dry) return kOk;
    // The panel's rule: a bare name is /dev/NAME, a link is followed, and a file that cannot be a serial port
    // is named as such (not "Inappropriate ioctl for device").
    QString why;
    a.port = robot::resolvePortDevice(a.port, &why);
    if (a.port.isEmpty()) return inputError("--" + why.toStdString());
    return runTransfer(a, path, first);
}

}  // namespace hppm::cli
