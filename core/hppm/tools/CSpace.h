#pragma once
// C-space grids: the exact collision mask, the singularity field log10|W| and the homotopy's g(s, lambda)
// sampled over a 2-D slice of configuration space (a joint pair, or the plane that holds the homotopy curve),
// plus the zero set g = 0 and a flood fill of the free cells. Fills caller-owned buffers row by row so that
// callers can split rows across threads and cancel between rows.

#include <array>
#include <cstdint>
#include <vector>

#include "hppm/geometry/Validity.h"
#include "hppm/method/Homotopy.h"
#include "hppm/method/Tracker.h"

namespace hppm {

/// A rectangular lattice of nodes: x_k = x0 + k (x1 - x0) / (nx - 1), k = 0..nx-1 (likewise y); both ends are
/// sampled. Units are those of the slice (radians for a joint pair; s in radians and lambda for the plane).
struct GridSpec {
    double x0 = -3.141592653589793, x1 = 3.141592653589793;
    double y0 = -3.141592653589793, y1 = 3.141592653589793;
    int nx = 256, ny = 256;
    double x(int k) const { return nx > 1 ? x0 + (x1 - x0) * k / (nx - 1) : x0; }
    double y(int k) const { return ny > 1 ? y0 + (y1 - y0) * k / (ny - 1) : y0; }
    double dx() const { return nx > 1 ? (x1 - x0) / (nx - 1) : 0.0; }
    double dy() const { return ny > 1 ? (y1 - y0) / (ny - 1) : 0.0; }
};

/// Largest accepted grid side (nodes), so absurd input fails fast instead of exhausting memory.
constexpr int kMaxGridSide = 4096;  // 16.7 M nodes, about 350 MB with every layer

/// A 2-D affine slice of C-space: w(x, y) = origin + x * ux + y * uy (all dim v, radians).
struct CSpaceSlice {
    Vec origin, ux, uy;
    /// Homotopy plane only (x = s, y = lambda): g = c x + W(w) - Q - (1 - y)(W(start) - Q).
    bool isPlane = false;
    double c = 0, Q = 0, Wstart = 0;

    Vec point(double x, double y) const { return origin + x * ux + y * uy; }
    /// Angles i and j (0-based) on the axes, every other angle held at `at` (dim v).
    static CSpaceSlice jointPair(const Vec& at, int i, int j);
    /// The (s, lambda) plane of a segment's homotopy: w = goal + (1 - lambda)(start - goal) + s d.
    static CSpaceSlice homotopyPlane(const Homotopy& h);
};

/// Which layers a grid computes (bit flags).
enum CSpaceLayer : unsigned {
    kLayerMask = 1u,   // exact collision mask
    kLayerField = 2u,  // log10 |W|
    kLayerG = 4u,      // g(s, lambda) and the pole keys the zero set needs (plane slices only)
    kLayerAll = 7u,
};

/// Caller-owned grid buffers, row-major: index = iy * nx + ix (row iy is y = spec.y(iy)).
struct CSpaceGrid {
    GridSpec spec;
    unsigned layers = 0;
    std::vector<std::uint8_t> mask;    // 1 = invalid (the validity seam's rule: Validity::isValid)
    std::vector<float> logField;       // log10 |W| (-inf where W = 0)
    std::vector<double> g;             // g(s, lambda); plane slices only
    std::vector<std::uint64_t> poles;  // hash of the signs of every (singular point, obstacle) implicit value
    /// Sizes the buffers of `layers` for `spec` (contents unspecified until filled).
    void allocate(const GridSpec& s, unsigned l);
    std::size_t index(int ix, int iy) const {
        return static_cast<std::size_t>(iy) * static_cast<std::size_t>(spec.nx) +
               static_cast<std::size_t>(ix);
    }
};

/// Evaluates the layers at configurations. Immutable after construction and safe to share between threads
/// (all scratch lives in the calls).
class CSpaceSampler {
public:
    /// The mask is `validity`'s rule; the field uses its obstacles, margin and joint limits (with
    /// `limitRepulsion`, as Homotopy). `pointsPerLink` may be shorter than the arm (missing counts are 1).
    CSpaceSampler(const Validity& validity, const std::vector<int>& pointsPerLink,
                  double limitRepulsion = 0.0);
    static CSpaceSampler forScenario(const Scenario& s);

