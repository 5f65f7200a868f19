// hppm bench: runs hppm-bench (next to this executable) with the same arguments. The benchmark lives in its
// own binary because it replaces malloc/free to count heap use, which the CLI itself must not do. (hppm
// cspace --png runs hppm-cspace-png the same way.)
#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QProcess>

#include "Cli.h"

namespace hppm::cli {

int execSibling(const char* name, const QStringList& args, const char* what) {
    const QString exe = QDir(QCoreApplication::applicationDirPath()).filePath(QString::fromUtf8(name));
    if (!QFileInfo(exe).isExecutable()) {
        return inputError(std::string(what) + ": " + exe.toStdString() + " not found (build the " + name +
                          " target)");
    }
    QProcess p;
    p.setProcessChannelMode(QProcess::ForwardedChannels);
    p.setInputChannelMode(QProcess::ForwardedInputChannel);
    p.start(exe, args.mid(1));
    if (!p.waitForStarted()) return inputError(std::string(what) + ": cannot start " + exe.toStdString());
    p.waitForFinished(-1);
    if (p.exitStatus() != QProcess::NormalExit)
        return inputError(std::string(what) + ": " + name + " crashed");
    return p.exitCode();
}

int cmdBenchExec(const QStringList& args) {
    return execSibling("hppm-bench", args, "bench");
}

}  // namespace hppm::cli
