// hppm sim: a simulated CataLyst-5 controller on a pseudo-terminal, with fault injection for tests.

#include <QFile>
#include <QTimer>
#include <atomic>
#include <csignal>
#include <optional>

#include "Cli.h"
#include "hppm/io/AppendFile.h"
#include "hppm/io/ProfileJson.h"
#include "hppm/serial/PtyServer.h"

namespace hppm::cli {

namespace {
std::atomic<bool> g_stop{false};
extern "C" void onSignal(int) {
    g_stop = true;
}

struct SimArgs {
    robot::SimOptions so;
    double delayMs = 0;
    QString profile, link;
    std::optional<QString> log;  // --log FILE
};

// Parses and checks the options; an exit code when the command must stop here.
std::optional<int> parseSimArgs(const QStringList& args, SimArgs& a) {
    QCommandLineParser p;
    addHelp(
        p,
        QStringLiteral(
            "hppm sim: serve a simulated CataLyst-5 controller (the protocol of docs/robot.md) on a\n"
            "pseudo-terminal. Prints 'serving DEVICE' (again after every hang-up) and runs until stopped."));
    const QCommandLineOption link(QStringLiteral("link"), QStringLiteral("keep a symlink PATH to the device"),
                                  QStringLiteral("PATH"));
    const QCommandLineOption profile(QStringLiteral("profile"), QStringLiteral("robot profile JSON"),
                                     QStringLiteral("FILE"));
    const QCommandLineOption scale(QStringLiteral("time-scale"),
                                   QStringLiteral("multiply motion times (0.01 = 100x faster; default 1)"),
                                   QStringLiteral("X"));
    const QCommandLineOption log(QStringLiteral("log"),
                                 QStringLiteral("append every executed command to FILE"),
                                 QStringLiteral("FILE"));
    const QCommandLineOption drop(QStringLiteral("drop-after"),
                                  QStringLiteral("hang up when command N+1 arrives (once)"),
                                  QStringLiteral("N"));
    const QCommandLineOption garbage(QStringLiteral("garbage-rate"),
                                     QStringLiteral("probability of a noise byte before each output byte"),
                                     QStringLiteral("P"));
    const QCommandLineOption delay(QStringLiteral("delay-ms"), QStringLiteral("output latency"),
                                   QStringLiteral("MS"));
    const QCommandLineOption fail(QStringLiteral("fail-command"),
                                  QStringLiteral("answer the K-th motion command with an error"),
                                  QStringLiteral("K"));
    const QCommandLineOption power(QStringLiteral("power-off-after"),
                                   QStringLiteral("arm power goes off after N motion commands"),
                                   QStringLiteral("N"));
    const QCommandLineOption unhomed(QStringLiteral("unhomed"), QStringLiteral("start not homed"));
    const QCommandLineOption seed(QStringLiteral("seed"), QStringLiteral("noise seed"), QStringLiteral("S"));
    p.addOptions({link, profile, scale, log, drop, garbage, delay, fail, power, unhomed, seed});
    p.process(args);
    if (!p.positionalArguments().isEmpty()) return usageError(p, QStringLiteral("sim takes no arguments"));

    Options o(p);
    a.so.timeScale = o.number(scale, closed(1e-4, 100.0), 1.0);
    a.so.dropAfter = o.number(drop, atLeast(0), -1);
    a.so.garbageRate = o.number(garbage, closed(0.0, 1.0), 0.0);
    a.delayMs = o.number(delay, closed(0.0, 60000.0), 0.0);
    a.so.failCommand = o.number(fail, atLeast(1), -1);
    a.so.powerOffAfter = o.number(power, atLeast(0), -1);
    a.so.seed = o.number(seed, atLeast(0u), 1u);
    a.so.homed = !o.flag(unhomed);
    if (!o.ok()) return o.fail();
    a.profile = p.value(profile);
    a.link = p.value(link);
    a.log = p.isSet(log) ? std::optional<QString>(p.value(log)) : std::nullopt;
    return std::nullopt;
}

// Serves `session` on a pseudo-terminal (and `link`) until SIGINT/SIGTERM; an exit code.
int serve(robot::SimSession& session, const QString& link) {
    robot::PtyServer server(&session, link);
    QObject::connect(&server, &robot::PtyServer::serving, [](const QString& dev) {
        std::printf("serving %s\n", qPrintable(dev));
        std::fflush(stdout);
    });
    QObject::connect(&server, &robot::PtyServer::hungUp, [] {
        std::printf("hung up\n");
        std::fflush(stdout);
    });
    QString err;
    if (!server.start(&err)) {
        std::fprintf(stderr, "hppm: %s\n", qPrintable(err));
        return kFailed;
    }
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    QTimer stopPoll;
    QObject::connect(&stopPoll, &QTimer::timeout, [] {
        if (g_stop) QCoreApplication::quit();
    });
    stopPoll.start(50);
    QCoreApplication::exec();
    return kOk;
}

}  // namespace

int cmdSim(const QStringList& args) {
    SimArgs a;
    if (const auto exit = parseSimArgs(args, a)) return *exit;
    const auto prof = robot::loadProfile(a.profile);
    if (!prof.ok()) return inputError(prof.error);

    robot::SimSession session(*prof.profile, a.so, static_cast<int>(a.delayMs));
    // The executed log is the ground truth of the tests: a line it could not take (a full disk) is said at
    // once and makes the exit code 1, never a silently shorter log.
    io::AppendFile logFile;
    bool logFailed = false;
    if (a.log) {
        if (const io::WriteOutcome r = logFile.open(QFile::encodeName(*a.log).toStdString()); !r.ok())
            return inputError(r.message);
        session.robot().onExecuted = [&logFile, &logFailed](const std::string& line) {
            // One write per line, unbuffered: a test reads it while the simulator runs.
            const io::WriteOutcome r = logFile.append(line + "\n");
            if (!r.ok() && !logFailed) {
                logFailed = true;
                std::fprintf(stderr, "hppm: --log: %s\n", r.message.c_str());
            }
        };
    }
    const int rc = serve(session, a.link);
    return rc != kOk ? rc : logFailed ? kFailed : kOk;
}

}  // namespace hppm::cli
