#include "hppm/ui/tune/RetuneBench.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "hppm/geometry/Validity.h"
#include "hppm/ui/MainWindow.h"
#include "hppm/ui/PlanController.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/tune/Retuner.h"
#include "hppm/ui/tune/StudioTuner.h"

namespace hppm::ui {

namespace {

// An obstacle's size: the diameter of a circle, the larger full axis of a superellipse.
double sizeOf(const Obstacle& o) {
    return o.shape == Shape::Circle ? 2 * o.radius : 2 * std::max(o.semiAxes.x(), o.semiAxes.y());
}

// Edit i of the bench: obstacle i mod m moved by 5 % of its size, in direction i times the golden angle.
Scenario moved(const Scenario& s, int i) {
    Scenario e = s;
    const auto m = static_cast<int>(e.obstacles.size());
    Obstacle& o = e.obstacles[static_cast<size_t>(i % m)];
    const double a = 2.399963229728653 * i;
    o.center += 0.05 * sizeOf(o) * Vec2(std::cos(a), std::sin(a));
    return e;
}

void line(const char* what, std::vector<double> v) {
    if (v.empty()) {
        std::printf("%-44s (no sample)\n", what);
        return;
    }
    std::sort(v.begin(), v.end());
    const double med = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
    std::printf("%-44s median %8.2f ms  max %8.2f ms  min %8.2f ms  (n = %zu)\n", what, med, v.back(),
                v.front(), v.size());
}

// The bench's state: one edit at a time, then the original scene back before the next.
struct Bench {
    Bench(MainWindow& win, Retuner& r, int count)
        : w(win), rt(r), n(count), original(win.document()->scenario()) {}
    MainWindow& w;
    Retuner& rt;
    int n;
    Scenario original;
    QElapsedTimer clock;
    int edit = 0, held = 0, broke = 0, applied = 0, notApplied = 0, invalid = 0;
    enum class Phase { First, Edited, Retuning, RetunedPlan, Restoring } phase = Phase::First;
    std::vector<double> heldMs, retunedMs, tunerMs;
    std::vector<std::string> why;  // the reasons of re-tunes that were not applied
    tune::TuneStages stages;       // where the re-tunes' time went, summed

    void next() {
        if (edit >= n) {
            QApplication::exit(0);
            return;
        }
        const Scenario e = moved(original, edit++);
        phase = Phase::Edited;
        clock.start();
        // An obstacle moved onto the start, a via or the goal leaves no path to re-tune: not a sample.
        if (validateScenario(e) || !w.document()->edit(e, QStringLiteral("Move obstacle"))) {
            ++invalid;
            QTimer::singleShot(0, &w, [this] { next(); });
        }
    }
    void restore() {
        phase = Phase::Restoring;
        w.document()->edit(original, QStringLiteral("Restore"));
    }
    void onShown() {
        PlanController* pc = w.planController();
        if (w.shownRequest() != pc->latestRequest()) return;
        const bool ok = w.lastResult().ok();
        switch (phase) {
            case Phase::First:
            case Phase::Restoring:
                if (ok) QTimer::singleShot(0, &w, [this] { next(); });
                return;
            case Phase::Edited:
                if (ok) {
                    ++held;
                    heldMs.push_back(static_cast<double>(clock.nsecsElapsed()) * 1e-6);
                    QTimer::singleShot(0, &w, [this] { restore(); });
                } else {
                    ++broke;
                    phase = Phase::Retuning;  // the Retuner starts on this same signal
                    if (!rt.busy()) QTimer::singleShot(0, &w, [this] { restore(); });
                }
                return;
            case Phase::RetunedPlan:
                if (ok) retunedMs.push_back(static_cast<double>(clock.nsecsElapsed()) * 1e-6);
                QTimer::singleShot(0, &w, [this] { restore(); });
                return;
            case Phase::Retuning:
                return;
        }
    }
    void onRetuned(bool ok, const QString& reason, double ms) {
        if (phase != Phase::Retuning) return;
        tunerMs.push_back(ms);
        stages += rt.lastResult().stages;
        if (ok) {
            ++applied;
            phase = Phase::RetunedPlan;  // the applied settings are planned and drawn next
        } else {
            ++notApplied;
            why.push_back(reason.toStdString());
            QTimer::singleShot(0, &w, [this] { restore(); });
        }
    }
};

}  // namespace

int benchRetune(MainWindow& w, StudioTuner& tuner, int n) {
    Retuner* rt = tuner.retuner();
    if (w.document()->scenario().obstacles.empty() || !rt) {
        std::fprintf(stderr, "hppm-studio: --bench-retune needs a scenario with obstacles\n");
        return 2;
    }
    rt->setEnabled(true);
    Bench b(w, *rt, n);
    auto c1 = QObject::connect(&w, &MainWindow::planShown, &w, [&b] { b.onShown(); });
    auto c2 = QObject::connect(rt, &Retuner::finished, &w,
                               [&b](bool ok, const QString& why, double ms) { b.onRetuned(ok, why, ms); });
    QTimer::singleShot(600000, &w, [] {
        std::fprintf(stderr, "hppm-studio: --bench-retune did not finish within 600 s\n");
        QApplication::exit(1);
    });
    const int rc = QApplication::exec();
    QObject::disconnect(c1);
    QObject::disconnect(c2);
    std::printf(
        "re-tune after an obstacle moved by 5 %% of its size on '%s': %d edits (%d skipped: onto the start, "
        "a via or the goal)\n",
        b.original.name.c_str(), b.edit, b.invalid);
    std::printf("edits the plan survived: %d; edits that broke it: %d, re-tuned and applied: %d, not: %d\n",
                b.held, b.broke, b.applied, b.notApplied);
    line("edit -> plan drawn (the plan survived)", b.heldMs);
    line("edit -> re-tuned verified path drawn", b.retunedMs);
    line("  re-tune (worker, start -> result)", b.tunerMs);
    for (const std::string& reason : b.why) std::printf("  not applied: %s\n", reason.c_str());
    std::printf("where the re-tunes' time went (wall seconds, summed over them):\n%s",
                b.stages.table().c_str());
    return rc;
}

}  // namespace hppm::ui
