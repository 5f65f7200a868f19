// hppm-studio: the desktop app. `hppm-studio [SCENARIO]`, `--screenshot FILE.png [SCENARIO]` (render the
// window after the first plan and exit) and `--bench-replan N [SCENARIO]` (re-plan latency after N repulsion
// changes, request -> result drawn). `--screenshot-autotune PREFIX [SCENARIO]` runs Plan > Auto-tune and
// writes PREFIX-running.png (progress dialog over the plane view) and PREFIX-result.png (the tuned plan).
// The interactive studio autosaves unsaved changes (`--autosave SECONDS`, default 60, 0 = off) and offers to
// restore what a crashed studio left.

#include <qcustomplot.h>

#include <QApplication>
#include <QCommandLineParser>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QMessageBox>
#include <QPainter>
#include <QTimer>
#include <algorithm>
#include <cstdio>
#include <optional>
#include <vector>

#include "AutoTuneDialog.h"
#include "CSpaceView.h"
#include "StudioPanels.h"
#include "StudioTuner.h"
#include "TuneController.h"
#include "hppm/ui/Autosave.h"
#include "hppm/ui/MainWindow.h"
#include "hppm/ui/PlanController.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/WorkspaceView.h"

using hppm::ui::MainWindow;

namespace {

// Changes obstacle 0's repulsion N times (alternating +-1 % around its value, as a slider drag does), waits
// for each result to be drawn and prints median and max of request -> drawn and edit -> drawn.
int benchReplan(MainWindow& w, int n) {
    auto* doc = w.document();
    if (doc->scenario().obstacles.empty()) {
        std::fprintf(stderr, "hppm-studio: --bench-replan needs a scenario with obstacles\n");
        return 2;
    }
    const double p0 = doc->scenario().obstacles[0].repulsion;
    std::vector<double> requestMs, editMs, planMs, overheadMs;
    QElapsedTimer editClock;
    int done = -1;  // -1: waiting for the initial plan
    auto next = [&] {
        const double f = 1.0 + 0.01 * ((done % 4) - 1.5);
        editClock.start();
        doc->setRepulsion(0, p0 * f);
    };
    QObject::connect(&w, &MainWindow::planShown, &w, [&](quint64, double latencyMs) {
        if (done >= 0) {
            requestMs.push_back(latencyMs);
            editMs.push_back(static_cast<double>(editClock.nsecsElapsed()) * 1e-6);
            planMs.push_back(w.lastResult().seconds * 1e3);
            overheadMs.push_back(latencyMs - planMs.back());
        }
        ++done;
        if (done < n) {
            QTimer::singleShot(0, &w, next);
        } else {
            QApplication::exit(0);
        }
    });
    const int rc = QApplication::exec();
    auto report = [](const char* what, std::vector<double> v) {
        std::sort(v.begin(), v.end());
        const double med = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
        std::printf("%-22s median %.2f ms  max %.2f ms  min %.2f ms  (n = %zu)\n", what, med, v.back(),
                    v.front(), v.size());
    };
    std::printf("re-plan after a repulsion change of %s on '%s':\n",
                doc->scenario().obstacles[0].name.c_str(), doc->scenario().name.c_str());
    report("request -> drawn", requestMs);
    report("edit -> drawn", editMs);
    report("planner alone", planMs);
    report("thread hand-off + drawing", overheadMs);
    return rc;
}

// The window with the auto-tune dialog painted where it sits (it is a separate top-level window).
QImage grabWithDialog(MainWindow& w, QWidget* dialog) {
    QImage img = w.grab().toImage();
    if (dialog && dialog->isVisible()) {
        QPainter p(&img);
        const QPoint at = dialog->frameGeometry().topLeft() - w.frameGeometry().topLeft();
        p.drawPixmap(at.x() < 0 || at.x() > img.width() - 100 ? (img.width() - dialog->width()) / 2 : at.x(),
                     at.y() < 0 || at.y() > img.height() - 100 ? img.height() / 3 : at.y(), dialog->grab());
    }
    return img;
}

// Runs Plan > Auto-tune: PREFIX-running.png once a connected plane's channel is on screen (or any plane after
// 60 % of the budget without one), PREFIX-result.png after the tuned plan is drawn (or the failure message).
int screenshotAutotune(MainWindow& w, const hppm::ui::StudioPanels& panels, const QString& prefix) {
    hppm::ui::StudioTuner* t = panels.tuner;
    bool running = false;
    QElapsedTimer clock;
    QObject::connect(
        t->controller(), &hppm::ui::TuneController::progressed, &w, [&](const hppm::tune::TuneProgress& p) {
            const bool channel = p.connected && !p.targetPath.empty();
            if (running || !t->dialog() || !(channel || clock.elapsed() > 600 * t->budgetSeconds())) return;
            running = true;
            // Now, while the dialog is up: this slot runs right after the tuner drew the overlay, and the run
            // may end within the next event-loop turn.
            for (QCustomPlot* plot : panels.cspace->findChildren<QCustomPlot*>()) plot->replot();
            const QString f = prefix + QStringLiteral("-running.png");
            if (!grabWithDialog(w, t->dialog()).save(f))
                std::fprintf(stderr, "hppm-studio: cannot write %s\n", qPrintable(f));
        });
    QObject::connect(
        t, &hppm::ui::StudioTuner::tuneFinished, &w, [&w, t, prefix](bool ok, bool, const QString& why) {
            std::printf("auto-tune %s: %s\n", ok ? "applied" : "not applied", qPrintable(why));
            auto shoot = [&w, t, prefix, ok] {
                // Let the C-space dock compute the tuned plane, then grab.
                QTimer::singleShot(ok ? 2500 : 300, &w, [&w, t, prefix, ok] {
                    const QString f = prefix + QStringLiteral("-result.png");
                    const bool saved = grabWithDialog(w, t->messageBox()).save(f);
                    if (!saved) std::fprintf(stderr, "hppm-studio: cannot write %s\n", qPrintable(f));
                    QApplication::exit(saved && ok ? 0 : 1);
                });
            };
            if (ok) {
                QObject::connect(&w, &MainWindow::planShown, &w, shoot, Qt::SingleShotConnection);
            } else {
                shoot();
            }
        });
    QObject::connect(
        &w, &MainWindow::planShown, &w,
        [&] {
            // A tall C-space dock (after the first layout): the plane being screened is what the pictures
            // show.
            auto* cs = w.findChild<QDockWidget*>(QStringLiteral("cspaceDock"));
            auto* params = w.findChild<QDockWidget*>(QStringLiteral("parametersDock"));
            if (cs && params) w.resizeDocks({params, cs}, {360, 700}, Qt::Vertical);
            clock.start();
            if (!t->run()) QApplication::exit(2);
        },
        Qt::SingleShotConnection);
    return QApplication::exec();
}

struct StudioArgs {
    QString scenario;         // empty: the built-in case1
    QString shot, tuneShot;   // --screenshot FILE, --screenshot-autotune PREFIX
    int benchReplan = 0;      // --bench-replan N (0 = no)
    double autosaveS = 60;    // 0 = off
    qulonglong tuneSeed = 1;  // Plan > Auto-tune
    double tuneBudgetS = 30;
    bool headless() const { return !shot.isEmpty() || benchReplan > 0 || !tuneShot.isEmpty(); }
};

// Parses and checks the command line; an exit code when the studio must not start.
std::optional<int> parseStudioArgs(const QApplication& app, StudioArgs& a) {
    QCommandLineParser p;
    p.setApplicationDescription(
        QStringLiteral("HPPM Studio: plan collision-free paths of planar arms by homotopy "
                       "continuation. Opens the built-in case1 when no SCENARIO is given."));
    p.addHelpOption();
    p.addVersionOption();
    p.addPositionalArgument(QStringLiteral("scenario"), QStringLiteral("scenario file or built-in name"));
    QCommandLineOption shot(QStringLiteral("screenshot"),
                            QStringLiteral("render the window to FILE.png after the first plan and exit"),
                            QStringLiteral("FILE.png"));
    QCommandLineOption bench(QStringLiteral("bench-replan"),
                             QStringLiteral("measure the re-plan latency over N repulsion changes and exit"),
                             QStringLiteral("N"));
    QCommandLineOption autosave(
        QStringLiteral("autosave"),
        QStringLiteral("autosave unsaved changes every SECONDS (default 60, 0 = off) for crash recovery"),
        QStringLiteral("SECONDS"), QStringLiteral("60"));
    QCommandLineOption tuneShot(QStringLiteral("screenshot-autotune"),
                                QStringLiteral("run Plan > Auto-tune, write PREFIX-running.png (mid-run) and "
                                               "PREFIX-result.png, exit 0 when tuned"),
                                QStringLiteral("PREFIX"));
    QCommandLineOption tuneSeed(QStringLiteral("seed"), QStringLiteral("auto-tune seed (default 1)"),
                                QStringLiteral("S"), QStringLiteral("1"));
    QCommandLineOption tuneBudget(QStringLiteral("budget-s"),
                                  QStringLiteral("auto-tune time budget in seconds (default 30)"),
                                  QStringLiteral("S"), QStringLiteral("30"));
    p.addOptions({shot, bench, autosave, tuneShot, tuneSeed, tuneBudget});
    p.process(app);
    auto fail = [](const char* msg) {
        std::fprintf(stderr, "hppm-studio: %s\n", msg);
        return 2;
    };
    if (p.positionalArguments().size() > 1) return fail("at most one SCENARIO");
    bool okSeed = false, okBudget = false, okAutosave = false;
    a.tuneSeed = p.value(tuneSeed).toULongLong(&okSeed);
    a.tuneBudgetS = p.value(tuneBudget).toDouble(&okBudget);
    if (!okSeed || !okBudget || !(a.tuneBudgetS > 0) || a.tuneBudgetS > 86400)
        return fail("--seed must be a non-negative integer, --budget-s in (0, 86400]");
    a.autosaveS = p.value(autosave).toDouble(&okAutosave);
    if (!okAutosave || !(a.autosaveS >= 0) || a.autosaveS > 86400)
        return fail("--autosave: SECONDS must be a number from 0 to 86400");
    if (p.isSet(bench)) {
        bool ok = false;
        a.benchReplan = p.value(bench).toInt(&ok);
        if (!ok || a.benchReplan < 1 || a.benchReplan > 100000)
            return fail("--bench-replan: N must be a positive integer");
    }
    if (!p.positionalArguments().isEmpty()) a.scenario = p.positionalArguments().first();
    a.shot = p.value(shot);
    a.tuneShot = p.value(tuneShot);
    return std::nullopt;
}

// Autosaves every `seconds` and offers (on a real screen) to restore what a crashed studio left.
void startAutosave(MainWindow& w, double seconds) {
    hppm::ui::Autosave* a =
        hppm::ui::attachAutosave(w, hppm::ui::RecoveryStore::defaultDir(), static_cast<int>(seconds * 1000));
    // Without a real screen (offscreen, minimal) nobody could answer a modal box: keep the files.
    const QString platform = QGuiApplication::platformName();
    const bool canAsk = platform != QLatin1String("offscreen") && platform != QLatin1String("minimal");
    QTimer::singleShot(0, &w, [&w, a, canAsk] {
        hppm::ui::RecoveryPrompt prompt;
        if (canAsk) prompt = [&w](const hppm::ui::RecoveryEntry& e) { return hppm::ui::askRecovery(&w, e); };
        hppm::ui::recoverInto(w, *a, prompt);
    });
}

// --screenshot: grabs the window once the first plan is drawn and exits (1 after 120 s without a plan).
int screenshotAfterFirstPlan(MainWindow& w, const QString& file) {
    QObject::connect(&w, &MainWindow::planShown, &w, [&w, file] {
        // Let queued replots and layout settle, then grab the whole window.
        QTimer::singleShot(150, &w, [&w, file] {
            const bool ok = w.grab().save(file);
            if (!ok) std::fprintf(stderr, "hppm-studio: cannot write %s\n", qPrintable(file));
            QApplication::exit(ok ? 0 : 1);
        });
    });
    QTimer::singleShot(120000, &w, [] {
        std::fprintf(stderr, "hppm-studio: no plan result within 120 s\n");
        QApplication::exit(1);
    });
    return QApplication::exec();
}

}  // namespace

