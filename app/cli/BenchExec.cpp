// hppm bench: runs hppm-bench (next to this executable) with the same arguments. The benchmark lives in its
// own binary because it replaces malloc/free to count heap use, which the CLI itself must not do.
#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QProcess>

#include "Cli.h"

namespace hppm::cli {

int cmdBenchExec(const QStringList& args) {
    const QString exe = QDir(QCoreApplication::applicationDirPath()).filePath(QStringLiteral("hppm-bench"));
    if (!QFileInfo(exe).isExecutable()) {
        return inputError("bench: " + exe.toStdString() + " not found (build the hppm-bench target)");
    }
    QProcess p;
    p.setProcessChannelMode(QProcess::ForwardedChannels);
    p.setInputChannelMode(QProcess::ForwardedInputChannel);
    p.start(exe, args.mid(1));
    if (!p.waitForStarted()) return inputError("bench: cannot start " + exe.toStdString());
    p.waitForFinished(-1);
    if (p.exitStatus() != QProcess::NormalExit) return inputError("bench: hppm-bench crashed");
    return p.exitCode();
}

}  // namespace hppm::cli
