#pragma once
// Helpers shared by the tests.

#include <QtTest>
#include <random>

#include "hppm/io/Builtins.h"
#include "hppm/io/ScenarioJson.h"

namespace hppm::test {

/// A built-in scenario by name; fails the calling test (QVERIFY semantics) through the returned empty value.
inline Scenario builtin(const char* name) {
    const auto r = io::loadScenario(QString::fromLatin1(name));
    if (!r.ok()) qFatal("cannot load built-in %s: %s", name, r.error.c_str());
    return *r.scenario;
}

/// A built-in scenario with its tuned settings thrown away: every repulsion 0.01, no aux rows, no segments.
inline Scenario scrambled(const char* name) {
    Scenario s = builtin(name);
    for (auto& o : s.obstacles) o.repulsion = 0.01;
    s.planner.aux.reset();
    s.segments.clear();
    return s;
}

/// A random unit direction of the homotopy plane family of s: Gaussian, orthogonal to start - goal.
template <class Rng>
Vec randomPlaneDirection(const Scenario& s, Rng& rng) {
    std::normal_distribution<double> g;
    const Vec e = (s.start - s.goal).normalized();
    Vec d(s.dof());
    for (int i = 0; i < s.dof(); ++i) d[i] = g(rng);
    return (d - e * e.dot(d)).normalized();
}

}  // namespace hppm::test
