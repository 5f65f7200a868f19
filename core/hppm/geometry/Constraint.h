#pragma once
// What binds at a pose: the constraint a clearance or a violation names. Shared by the validity seam
// (hppm/geometry/Validity.h), its parts and the exact verifier.

#include <string>

#include "hppm/model/Arm.h"

namespace hppm {

/// The kinds of constraint a pose is checked against.
enum class Constraint {
    None,      // nothing binds (no constraint at all, or the pose is not evaluated)
    Obstacle,  // link `link` against obstacle `obstacle`
    JointMin,  // joint `link` (the link's angle relative to its parent) at its lower limit
    JointMax,  // joint `link` at its upper limit
    Links,     // links `link` and `otherLink` (self-collision)
};

/// The smallest certified clearance at a place and what attains it. For obstacles and links it is distance -
/// margin in scenario units; for a joint it is the angular slack to its bound times the link's length (how
/// far the link's tip travels before the joint reaches the bound), so that every kind compares as a
/// distance. A place is valid iff clearance > 0.
struct ClearanceAt {
    double clearance = 0;   // certified lower bound, scenario units
    double errorBound = 0;  // upper - lower bound of the distance at this place (0 for joints)
    int row = -1;           // path row (for motions: the row the motion starts from)
    double tau = 0;         // position within the motion row -> row + 1, in [0, 1]
    int link = -1;          // the link (Obstacle, Links) or the joint's link (JointMin, JointMax)
    int obstacle = -1;      // Obstacle: the obstacle
    int otherLink = -1;     // Links: the second link (> link)
    Constraint kind = Constraint::None;
};

/// A violated constraint (kind None when the pose is valid), as in ClearanceAt.
struct Violation {
    Constraint kind = Constraint::None;
    int link = -1;
    int obstacle = -1;
    int otherLink = -1;
    bool valid() const { return kind == Constraint::None; }
};

}  // namespace hppm
