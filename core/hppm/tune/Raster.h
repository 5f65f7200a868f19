#pragma once
// The first stage of the auto-tuner: the (s, lambda) raster of a candidate plane through start and goal, its
// lazy two-ended screening, and flood fills over it. A cell is a pose of the plane; whether it is free is
// decided in one place, the raster's cell probe (Raster.cpp), by the one collision rule.

#include <vector>

#include "hppm/model/Scenario.h"
#include "hppm/tools/CSpace.h"
#include "hppm/tune/TuneOptions.h"

namespace hppm::tune {

/// The (s, lambda) raster of a candidate plane: blocked[k * gridS + i] is true when the configuration at
/// (s_i, lambda_k) is invalid under the validity seam (outside a joint limit, or within the safety margin of
/// an obstacle: exact geometry); owner = that obstacle (-1 for a joint limit).
struct PlaneRaster {
    int ns = 0, nl = 0;
    double s0 = 0, ds = 0, l0 = 0, dl = 0;
    std::vector<char> blocked;
    std::vector<int> owner;
    /// Lazy screening evaluates only the cells its flood fills reach: known[c] = 0 for the others (whose
    /// blocked value is then 0, unknown). Empty = every cell known.
    std::vector<char> known;
    int startCell = -1, goalCell = -1;
    double s(int i) const { return s0 + ds * i; }
    double lambda(int k) const { return l0 + dl * k; }
};
/// The plane of a raster as a C-space slice, w = start + s d + lambda (goal - start), and its cells as the
/// nodes of a C-space grid: the tuner's raster and CSpace's mask of the same plane are one raster (same
/// poses, same collision rule).
CSpaceSlice planeSlice(const Vec& start, const Vec& goal, const Vec& d);
GridSpec planeSpec(const PlaneRaster& r);

/// The whole raster (every cell), its mask computed by CSpace's computeGrid on planeSlice / planeSpec.
PlaneRaster rasterizePlane(const Scenario& s, const Vec& start, const Vec& goal, const Vec& d,
                           const TuneOptions& o, const StopFn& stop);

/// Free cells connected to the start cell (4-neighbour flood fill); empty when the start cell is blocked.
std::vector<char> floodFill(const PlaneRaster& r);

/// A shortest 4-neighbour path of free cells from the start cell to the goal cell (cell indices, start
/// first); empty when the flood fill does not connect them.
std::vector<int> cellPath(const PlaneRaster& r);

/// Screens a plane lazily: flood fills from the start cell and from the goal cell at once, through free cells
/// with lambda >= 0 that do not cross the line s = 0 above the goal, computing a cell's collision state only
/// when a fill reaches it. Returns whether the fills meet; `r` holds the cells evaluated (r.known).
bool screenPlane(const Scenario& s, const Vec& start, const Vec& goal, const Vec& d, const TuneOptions& o,
                 PlaneRaster& r, const StopFn& stop);

}  // namespace hppm::tune
