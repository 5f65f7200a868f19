#pragma once
// Runs the hppm binary under test (HPPM_CLI) as a script would, and captures what it printed.

#include <QProcess>
#include <QString>
#include <QStringList>
#include <QtGlobal>

struct CliRun {
    int code;
    QString out, err;
};

inline CliRun runHppm(const QStringList& args, int timeoutMs = 120000) {
    QProcess p;
    p.start(QStringLiteral(HPPM_CLI), args);
    if (!p.waitForFinished(timeoutMs)) qFatal("hppm %s did not finish", qPrintable(args.value(0)));
    return {p.exitCode(), QString::fromUtf8(p.readAllStandardOutput()),
            QString::fromUtf8(p.readAllStandardError())};
}
