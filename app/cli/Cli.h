#pragma once
// Shared helpers of the hppm subcommands. Each subcommand lives in its own file and is listed in main.cpp.

#include <QCommandLineParser>
#include <QStringList>
#include <cstdio>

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
int cmdSoak(const QStringList& args);

}  // namespace hppm::cli
