#pragma once
// Helpers shared by the tests.

#include <QtTest>

#include "hppm/io/Builtins.h"
#include "hppm/io/ScenarioJson.h"

namespace hppm::test {

/// A built-in scenario by name; fails the calling test (QVERIFY semantics) through the returned empty value.
inline Scenario builtin(const char* name) {
    const auto r = io::loadScenario(QString::fromLatin1(name));
    if (!r.ok()) qFatal("cannot load built-in %s: %s", name, r.error.c_str());
    return *r.scenario;
}

}  // namespace hppm::test
