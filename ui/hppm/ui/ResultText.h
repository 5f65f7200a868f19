#pragma once
// The Result box's text (rich text): what the newest plan says, in plain words when it failed, with the
// figures of a verified one.

#include <QString>
#include <optional>

#include "hppm/model/Scenario.h"

namespace hppm::ui {

class PlanHistory;

struct ResultContext {
    /// Request -> drawn, for a re-plan; not for the first plan after opening (that one also pays for the
    /// window's first paint).
    std::optional<double> latencyMs;
    /// The newest result is a drag's preview that was stopped early ("step_cap", "time_cap"): not a failure.
    QString previewStop;
};

/// The summary of the newest result of `h`, planned from `ran` (the scenario with the settings that ran).
QString resultSummaryHtml(const Scenario& ran, const PlanHistory& h, const ResultContext& c);

}  // namespace hppm::ui