int main(int argc, char** argv) {
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("HPPM"));
    QApplication::setApplicationName(QStringLiteral("hppm-studio"));
    QApplication::setApplicationVersion(QStringLiteral(HPPM_VERSION));
    StudioArgs a;
    if (const auto exit = parseStudioArgs(app, a)) return *exit;

    const bool headless = a.headless();
    MainWindow w(nullptr, !headless);
    const hppm::ui::StudioPanels panels = hppm::ui::attachStudioPanels(w);
    panels.tuner->setSeed(a.tuneSeed);
    panels.tuner->setBudgetSeconds(a.tuneBudgetS);
    if (headless) w.setConfirmDiscard(false);
    if (!a.scenario.isEmpty()) {
        const QString err = w.openFile(a.scenario);
        if (!err.isEmpty() && headless) {
            std::fprintf(stderr, "hppm-studio: %s\n", qPrintable(err));
            return 2;
        }
    }
    if (headless) w.resize(1400, 900);
    w.show();
    // Headless runs edit nothing: they neither autosave nor touch what other studios left behind.
    if (!headless && a.autosaveS > 0) startAutosave(w, a.autosaveS);
    if (a.benchReplan > 0) return benchReplan(w, a.benchReplan);
    if (!a.tuneShot.isEmpty()) return screenshotAutotune(w, panels, a.tuneShot);
    if (!a.shot.isEmpty()) return screenshotAfterFirstPlan(w, a.shot);
    return QApplication::exec();
}
