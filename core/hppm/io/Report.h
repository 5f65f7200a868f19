#pragma once
// The plan report (JSON): status, reason, steps, crossings, time, goal error, clearance, joint steps, bytes.

#include <QJsonObject>

#include "hppm/method/Planner.h"

namespace hppm::io {

QJsonObject planReport(const Scenario& s, const PlanResult& r);
QJsonObject verifyReport(const Scenario& s, const VerifyResult& v);

}  // namespace hppm::io
