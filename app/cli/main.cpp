// hppm — the command-line planner. Exit codes: 0 success, 1 planning/verification failed, 2 bad input or
// usage.

#include <QCoreApplication>
#include <array>

#include "Cli.h"

namespace {

struct Command {
    const char* name;
    const char* summary;
    int (*run)(const QStringList&);
};

// Add a subcommand here (and its file in app/CMakeLists.txt).
const std::array kCommands{
    Command{"plan", "plan SCENARIO            plan a path (file or built-in name) and verify it",
            hppm::cli::cmdPlan},
    Command{"verify", "verify SCENARIO PATH.csv  check a path with the exact verifier", hppm::cli::cmdVerify},
    Command{"settings", "settings                 the scenario file's planner settings as a Markdown table",
            hppm::cli::cmdSettings},
    Command{"list", "list                     list the built-in scenarios", hppm::cli::cmdList},
    Command{"cat", "cat NAME                 print a built-in scenario's JSON", hppm::cli::cmdCat},
    Command{"cspace", "cspace SCENARIO --plane|--joints i,j  draw a C-space slice (PNG, CSV, --bench)",
            hppm::cli::cmdCSpace},
    Command{"sim", "sim [--link PATH]        serve a simulated CataLyst-5 on a pseudo-terminal",
            hppm::cli::cmdSim},
    Command{"send", "send SCENARIO --port DEV check a path and send it to the robot", hppm::cli::cmdSend},
    Command{"export", "export SCENARIO --rapl3 F write the path as a RAPL-3 program", hppm::cli::cmdExport},
    Command{"bench", "bench [SCENARIO...]      time the planners side by side (hppm, OMPL)",
            hppm::cli::cmdBenchExec},
    Command{"tune", "tune SCENARIO --out F    find aux rows and repulsion values that reach the goal",
            hppm::cli::cmdTune},
    Command{"tune-suite",
            "tune-suite --count N --seed S  plain planning vs hppm tune vs OMPL on a random suite",
            hppm::cli::cmdTuneSuite},
    Command{"soak", "soak --count N --seed S   plan generated scenarios, check every run ends cleanly",
            hppm::cli::cmdSoak},
    Command{"serial-soak",
            "serial-soak --count N    send paths to the simulator with faults, check none is lost",
            hppm::cli::cmdSerialSoak},
};

void printUsage(FILE* to) {
    std::fprintf(to, "usage: hppm <command> [options]\n\ncommands:\n");
    for (const auto& c : kCommands) std::fprintf(to, "  %s\n", c.summary);
    std::fprintf(to, "\n'hppm <command> --help' shows the options of each command.\n");
}

}  // namespace

int main(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    QCoreApplication::setApplicationName(QStringLiteral("hppm"));
    QCoreApplication::setApplicationVersion(QStringLiteral(HPPM_VERSION));
    QStringList args = QCoreApplication::arguments();
    if (args.size() < 2) {
        printUsage(stderr);
        return hppm::cli::kBadInput;
    }
    const QString cmd = args[1];
    if (cmd == QLatin1String("--help") || cmd == QLatin1String("-h") || cmd == QLatin1String("help")) {
        printUsage(stdout);
        return hppm::cli::kOk;
    }
    if (cmd == QLatin1String("--version")) {
        std::printf("hppm %s\n", HPPM_VERSION);
        return hppm::cli::kOk;
    }
    args.removeAt(1);
    args[0] = QStringLiteral("hppm ") + cmd;
    for (const auto& c : kCommands) {
        if (cmd == QLatin1String(c.name)) return c.run(args);
    }
    std::fprintf(stderr, "hppm: unknown command '%s'\n\n", qPrintable(cmd));
    printUsage(stderr);
    return hppm::cli::kBadInput;
}
