#pragma once
// What a C-space picture shows, as plain data computed off the GUI thread: the grid layers of a slice, the
// zero set g = 0, the tracked path, markers and auxiliary lines, all in slice coordinates.

#include <Eigen/Core>
#include <QString>
#include <cstdint>
#include <optional>
#include <vector>

#include "hppm/method/Planner.h"
#include "hppm/tools/CSpace.h"

namespace hppm {

/// Which slice of C-space to show.
struct CSpaceRequest {
    bool plane = true;             // true: the (s, lambda) plane of `segment`; false: the joint pair (i, j)
    int segment = 0;               // 0-based segment (start -> via... -> goal)
    int i = 0, j = 1;              // 0-based angles on the x and y axes (joint pair)
    std::optional<Vec> at;         // other angles of a joint pair (dim v); default: the segment's start
    std::optional<GridSpec> spec;  // window and resolution; default: [-pi, pi]^2 or the plane around the path
    int size = 256;                // nodes per side when `spec` is absent
    unsigned layers = kLayerAll;
};

/// A line a x + b y + c = 0 in slice coordinates, with its label ("l1 = 0").
struct SceneLine {
    double a = 0, b = 0, c = 0;
    QString label;
};

/// A cell of the collision mask sampled finer than the grid: the cell around node (ix, iy) (half a node
/// spacing each side), refine x refine samples, row-major from its lower left corner (1 = collision).
struct RefinedCell {
    int ix = 0, iy = 0;
    std::vector<std::uint8_t> sub;
};

struct CSpaceScene {
    CSpaceRequest request;
    CSpaceSlice slice;
    CSpaceGrid grid;
    int rowsDone = 0;                               // == grid.spec.ny unless cancelled
    std::vector<std::vector<Vec2>> zeroSet;         // polylines of g = 0 in free cells (plane only)
    std::vector<std::vector<Vec2>> zeroSetBlocked;  // g = 0 in cells with a corner in collision
    std::vector<Vec2> crossings;                    // where the tracked path crosses lambda = 1 (plane)
    std::vector<std::vector<Vec2>> path;            // tracked path pieces (split where a joint angle wraps)
    std::optional<Vec2> start, goal;
    std::vector<Vec2> via;
    std::vector<SceneLine> auxLines;  // l_k = 0 (joint slice of a 2-link arm)
    /// The joint limits' bounds in the slice, exact (a relative angle is affine in the slice coordinates):
    /// for each limited joint whose angle changes over the slice, its lines angle = lo and angle = hi, each
    /// oriented so that a x + b y + c > 0 on the side within the range ("L2 min -130°", "L2 max 0°").
    std::vector<SceneLine> limitLines;
    bool planeLines = false;  // lambda = 0 and lambda = 1 lines
    double bandMin = 0;       // plane: the planner's lambda_min; the band bandMin <= lambda < 0 (the
                              // curve is tracked through it) is drawn when < 0
    QString title, xLabel, yLabel;
    QString note;  // second title line: plan status, start-goal connectivity of the plane
    // The auto-tuner's view of a candidate plane (empty otherwise): the free cells its flood fill reached
    // from the start (row-major like grid.mask) and its target path through them, in slice coordinates.
    std::vector<std::uint8_t> channel;
    std::vector<std::vector<Vec2>> targetPath;
    /// The mask where one cell is too coarse to tell: the cells the path crosses and those at the boundary of
    /// the collision region, sampled maskRefine x maskRefine times (0 = not refined). A verified path that
    /// lies in the slice (the plane of its own segment, or the whole C-space of a 2-link arm) certifies the
    /// sub-cells it crosses free: the verifier checked that motion, so it is never drawn across collision.
    int maskRefine = 0;
    std::vector<RefinedCell> refined;
    /// Sub-cells sampled in collision that the verified path crosses (a free slit thinner than a sub-cell).
    int witnessedFree = 0;
    bool complete() const { return rowsDone == grid.spec.ny; }
};

/// Checks a request against a scenario; returns an error naming the option ("joints: ...") or "".
std::string checkRequest(const Scenario& s, const CSpaceRequest& r);

/// Sub-samples per cell side of the refined mask (CSpaceScene::maskRefine).
constexpr int kMaskRefine = 4;

/// Computes the scene (any thread; `threads` workers for the grid and the refined mask). `plan` may be null
/// (no path drawn). The request must pass checkRequest.
CSpaceScene computeScene(const Scenario& s, const PlanResult* plan, const CSpaceRequest& r, int threads,
                         const StopFn& stop = {});

/// The slice coordinates of configuration w at homotopy parameter lambda (lambda is used by plane slices).
Vec2 sliceCoordinates(const CSpaceScene& scene, const Vec& w, double lambda);

/// Joins marching-squares segments that share end points into polylines.
std::vector<std::vector<Vec2>> joinSegments(const std::vector<ZeroSegment>& segments);

/// Writes the grid as CSV: x,y,collision,log10W[,g] (one line per node, rows of y). Returns "" or an error.
std::string writeSceneCsv(const CSpaceScene& scene, const QString& path);

}  // namespace hppm
