#include "hppm/ui/ResultText.h"

#include <QCoreApplication>
#include <cmath>

#include "hppm/geometry/TipGoal.h"
#include "hppm/geometry/Validity.h"
#include "hppm/ui/PlanExplain.h"
#include "hppm/ui/PlanHistory.h"

namespace hppm::ui {

namespace {
QString tr(const char* text) {
    return QCoreApplication::translate("ResultText", text);
}

// Which pose the IK chose for each tip target, one line each ("" without tip targets).
QString tipChoices(const Scenario& s) {
    QString t;
    for (size_t k = 0; k <= s.via.size(); ++k) {
        if (const std::string tip = describeTipChoice(s, k); !tip.empty())
            t += QStringLiteral("<br>") +
                 tr("Tip target: %1").arg(QString::fromStdString(tip).toHtmlEscaped());
    }
    return t;
}

QString failureSummary(const Scenario& s, const PlanHistory& h) {
    const PlanResult& r = h.latest();
    const PlanExplanation e = explainPlan(s, r);
    QString t = QStringLiteral("<b style='color:#b00000'>%1</b><br>").arg(tr("The plan failed"));
    t += e.what.toHtmlEscaped() + QStringLiteral("<br>");
    if (!e.next.isEmpty()) t += QStringLiteral("<b>%1</b> %2<br>").arg(tr("Next:"), e.next.toHtmlEscaped());
    t += h.lastVerified()
             ? tr("<i>Shown faded: the last verified path (it plays and exports); dashed: the failed "
                  "attempt.</i><br>")
             : tr("<i>Dashed: the failed attempt (no verified path yet to play or export).</i><br>");
    t +=
        QStringLiteral("<span style='color:#707070'>%1: %2<br>")
            .arg(QString::fromLatin1(statusName(r.status)), QString::fromStdString(r.reason).toHtmlEscaped());
    t += tr("Spheres: %1 (rejected %2, guard %3) &nbsp; rows: %4 &nbsp; plan time: %5 ms</span>")
             .arg(r.totals.steps)
             .arg(r.totals.rejected)
             .arg(r.totals.guardRejections)
             .arg(r.path.size())
             .arg(r.seconds * 1e3, 0, 'f', 2);
    return t + tipChoices(s);
}
// A drag's preview that stopped early: nothing failed yet, the release plans in full.
QString previewSummary(const PlanHistory& h, const QString& stop) {
    QString t = QStringLiteral("<b style='color:#8a5a00'>%1</b><br>").arg(tr("Preview while you drag"));
    t += tr("The preview stopped early (%1): the curve looked lost at this value. Release the slider to plan "
            "it in full and verify it.")
             .arg(stop.toHtmlEscaped()) +
         QStringLiteral("<br>");
    t += h.lastVerified() ? tr("<i>Shown faded: the last verified path; dashed: the preview.</i>")
                          : tr("<i>Dashed: the preview.</i>");
    return t;
}
}  // namespace

QString resultSummaryHtml(const Scenario& s, const PlanHistory& h, const ResultContext& c) {
    if (!h.hasResult()) return tr("No result yet.");
    if (!h.latest().ok() && !c.previewStop.isEmpty()) return previewSummary(h, c.previewStop);
    if (!h.latest().ok()) return failureSummary(s, h);
    const std::optional<double>& latencyMs = c.latencyMs;
    const PlanResult& r = h.latest();
    QString t;
    const bool ok = r.ok();
    t += QStringLiteral("<b style='color:%1'>%2</b><br>")
             .arg(ok ? QStringLiteral("#107010") : QStringLiteral("#b00000"),
                  QString::fromLatin1(statusName(r.status)).toHtmlEscaped());
    t += QString::fromStdString(r.reason).toHtmlEscaped() + QStringLiteral("<br>");
    t += tr("Spheres: %1 (rejected %2, guard %3)<br>")
             .arg(r.totals.steps)
             .arg(r.totals.rejected)
             .arg(r.totals.guardRejections);
    t += tr("λ = 1 crossings: %1 &nbsp; rows: %2<br>").arg(r.crossings).arg(r.path.size());
    // The first plan after opening also pays for the window's first layout and paint: not a re-plan figure.
    t += latencyMs ? tr("Plan time: %1 ms &nbsp; request → drawn: %2 ms<br>")
                         .arg(r.seconds * 1e3, 0, 'f', 2)
                         .arg(*latencyMs, 0, 'f', 1)
                   : tr("Plan time: %1 ms<br>").arg(r.seconds * 1e3, 0, 'f', 2);
    if (std::isfinite(r.verify.minClearance.clearance) && r.verify.minClearance.link >= 0) {
        t += tr("Min exact clearance: %1 at %2<br>")
                 .arg(r.verify.minClearance.clearance, 0, 'g', 4)
                 .arg(QString::fromStdString(Validity::forScenario(s).describe(r.verify.minClearance))
                          .toHtmlEscaped());
    }
    // Before the verifier ran (row -1) there is no step to report.
    t += r.verify.maxJointStepRow < 0 ? tr("Max joint step: —")
                                      : tr("Max joint step: %1 rad (row %2)")
                                            .arg(r.verify.maxJointStep, 0, 'g', 4)
                                            .arg(r.verify.maxJointStepRow);
    return t + tipChoices(s);
}

}  // namespace hppm::ui
