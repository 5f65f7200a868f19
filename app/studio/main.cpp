// hppm-studio: the desktop app. `hppm-studio [SCENARIO]`, `--screenshot FILE.png [SCENARIO]` (render the
// window after the first plan and exit) and `--bench-replan N [SCENARIO]` (re-plan latency after N repulsion
// changes, request -> result drawn, with a breakdown; see docs/studio.md), `--bench-drag N [SCENARIO]` (a
// simulated slider drag of a repulsion: the time between successive drawn results) and `--bench-retune N
// [SCENARIO]` (edits that break a tuned plan, re-tuned incrementally; docs/autotune.md).
// `--screenshot-autotune PREFIX [SCENARIO]` runs Plan > Auto-tune and writes PREFIX-running.png (progress
// dialog over the plane view) and PREFIX-result.png (the tuned plan). The interactive studio autosaves
// unsaved changes (`--autosave SECONDS`, default 60, 0 = off) and offers to restore what a crashed studio
// left.

#include <qcustomplot.h>

#include <QApplication>
#include <QCommandLineParser>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QMessageBox>
#include <QPainter>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "hppm/ui/Autosave.h"
#include "hppm/ui/MainWindow.h"
#include "hppm/ui/PictureSave.h"
#include "hppm/ui/PlanController.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/StartupOpen.h"
#include "hppm/ui/WorkspaceView.h"
#include "hppm/ui/cspace/CSpaceView.h"
#include "hppm/ui/studio/StudioPanels.h"
#include "hppm/ui/tune/AutoTuneDialog.h"
#include "hppm/ui/tune/RetuneBench.h"
#include "hppm/ui/tune/StudioTuner.h"
#include "hppm/ui/tune/TuneController.h"

using hppm::ui::MainWindow;