    const Arm& arm() const { return m_validity.arm(); }
    /// The mask's rule: exactly !validity().isValid(w) (what validation and the verifier decide).
    bool collides(const Vec& w) const;
    const Validity& validity() const { return m_validity; }
    /// The singularity field W(w) (eq. 23); equals Homotopy::field for the same points and margin.
    double field(const Vec& w) const;

    /// Fills rows [rowBegin, rowEnd) of `out` (already allocated for `spec` and `layers`). Checks `stop`
    /// before every row; returns the number of rows completed.
    int fillRows(const CSpaceSlice& slice, CSpaceGrid& out, int rowBegin, int rowEnd,
                 const StopFn& stop = {}) const;

private:
    struct Scratch;
    double fieldAndPoles(Scratch& sc, std::uint64_t* poles) const;

    Validity m_validity;                     // the mask (the seam)
    FieldModel m_field;                      // the field kernel (the tracker's and the tuner's)
    std::vector<std::uint64_t> m_poleKeys;   // one random key per (singular point, obstacle) pair, pair order
    std::vector<char> m_poleLive;            // per pair block: its obstacle has P != 0 (a real pole)
    std::vector<std::uint64_t> m_limitKeys;  // two per limited joint (below lo, above hi), when P != 0
};

/// Fills the whole grid with `threads` worker threads (std::thread, rows handed out dynamically; 1 = this
/// thread). Allocates `out` for `spec` and `layers`. Returns the rows completed (spec.ny unless stopped).
/// `progress` (may be empty) is called from the calling thread with rows done so far.
int computeGrid(const CSpaceSampler& sampler, const CSpaceSlice& slice, const GridSpec& spec, unsigned layers,
                CSpaceGrid& out, int threads = 2, const StopFn& stop = {},
                const std::function<void(int rowsDone)>& progress = {});

/// A piece of the zero set: from (x, y) to (x, y) in slice coordinates.
using ZeroSegment = std::array<Vec2, 2>;

/// The zero set g = 0 of a plane grid by marching squares over every cell (every branch, not only the
/// tracked one). Sign changes across a pole of W (an implicit value of some singular point changed sign
/// between the nodes) are not zeros and are skipped. Empty if the grid has no g layer.
std::vector<ZeroSegment> zeroSet(const CSpaceGrid& grid);

/// Flood fill (4-connected) of the free nodes of a mask grid from the free corners of the grid cell holding
/// `from` to those of the cell holding `to` (slice coordinates). False if either point is outside the grid
/// or every corner of its cell is in collision.
bool gridConnects(const CSpaceGrid& grid, const Vec2& from, const Vec2& to);

/// Screens a homotopy plane: rasterises the exact collision mask of `h`'s plane over `spec` and flood-fills
/// from the start (s = 0, lambda = 0) to the goal (s = 0, lambda = 1). The spec's lambda range must contain
/// [0, 1]. The whole-grid screen of one plane (the tests check the printed planes of Cases 1 and 2 with it);
/// the auto-tuner screens its candidate planes with its own lazy raster instead (hppm/tune).
bool planeConnects(const CSpaceSampler& sampler, const Homotopy& h, const GridSpec& spec, int threads = 1,
                   const StopFn& stop = {});

/// A default (s, lambda) window for a plane: lambda in [-0.25, 1.25], s in [-pi, pi] widened to hold the
/// given tracked points (dim v + 1 or dim v with `lambdas`), with 10 % padding.
GridSpec defaultPlaneSpec(const HomotopyPlane& plane, const std::vector<Vec>& rows,
                          const std::vector<double>& lambdas, int nx, int ny);

}  // namespace hppm
