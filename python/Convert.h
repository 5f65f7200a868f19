#pragma once
// Conversions between the Python module's values and the C++ core's: JSON values <-> Python objects (the
// scenario file format is the one dictionary layout), path rows <-> NumPy arrays, and the module's
// exceptions.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <QJsonValue>
#include <string>
#include <vector>

#include "hppm/model/Scenario.h"

namespace hppm::py {

namespace pyb = pybind11;

/// A JSON value as a Python object: objects -> dict, arrays -> list, numbers -> float (int when integral
/// and the JSON text had no fraction), null -> None.
pyb::object toPython(const QJsonValue& v);

/// A Python object as a JSON value: dict (str keys), list, tuple, NumPy arrays and scalars, str, bool, int,
/// float, None. Anything else raises TypeError naming where it sits ("obstacles[1].center: ...").
QJsonValue toJson(const pyb::handle& o, const std::string& where);

/// Rows (each dim v) as an N x v float64 array (N x 0 when there are none and v is unknown).
pyb::array_t<double> rowsToArray(const std::vector<Vec>& rows, int v);

/// An N x v array-like as rows; raises ValueError naming `what` when the shape is wrong.
std::vector<Vec> arrayToRows(const pyb::handle& a, int v, const char* what);

/// Raises hppm.ScenarioError(message) with .field set (None when empty).
[[noreturn]] void raiseScenarioError(const std::string& message, const std::string& field = {});

/// Registers hppm.ScenarioError (a ValueError) on the module.
void registerExceptions(pyb::module_& m);

}  // namespace hppm::py
