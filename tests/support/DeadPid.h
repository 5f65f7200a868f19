#pragma once
// Test support: a process id that was just in use and has exited, for the stale-lock and orphan tests of
// the autosave (a lock or session file naming it belongs to a dead studio).

#include <QProcess>
#include <QtGlobal>

namespace hppm::test {

/// The pid of a `true` that has exited (so no process has it now, barring immediate reuse).
inline qint64 deadPid() {
    QProcess p;
    p.start(QStringLiteral("true"), {});
    if (!p.waitForStarted()) qFatal("cannot start true");
    const qint64 pid = p.processId();
    p.waitForFinished();
    return pid;
}

}  // namespace hppm::test
