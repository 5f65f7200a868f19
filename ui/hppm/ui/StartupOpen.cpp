#include "hppm/ui/StartupOpen.h"

#include <QMessageBox>
#include <QStatusBar>

#include "hppm/ui/MainWindow.h"
#include "hppm/ui/ScenarioDocument.h"

namespace hppm::ui {

QMessageBox* reportStartupOpenFailure(MainWindow& w, const QString& named, const QString& error) {
    const QString shown = w.document()->displayName();
    w.statusBar()->showMessage(QObject::tr("Could not open %1 (%2). Showing %3 instead; %1 was not changed.")
                                   .arg(named, error, shown),
                               60000);
    if (!w.isVisible()) return nullptr;
    auto* box = new QMessageBox(QMessageBox::Critical, QObject::tr("Could not open %1").arg(named),
                                QObject::tr("Could not open %1:\n%2").arg(named, error), QMessageBox::Ok, &w);
    box->setInformativeText(
        QObject::tr(
            "The studio shows %1 instead: you are not editing %2. %2 was not changed; Save asks for a "
            "file name. Use File > Open… to try again.")
            .arg(shown, named));
    box->setObjectName(QStringLiteral("startupOpenFailure"));
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->setWindowModality(Qt::WindowModal);
    box->open();  // the event loop goes on (and a test is never blocked)
    return box;
}

}  // namespace hppm::ui
