#pragma once
// Shared helpers of the hppm subcommands. Each subcommand lives in its own file and is listed in main.cpp.

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QStringList>
#include <cstdio>
#include <memory>

namespace hppm::cli {

constexpr int kOk = 0, kFailed = 1, kBadInput = 2;

inline int usageError(QCommandLineParser& p, const QString& msg) {
    std::fprintf(stderr, "hppm: %s\n\n%s", qPrintable(msg), qPrintable(p.helpText()));
    return kBadInput;
}

inline void addHelp(QCommandLineParser& p, const QString& description) {
    p.setApplicationDescription(description);
    p.addHelpOption();
}

/// Prints "hppm: <message>" to stderr and returns kBadInput.
inline int inputError(const std::string& message) {
    std::fprintf(stderr, "hppm: %s\n", message.c_str());
    return kBadInput;
}

// One function per subcommand: args[0] is "hppm <command>", the rest its arguments.
int cmdPlan(const QStringList& args);
int cmdVerify(const QStringList& args);
int cmdList(const QStringList& args);
int cmdCat(const QStringList& args);
int cmdSim(const QStringList& args);
int cmdSend(const QStringList& args);
int cmdExport(const QStringList& args);
int cmdCSpace(const QStringList& args);

/// The application object for a command line: a QApplication (offscreen without a display) for cspace.
std::unique_ptr<QCoreApplication> makeApplication(int& argc, char** argv);
int cmdBenchExec(const QStringList& args);  // hppm bench: execs hppm-bench
int cmdBench(const QStringList& args);      // the benchmark itself (in hppm-bench only)
int cmdTune(const QStringList& args);
int cmdSoak(const QStringList& args);
int cmdSerialSoak(const QStringList& args);
int cmdTuneSuite(const QStringList& args);  // needs hppm::sampling (OMPL or the stub)

}  // namespace hppm::cli