namespace {

// The benches edit obstacle 0's repulsion: its value, or none (and the message) when there is no obstacle.
std::optional<double> benchRepulsion(MainWindow& w, const char* bench) {
    const auto& obstacles = w.document()->scenario().obstacles;
    if (!obstacles.empty()) return obstacles[0].repulsion;
    std::fprintf(stderr, "hppm-studio: %s needs a scenario with obstacles\n", bench);
    return std::nullopt;
}

// Counts the paint events a widget receives (the bench reports the workspace's paints per edit).
class PaintCounter : public QObject {
public:
    using QObject::QObject;
    int paints = 0;
    bool eventFilter(QObject* o, QEvent* e) override {
        if (e->type() == QEvent::Paint) ++paints;
        return QObject::eventFilter(o, e);
    }
};

// Median / max / min of a sample, one line.
void report(const char* what, std::vector<double> v) {
    if (v.empty()) {
        std::printf("%-30s (no sample)\n", what);
        return;
    }
    std::sort(v.begin(), v.end());
    const double med = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
    std::printf("%-30s median %7.2f ms  max %7.2f ms  min %7.2f ms  (n = %zu)\n", what, med, v.back(),
                v.front(), v.size());
}

double msOf(const QElapsedTimer& t) {
    return static_cast<double>(t.nsecsElapsed()) * 1e-6;
}

// The samples of --bench-replan. Phase 1: N edits, each made as soon as the previous result is drawn (the
// C-space grids of an edit are cancelled by the next one, as in a drag). Phase 2 ("settled"): a few edits,
// each waiting until the C-space dock has drawn its refined grid.
struct ReplanSamples {
    std::vector<double> request, edit, all, planner, hand, draw, paint, rest;           // phase 1
    std::vector<double> sEdit, sCoarse, sFine, passCoarse, passFine, csData, csReplot;  // phase 2
};

// Phase 2: `m` edits, each waiting for the C-space dock's refined pass (coarse and fine shown,
// edit-relative).
void settledPhase(MainWindow& w, hppm::ui::CSpaceView* cs, double p0, int m, ReplanSamples& out) {
    auto* doc = w.document();
    QElapsedTimer clock;
    int k = 0;
    bool fineSeen = false;
    auto edit = [&] {
        fineSeen = false;
        clock.start();
        doc->setRepulsion(0, p0 * (1.0 + 0.01 * ((k % 4) - 1.5)));
    };
    auto c1 = QObject::connect(&w, &MainWindow::pathDrawn, &w, [&] { out.sEdit.push_back(msOf(clock)); });
    auto c2 = QObject::connect(cs, &hppm::ui::CSpaceView::sceneShown, &w, [&](bool refined) {
        (refined ? out.sFine : out.sCoarse).push_back(msOf(clock));
        (refined ? out.passFine : out.passCoarse).push_back(cs->lastPassMs());
        out.csData.push_back(cs->lastRedrawMs());
        if (!refined || fineSeen) return;
        fineSeen = true;
        // Let the queued replot run, then take its time and go on.
        QTimer::singleShot(0, &w, [&] {
            out.csReplot.push_back(cs->lastReplotMs());
            if (++k < m) {
                edit();
            } else {
                QApplication::exit(0);
            }
        });
    });
    auto guard = new QTimer(&w);
    QObject::connect(guard, &QTimer::timeout, &w, [] {
        std::fprintf(stderr, "hppm-studio: the C-space grid did not arrive within 60 s\n");
        QApplication::exit(1);
    });
    guard->start(60000);
    edit();
    QApplication::exec();
    delete guard;
    QObject::disconnect(c1);
    QObject::disconnect(c2);
}

// Changes obstacle 0's repulsion N times (alternating +-1 % around its value, as a slider drag does), waits
// for each result to be drawn and prints median and max of request -> drawn and edit -> drawn, with the
// breakdown (planner, GUI drawing, C-space grid).
int benchReplan(MainWindow& w, hppm::ui::CSpaceView* cs, int n) {
    auto* doc = w.document();
    const std::optional<double> pStart = benchRepulsion(w, "--bench-replan");
    if (!pStart) return 2;
    const double p0 = *pStart;
    ReplanSamples s;
    QElapsedTimer editClock;
    int done = -1;  // -1: waiting for the initial plan
    auto next = [&] {
        const double f = 1.0 + 0.01 * ((done % 4) - 1.5);
        editClock.start();
        doc->setRepulsion(0, p0 * f);
    };
    PaintCounter counter;
    w.workspace()->installEventFilter(&counter);
    double drawnMs = 0;  // edit -> path drawn of the current edit
    auto c0 = QObject::connect(&w, &MainWindow::pathDrawn, &w, [&] { drawnMs = msOf(editClock); });
    auto conn = QObject::connect(&w, &MainWindow::planShown, &w, [&](quint64, double latencyMs) {
        if (done >= 0) {
            s.request.push_back(latencyMs);
            s.edit.push_back(drawnMs);
            s.all.push_back(msOf(editClock));
            s.planner.push_back(w.lastResult().seconds * 1e3);
            s.hand.push_back(latencyMs - s.planner.back() - w.timings().drawMs);
            s.draw.push_back(w.timings().drawMs);
            s.paint.push_back(w.timings().paintMs);
            s.rest.push_back(w.timings().finishMs);
        }
        ++done;
        if (done < n) {
            QTimer::singleShot(0, &w, next);
        } else {
            QApplication::exit(0);
        }
    });
    int rc = QApplication::exec();
    QObject::disconnect(conn);
    QObject::disconnect(c0);
    w.workspace()->removeEventFilter(&counter);
    const int paints = counter.paints;
    if (rc == 0) settledPhase(w, cs, p0, 5, s);
    std::printf("re-plan after a repulsion change of %s on '%s':\n",
                doc->scenario().obstacles[0].name.c_str(), doc->scenario().name.c_str());
    report("request -> drawn", s.request);
    report("edit -> drawn", s.edit);
    report("  planner (worker)", s.planner);
    report("  queue + hand-off", s.hand);
    report("  drawing the path (GUI)", s.draw);
    report("    workspace repaint", s.paint);
    std::printf("%-30s %.2f per edit\n", "    workspace paints",
                static_cast<double>(paints) / std::max(1, n));
    report("edit -> plots and labels too", s.all);
    report("  plots, labels (GUI, after)", s.rest);
    std::printf("settled edits (each waits for the refined C-space grid):\n");
    report("edit -> drawn", s.sEdit);
    report("edit -> C-space coarse shown", s.sCoarse);
    report("edit -> C-space fine shown", s.sFine);
    report("  coarse grid (worker)", s.passCoarse);
    report("  fine grid (worker)", s.passFine);
    report("  C-space data set (GUI)", s.csData);
    report("  C-space replot (GUI)", s.csReplot);
    return rc;
}

// Drags obstacle 0's repulsion like a slider: one edit every 16 ms (a 60 Hz mouse; edits the GUI thread
// cannot take in time coalesce, as mouse moves do), log-spaced from P to P * factor and back, merged into one
// undo step; then releases. Reports the time between successive drawn results during the drag and from the
// release to the drawn full result. The press and release set the interactive re-plan mode, as
// ParameterPanel::sliderDragged does; with `full` (--drag-full) it stays off and every edit is planned in
// full.
int benchDrag(MainWindow& w, int n, double factor, bool full) {
    auto* doc = w.document();
    const std::optional<double> pStart = benchRepulsion(w, "--bench-drag");
    if (!pStart) return 2;
    const double p0 = *pStart;
    QElapsedTimer clock;
    std::vector<double> drawnAt;  // ms since the drag's first edit
    std::vector<int> failed;
    int edits = 0, key = 0, early = 0;
    double releaseAt = -1, finalMs = -1;
    const char* finalStatus = "?";
    bool finalFull = false;
    bool started = false;
    auto* timer = new QTimer(&w);
    timer->setInterval(16);
    QObject::connect(timer, &QTimer::timeout, &w, [&] {
        if (edits == n) {
            timer->stop();
            releaseAt = msOf(clock);
            w.setInteractive(false);
            // No full run follows when every edit was planned in full (--drag-full) and the last is drawn.
            if (w.shownRequest() == w.planController()->latestRequest() && !w.planController()->busy()) {
                finalMs = 0;
                finalStatus = hppm::statusName(w.lastResult().status);
                finalFull = w.planController()->lastMode() == hppm::ui::PlanMode::Full;
                QApplication::exit(0);
            }
            return;
        }
        const double t = static_cast<double>(edits) / std::max(1, n - 1);  // 0 .. 1
        const double up = t < 0.5 ? 2 * t : 2 - 2 * t;                     // 0 .. 1 .. 0
        doc->setRepulsion(0, p0 * std::pow(factor, up), key);
        ++edits;
    });
    QObject::connect(&w, &MainWindow::pathDrawn, &w, [&](quint64 id) {
        if (!started) {  // the initial plan: start dragging
            started = true;
            key = doc->newMergeKey();
            if (!full) w.setInteractive(true);
            clock.start();
            timer->start();
            return;
        }
        if (releaseAt < 0) {
            drawnAt.push_back(msOf(clock));
            failed.push_back(w.lastResult().ok() ? 0 : 1);
            if (w.planController()->lastEarlyStop() != hppm::ui::EarlyStop::None) ++early;
        } else if (id == w.planController()->latestRequest()) {
            finalMs = msOf(clock) - releaseAt;
            finalStatus = hppm::statusName(w.lastResult().status);
            finalFull = w.planController()->lastMode() == hppm::ui::PlanMode::Full;
            QApplication::exit(0);
        }
    });
    QTimer::singleShot(120000, &w, [] {
        std::fprintf(stderr, "hppm-studio: --bench-drag did not finish within 120 s\n");
        QApplication::exit(1);
    });
    const int rc = QApplication::exec();
    std::vector<double> gaps;
    double prev = 0;
    for (double t : drawnAt) {
        gaps.push_back(t - prev);
        prev = t;
    }
    int nFailed = 0;
    for (int f : failed) nFailed += f;
    std::printf("drag of %s's repulsion on '%s': %d edits every 16 ms, P = %g -> %g -> %g, then release\n",
                doc->scenario().obstacles[0].name.c_str(), doc->scenario().name.c_str(), edits, p0,
                p0 * factor, p0);
    std::printf(
        "results drawn during the drag: %zu (%d failed, %d stopped early); superseded results dropped: %d; "
        "drag lasted %.1f ms\n",
        drawnAt.size(), nFailed, early, w.planController()->droppedResults(), releaseAt);
    report("gap between drawn results", gaps);
    std::printf("%-30s %.2f ms (%s run: %s)\n", "release -> result drawn", finalMs,
                finalFull ? "full" : "interactive", finalStatus);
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
            if (const std::string err = hppm::ui::savePng(grabWithDialog(w, t->dialog()), f); !err.empty())
                std::fprintf(stderr, "hppm-studio: %s\n", err.c_str());
        });
    QObject::connect(
        t, &hppm::ui::StudioTuner::tuneFinished, &w, [&w, t, prefix](bool ok, bool, const QString& why) {
            std::printf("auto-tune %s: %s\n", ok ? "applied" : "not applied", qPrintable(why));
            auto shoot = [&w, t, prefix, ok] {
                // Let the C-space dock compute the tuned plane, then grab.
                QTimer::singleShot(ok ? 2500 : 300, &w, [&w, t, prefix, ok] {
                    const QString f = prefix + QStringLiteral("-result.png");
                    const std::string err = hppm::ui::savePng(grabWithDialog(w, t->messageBox()), f);
                    const bool saved = err.empty();
                    if (!saved) std::fprintf(stderr, "hppm-studio: %s\n", err.c_str());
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

// The bench modes' options: --bench-replan N, --bench-drag N [--drag-factor F] [--drag-full].
void addBenchOptions(QCommandLineParser& p) {
    QCommandLineOption bench(QStringLiteral("bench-replan"),
                             QStringLiteral("measure the re-plan latency over N repulsion changes and exit"),
                             QStringLiteral("N"));
    QCommandLineOption drag(
        QStringLiteral("bench-drag"),
        QStringLiteral("drag obstacle 0's repulsion over N edits (P -> P * F -> P, one every "
                       "16 ms), report the gaps between drawn results, and exit"),
        QStringLiteral("N"));
    QCommandLineOption dragFactor(QStringLiteral("drag-factor"),
                                  QStringLiteral("--bench-drag's factor F (default 1000)"),
                                  QStringLiteral("F"), QStringLiteral("1000"));
    QCommandLineOption dragFull(
        QStringLiteral("drag-full"),
        QStringLiteral("--bench-drag without the interactive mode (every edit planned "
                       "in full)"));
    QCommandLineOption retune(
        QStringLiteral("bench-retune"),
        QStringLiteral("move an obstacle by 5 % of its size N times; re-tune each edit that breaks the plan; "
                       "report edit -> re-tuned path drawn, and exit"),
        QStringLiteral("N"));
    p.addOptions({bench, drag, dragFactor, dragFull, retune});
}

struct StudioArgs {
    QString scenario;          // empty: the built-in case1
    QString shot, tuneShot;    // --screenshot FILE, --screenshot-autotune PREFIX
    int benchReplan = 0;       // --bench-replan N (0 = no)
    int benchDrag = 0;         // --bench-drag N (0 = no)
    int benchRetune = 0;       // --bench-retune N (0 = no)
    double dragFactor = 1000;  // --drag-factor F
    bool dragFull = false;     // --drag-full
    double autosaveS = 60;     // 0 = off
    qulonglong tuneSeed = 1;   // Plan > Auto-tune
    double tuneBudgetS = 30;
    bool headless() const {
        return !shot.isEmpty() || benchReplan > 0 || benchDrag > 0 || benchRetune > 0 || !tuneShot.isEmpty();
    }
};

// The bench modes' values (--bench-replan N, --bench-drag N [--drag-factor F] [--drag-full]); an error or "".
const char* parseBenchArgs(const QCommandLineParser& p, StudioArgs& a) {
    if (p.isSet(QStringLiteral("bench-replan"))) {
        bool ok = false;
        a.benchReplan = p.value(QStringLiteral("bench-replan")).toInt(&ok);
        if (!ok || a.benchReplan < 1 || a.benchReplan > 100000)
            return "--bench-replan: N must be a positive integer";
    }
    if (p.isSet(QStringLiteral("bench-retune"))) {
        bool ok = false;
        a.benchRetune = p.value(QStringLiteral("bench-retune")).toInt(&ok);
        if (!ok || a.benchRetune < 1 || a.benchRetune > 100000)
            return "--bench-retune: N must be a positive integer";
    }
    if (p.isSet(QStringLiteral("bench-drag"))) {
        bool ok = false, okF = false;
        a.benchDrag = p.value(QStringLiteral("bench-drag")).toInt(&ok);
        a.dragFactor = p.value(QStringLiteral("drag-factor")).toDouble(&okF);
        if (!ok || a.benchDrag < 2 || a.benchDrag > 100000 || !okF || !(a.dragFactor > 0) ||
            a.dragFactor > 1e6)
            return "--bench-drag: N must be an integer >= 2, --drag-factor in (0, 1e6]";
        a.dragFull = p.isSet(QStringLiteral("drag-full"));
    }
    return "";
}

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
    p.addOptions({shot, autosave, tuneShot, tuneSeed, tuneBudget});
    addBenchOptions(p);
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
    if (const char* e = parseBenchArgs(p, a); *e) return fail(e);
    if (!p.positionalArguments().isEmpty()) a.scenario = p.positionalArguments().first();
    a.shot = p.value(shot);
    a.tuneShot = p.value(tuneShot);
    return std::nullopt;
}

// Autosaves every `seconds` (0 = off) and offers (on a real screen) to restore what a crashed studio left:
// also with autosave off, since sessions of earlier studios may be waiting.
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
            const std::string err = hppm::ui::savePng(w.grab().toImage(), file);
            const bool ok = err.empty();
            if (!ok) std::fprintf(stderr, "hppm-studio: %s\n", err.c_str());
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
    // A file named on the command line that cannot be opened: never a silent Case 1 in its place.
    const QString openError = a.scenario.isEmpty() ? QString() : w.openFile(a.scenario);
    if (!openError.isEmpty()) {
        std::fprintf(stderr, "hppm-studio: %s\n", qPrintable(openError));
        if (headless) return 2;
    }
    if (headless) w.resize(1400, 900);
    w.show();
    if (!openError.isEmpty()) hppm::ui::reportStartupOpenFailure(w, a.scenario, openError);
    // Headless runs edit nothing: they neither autosave nor touch what other studios left behind.
    if (!headless) startAutosave(w, a.autosaveS);
    if (a.benchReplan > 0) return benchReplan(w, panels.cspace, a.benchReplan);
    if (a.benchDrag > 0) return benchDrag(w, a.benchDrag, a.dragFactor, a.dragFull);
    if (a.benchRetune > 0) return hppm::ui::benchRetune(w, *panels.tuner, a.benchRetune);
    if (!a.tuneShot.isEmpty()) return screenshotAutotune(w, panels, a.tuneShot);
    if (!a.shot.isEmpty()) return screenshotAfterFirstPlan(w, a.shot);
    return QApplication::exec();
}
