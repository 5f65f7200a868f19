#pragma once
// Hyperspherical path tracking of the homotopy curve (paper section 2.1-2.2, eqs. 27-28).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hppm/method/Homotopy.h"

namespace hppm {

/// How a run ended. Every run ends with exactly one of these.
enum class Status {
    ReachedGoal,        // the curve reached the goal and the exact verifier accepted the path
    OtherRoot,          // crossed lambda = 1 only at other roots of f (crossing limit or --first-crossing)
    ReturnedBelowZero,  // the branch left the band lambda >= lambdaMin, closed back at the start, or stayed
                        // below lambda = 0 longer than the excursion budget
    Diverged,           // the curve ran off to infinity (or produced a non-finite value)
    CorrectorFailed,    // no step could be taken even at the smallest radius
    MaxSteps,           // the step limit was reached
    Cancelled,          // the stop predicate asked to stop
    Unsafe,             // the curve reached the goal but the exact verifier found a collision or a gap
    InvalidInput,       // the scenario did not validate (planner never started)
};
const char* statusName(Status s);

/// Called between steps; returning true cancels the run.
using StopFn = std::function<bool()>;

struct TrackProgress {
    int segment = 0;
    int steps = 0;
    double lambda = 0;
    int crossings = 0;
};
using ProgressFn = std::function<void(const TrackProgress&)>;

struct Crossing {
    int step = 0;             // index of the point after the crossing
    Vec root;                 // root of f found near the crossing (dim v)
    double goalDistance = 0;  // inf-norm distance of root to the goal
    bool isGoal = false;
    bool converged = false;  // the root solve converged
};

struct TrackStats {
    int steps = 0;            // accepted spheres
    int rejected = 0;         // steps retried with a smaller radius (corrector failure or reversal)
    int guardRejections = 0;  // steps rejected by the step guard
    std::int64_t correctorIterations = 0;
    std::int64_t hEvaluations = 0;
    std::int64_t jacobianEvaluations = 0;
    double minRadiusUsed = 0;
    double maxRadiusUsed = 0;
};

struct TrackResult {
    Status status = Status::CorrectorFailed;
    std::string reason;
    std::vector<Vec> points;  // (w, lambda), dim v + 1; points[0] = (start, 0); last = (goal, 1) on success
    std::vector<Crossing> crossings;
    TrackStats stats;
    double lambdaMinReached = 0;  // the lowest lambda of any point (<= 0: the start is at 0)
    int belowZeroSteps = 0;       // points with lambda < 0 (all excursions)
};

namespace detail {
struct TrackBuffers;
}

/// Everything a run of the tracker works in besides its model (the Homotopy, const and shareable) and its
/// output: the homotopy's evaluation scratch, the corrector's vectors and matrices, the step guard's pair
/// values and the loop's state. One per thread. Sized by prepare() for a homotopy and a tracker (allocates
/// only when they need other sizes than it holds); bytes() + the plane system's few numbers on the stack are
/// the tracker's working memory.
class TrackWorkspace {
public:
    TrackWorkspace();
    TrackWorkspace(const Homotopy& h, const PlannerSettings& o);
    ~TrackWorkspace();
    TrackWorkspace(TrackWorkspace&&) noexcept;
    TrackWorkspace& operator=(TrackWorkspace&&) noexcept;
    void prepare(const Homotopy& h, const PlannerSettings& o);
    /// Bytes held (the buffers' heap and the workspace object itself).
    std::size_t bytes() const;
    /// The buffers (the tracker's own use).
    detail::TrackBuffers& buffers() { return *m; }

private:
    std::unique_ptr<detail::TrackBuffers> m;
};

/// Tracks the curve H(x) = 0 from (start, 0). Euler predictor for the first two spheres, then the vector
/// predictor; Broyden or Newton corrector on [H; S] (eq. 28). Never reverses orientation. Does not stop at
/// the first lambda = 1 crossing unless options.firstCrossing: each crossing's root is solved exactly and
/// compared with the goal. `options` is the run's settings (a scenario's
/// planner settings with a run's overrides applied: applied() in Planner.h).
TrackResult track(const Homotopy& h, const PlannerSettings& options, const StopFn& stop = {},
                  const ProgressFn& progress = {}, int segment = 0);

/// track() with the points written row-major into `flat` (stride v + 1) instead of result.points: the loop
/// allocates nothing per step beyond the amortised growth of `flat` (reuse one buffer across runs for none).
TrackResult trackFlat(const Homotopy& h, const PlannerSettings& options, std::vector<double>& flat,
                      const StopFn& stop = {}, const ProgressFn& progress = {}, int segment = 0);

/// The run of track() on a workspace: the points row-major into `flat` (stride v + 1), the result into
/// `out`. Both are reused (cleared, their capacity kept), so a run on a workspace, buffer and result that
/// served a run like it (no more points, no more crossings) allocates nothing at all.
void trackInto(const Homotopy& h, TrackWorkspace& ws, const PlannerSettings& options,
               std::vector<double>& flat, TrackResult& out, const StopFn& stop = {},
               const ProgressFn& progress = {}, int segment = 0);

/// Newton's method on f(w) = 0 from w0 (dim v). Returns true when converged; w holds the result.
bool solveRoot(const Homotopy& h, Vec& w, int maxIterations = 50, double tolerance = 1e-12);
/// solveRoot on a workspace (allocates nothing).
bool solveRoot(const Homotopy& h, HomotopyWorkspace& ws, Vec& w, int maxIterations = 50,
               double tolerance = 1e-12);

}  // namespace hppm
