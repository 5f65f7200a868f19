#include "hppm/ui/Autosave.h"

#include <QDir>
#include <QFileInfo>
#include <QMessageBox>
#include <QPushButton>
#include <QStatusBar>
#include <QUndoStack>

#include "hppm/ui/MainWindow.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/WorkspaceView.h"

namespace hppm::ui {

Autosave::Autosave(ScenarioDocument* doc, const QString& dir, int intervalMs, QObject* parent)
    : QObject(parent), m_doc(doc), m_store(dir) {
    m_error = m_store.open();
    if (!m_error.isEmpty()) {
        qWarning("hppm: autosave is off: %s", qPrintable(m_error));
        return;
    }
    connect(m_doc, &ScenarioDocument::changed, this, [this] { m_dirty = true; });
    connect(m_doc->undoStack(), &QUndoStack::cleanChanged, this, &Autosave::onCleanChanged);
    m_dirty = m_doc->isModified();
    m_off = intervalMs <= 0;
    if (m_off) return;  // autosave off: the store stays open for recover() only
    connect(&m_timer, &QTimer::timeout, this, &Autosave::tick);
    m_timer.setInterval(intervalMs);
    m_timer.start();
}

void Autosave::onCleanChanged(bool clean) {
    // Clean = the document equals its file (or is a fresh built-in): the recovery copy would only be a
    // stale duplicate, and offering it after a crash would be wrong.
    if (clean) m_store.clear();
}

void Autosave::tick() {
    if (!m_store.isOpen() || m_ended) return;
    if (!m_doc->isModified()) {
        m_store.clear();
        return;
    }
    // A scenario is a few kB of JSON written at most once a period: the GUI thread can afford it.
    if (!m_dirty && m_store.hasFile()) return;
    const QString err = m_store.write(m_doc->scenario(), m_doc->filePath(), m_doc->baseName());
    if (!err.isEmpty()) {
        emit failed(err);
        return;  // m_dirty stays set: the next tick tries again
    }
    m_dirty = false;
    ++m_writes;
    emit autosaved(m_store.scenarioFile());
}

void Autosave::endSession() {
    m_ended = true;
    m_timer.stop();
    m_store.clear();
}

namespace {
QString whenOf(const RecoveryEntry& e) {
    return e.savedAt.toLocalTime().toString(QStringLiteral("yyyy-MM-dd HH:mm:ss"));
}
QString sizeText(qint64 bytes) {
    if (bytes < (1 << 20)) return QString::number((bytes + 1023) / 1024) + QStringLiteral(" KB");
    return QString::number(static_cast<double>(bytes) / (1 << 20), 'f', 1) + QStringLiteral(" MB");
}
}  // namespace

void Autosave::quarantine(const RecoveryEntry& e, RecoveryOutcome& out) {
    QString err;
    const QString moved = m_store.setAside(e, &err);
    out.problems << (moved.isEmpty()
                         ? tr("The recovery file %1 cannot be read (%2) and cannot be moved aside (%3); "
                              "it stays where it is.")
                               .arg(e.scenarioFile, QString::fromStdString(e.load.error), err)
                         : tr("%1 cannot be read: %2. It was moved to %3; nothing was restored from it.")
                               .arg(e.name.isEmpty() ? tr("An autosaved scenario")
                                                     : tr("The autosave of %1").arg(e.name),
                                    QString::fromStdString(e.load.error), moved));
    if (!moved.isEmpty()) out.setAsidePaths << moved;
}

void Autosave::dropBeyondLimits(std::vector<RecoveryEntry>& orphans, RecoveryOutcome& out) {
    // Newest first: keep the newest sessions that fit both bounds (the newest always), drop all older ones.
    // Unreadable ones do not count: they are moved aside, never deleted.
    std::vector<RecoveryEntry> kept;
    int count = 0;
    qint64 bytes = 0;
    bool full = false;
    for (RecoveryEntry& e : orphans) {
        if (!e.load.ok()) {
            kept.push_back(std::move(e));
            continue;
        }
        full =
            full || (count > 0 && (count + 1 > m_limits.maxSessions || bytes + e.bytes > m_limits.maxBytes));
        if (!full) {
            ++count;
            bytes += e.bytes;
            kept.push_back(std::move(e));
            continue;
        }
        out.dropped << tr("%1 from %2 (%3)").arg(e.name, whenOf(e), sizeText(e.bytes));
        out.droppedBytes += e.bytes;
        m_store.discard(e);
    }
    orphans = std::move(kept);
    if (out.dropped.isEmpty()) return;
    const auto n = out.dropped.size();
    out.droppedNote =
        (n == 1 ? tr("1 older unsaved session deleted") : tr("%1 older unsaved sessions deleted").arg(n)) +
        tr(" (%1) to keep at most %2 sessions and %3 of recovery files: %4.")
            .arg(sizeText(out.droppedBytes))
            .arg(m_limits.maxSessions)
            .arg(sizeText(m_limits.maxBytes), out.dropped.join(QStringLiteral("; ")));
}

RecoveryOutcome Autosave::recover(const RecoveryPrompt& prompt) {
    RecoveryOutcome out;
    bool asking = static_cast<bool>(prompt);
    std::vector<RecoveryEntry> orphans = m_store.claimOrphans();
    dropBeyondLimits(orphans, out);
    for (const RecoveryEntry& e : orphans) {
        if (!e.load.ok()) {
            quarantine(e, out);
            continue;
        }
        // A damaged last autosave whose previous one loads: that one is offered, and the damaged file is
        // kept (moved aside) once the user has restored or discarded the session.
        auto setAsideDamaged = [&] {
            QString err;
            const QString moved = m_store.setAside(e, &err);
            out.problems << tr("The last autosave of %1 cannot be read: %2. The autosave before it, from %3, "
                               "was offered instead; the damaged file %4.")
                                .arg(e.name, QString::fromStdString(e.damage), whenOf(e),
                                     moved.isEmpty() ? tr("stays where it is (%1)").arg(err)
                                                     : tr("was moved to %1").arg(moved));
            if (!moved.isEmpty()) out.setAsidePaths << moved;
        };
        if (!asking) {
            m_store.release(e);
            ++out.kept;
            continue;
        }
        ++out.offered;
        switch (prompt(e)) {
            case RecoveryChoice::Restore: {
                m_doc->restoreRecovered(*e.load.scenario, e.originalPath, e.name);
                // Our own slot takes it over before the orphan goes, so a crash right now loses nothing.
                m_dirty = true;
                tick();
                if (!m_store.hasFile()) {
                    m_store.release(e);
                } else if (e.fromBackup) {
                    setAsideDamaged();
                } else {
                    m_store.discard(e);
                }
                out.restored = true;
                out.restoredName = e.name;
                asking = false;  // one document per window: the rest wait for the next start
                break;
            }
            case RecoveryChoice::Discard:
                if (e.fromBackup) {
                    setAsideDamaged();
                } else {
                    m_store.discard(e);
                }
                ++out.discarded;
                break;
            case RecoveryChoice::Later:
                m_store.release(e);
                ++out.kept;
                asking = false;
                break;
        }
    }
    return out;
}

RecoveryChoice askRecovery(QWidget* parent, const RecoveryEntry& e) {
    const QString when = whenOf(e);
    QMessageBox box(QMessageBox::Question, QObject::tr("Recover unsaved changes"),
                    QObject::tr("Recover unsaved changes to %1 from %2?").arg(e.name, when),
                    QMessageBox::NoButton, parent);
    box.setInformativeText(
        (e.originalPath.isEmpty()
             ? QObject::tr("HPPM Studio (process %1) ended without saving this scenario.").arg(e.pid)
             : QObject::tr("HPPM Studio (process %1) ended without saving %2.")
                   .arg(e.pid)
                   .arg(QDir::toNativeSeparators(e.originalPath))) +
        (e.fromBackup ? QStringLiteral("\n\n") +
                            QObject::tr("Its last autosave is damaged (%1); this is the one before it.")
                                .arg(QString::fromStdString(e.damage))
                      : QString()) +
        QStringLiteral("\n\n") +
        QObject::tr("Restore opens the autosaved scenario as unsaved changes. Discard deletes the autosave. "
                    "Later keeps it for the next start."));
    QPushButton* restore = box.addButton(QObject::tr("Restore"), QMessageBox::AcceptRole);
    QPushButton* discard = box.addButton(QObject::tr("Discard"), QMessageBox::DestructiveRole);
    QPushButton* later = box.addButton(QObject::tr("Later"), QMessageBox::RejectRole);
    box.setDefaultButton(restore);
    box.setEscapeButton(later);
    box.exec();
    if (box.clickedButton() == restore) return RecoveryChoice::Restore;
    if (box.clickedButton() == discard) return RecoveryChoice::Discard;
    return RecoveryChoice::Later;
}

Autosave* attachAutosave(MainWindow& w, const QString& dir, int intervalMs) {
    auto* a = new Autosave(w.document(), dir, intervalMs, &w);
    QObject::connect(&w, &MainWindow::closeAccepted, a, &Autosave::endSession);
    QObject::connect(a, &Autosave::failed, &w, [&w](const QString& err) {
        w.statusBar()->showMessage(QObject::tr("Autosave failed: %1").arg(err), 10000);
    });
    if (!a->error().isEmpty()) w.statusBar()->showMessage(QObject::tr("Autosave is off: %1").arg(a->error()));
    return a;
}

RecoveryOutcome recoverInto(MainWindow& w, Autosave& a, const RecoveryPrompt& prompt) {
    const RecoveryOutcome out = a.recover(prompt);
    if (out.restored) {
        w.workspace()->setSelectedObstacle(-1);
        w.workspace()->clearResult();
        w.workspace()->fitToView();
        w.statusBar()->showMessage(
            QObject::tr("Recovered unsaved changes to %1: save them to keep them").arg(out.restoredName),
            15000);
    }
    QStringList said = out.problems;
    if (!out.droppedNote.isEmpty()) said << out.droppedNote;
    if (!said.isEmpty()) {
        for (const QString& p : said) qWarning("hppm: %s", qPrintable(p));
        w.statusBar()->showMessage(said.join(QLatin1Char(' ')), 30000);
        if (prompt && w.isVisible()) {
            auto* box = new QMessageBox(QMessageBox::Warning,
                                        out.problems.isEmpty() ? QObject::tr("Old recovery files deleted")
                                                               : QObject::tr("Recovery file unreadable"),
                                        said.join(QStringLiteral("\n\n")), QMessageBox::Ok, &w);
            box->setAttribute(Qt::WA_DeleteOnClose);
            box->open();  // non-modal: startup goes on
        }
    }
    return out;
}

}  // namespace hppm::ui
