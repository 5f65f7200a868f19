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
    connect(&m_timer, &QTimer::timeout, this, &Autosave::tick);
    m_timer.setInterval(std::max(1, intervalMs));
    m_timer.start();
    m_dirty = m_doc->isModified();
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

RecoveryOutcome Autosave::recover(const RecoveryPrompt& prompt) {
    RecoveryOutcome out;
    bool asking = static_cast<bool>(prompt);
    for (const RecoveryEntry& e : m_store.claimOrphans()) {
        if (!e.load.ok()) {
            QString err;
            const QString moved = m_store.setAside(e, &err);
            out.problems
                << (moved.isEmpty()
                        ? tr("The recovery file %1 cannot be read (%2) and cannot be moved aside (%3); "
                             "it stays where it is.")
                              .arg(e.scenarioFile, QString::fromStdString(e.load.error), err)
                        : tr("%1 cannot be read: %2. It was moved to %3; nothing was restored from it.")
                              .arg(e.name.isEmpty() ? tr("An autosaved scenario")
                                                    : tr("The autosave of %1").arg(e.name),
                                   QString::fromStdString(e.load.error), moved));
            if (!moved.isEmpty()) out.setAsidePaths << moved;
            continue;
        }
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
                if (m_store.hasFile()) {
                    m_store.discard(e);
                } else {
                    m_store.release(e);
                }
                out.restored = true;
                out.restoredName = e.name;
                asking = false;  // one document per window: the rest wait for the next start
                break;
            }
            case RecoveryChoice::Discard:
                m_store.discard(e);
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
    const QString when = e.savedAt.toLocalTime().toString(QStringLiteral("yyyy-MM-dd HH:mm:ss"));
    QMessageBox box(QMessageBox::Question, QObject::tr("Recover unsaved changes"),
                    QObject::tr("Recover unsaved changes to %1 from %2?").arg(e.name, when),
                    QMessageBox::NoButton, parent);
    box.setInformativeText(
        (e.originalPath.isEmpty()
             ? QObject::tr("HPPM Studio (process %1) ended without saving this scenario.").arg(e.pid)
             : QObject::tr("HPPM Studio (process %1) ended without saving %2.")
                   .arg(e.pid)
                   .arg(QDir::toNativeSeparators(e.originalPath))) +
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
    if (!out.problems.isEmpty()) {
        for (const QString& p : out.problems) qWarning("hppm: %s", qPrintable(p));
        w.statusBar()->showMessage(out.problems.join(QLatin1Char(' ')), 30000);
        if (prompt && w.isVisible()) {
            auto* box = new QMessageBox(QMessageBox::Warning, QObject::tr("Recovery file unreadable"),
                                        out.problems.join(QStringLiteral("\n\n")), QMessageBox::Ok, &w);
            box->setAttribute(Qt::WA_DeleteOnClose);
            box->open();  // non-modal: startup goes on
        }
    }
    return out;
}

}  // namespace hppm::ui
