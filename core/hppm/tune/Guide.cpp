#include "hppm/tune/Guide.h"

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>

#include "hppm/sampling/Sampling.h"

namespace hppm::tune {

Guide guidePath(const Scenario& s, const GuideOptions& o) {
    Guide g;
    if (!sampling::baselinesAvailable()) {
        g.reason = "this build has no OMPL (HPPM_WITH_OMPL=OFF or a sanitizer build): no guide path";
        return g;
    }
    const auto t0 = std::chrono::steady_clock::now();
    Scenario one = s;
    one.via.clear();
    one.segments.clear();
    sampling::BaselineOptions bo;
    bo.timeLimit = o.seconds;
    bo.seed = o.seed ? o.seed : 1;
    bo.simplify = true;  // the deterministic greedy shortcut (bo.seed != 0)
    bo.stop = o.stop;
    const sampling::BaselineResult r = sampling::planBaseline(one, o.planner, bo);
    g.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!r.solved) {
        g.reason = r.reason;
        return g;
    }
    g.found = true;
    g.vertices = r.vertices;
    return g;
}

namespace {

// The part of w - goal orthogonal to the straight line (unit e), and the lambda of its foot.
Vec deviation(const Vec& goal, const Vec& e, const Vec& w) {
    const Vec q = w - goal;
    return q - e * e.dot(q);
}

}  // namespace

std::optional<Vec> bestPlaneDirection(const Vec& start, const Vec& goal, const std::vector<Vec>& path) {
    const Vec delta = start - goal;
    const double len = delta.norm();
    if (len == 0 || path.size() < 2) return std::nullopt;
    const Vec e = delta / len;
    const auto v = start.size();
    Mat M = Mat::Zero(v, v);
    // Each motion contributes its arc length times the second moment of its deviation, integrated exactly
    // for the linear motion q(t) = q0 + t (q1 - q0): (q0 q0' + q1 q1') / 3 + (q0 q1' + q1 q0') / 6.
    for (size_t i = 0; i + 1 < path.size(); ++i) {
        const Vec q0 = deviation(goal, e, path[i]), q1 = deviation(goal, e, path[i + 1]);
        const double w = (path[i + 1] - path[i]).norm();
        M += w * ((q0 * q0.transpose() + q1 * q1.transpose()) / 3.0 +
                  (q0 * q1.transpose() + q1 * q0.transpose()) / 6.0);
    }
    if (!(M.trace() > 1e-12)) return std::nullopt;
    const Eigen::SelfAdjointEigenSolver<Mat> es(M);
    Vec d = es.eigenvectors().col(v - 1);
    d -= e * e.dot(d);
    if (d.norm() < 1e-9) return std::nullopt;
    d.normalize();
    // A canonical sign: the largest component positive, so that the same path gives the same d.
    Eigen::Index big = 0;
    d.cwiseAbs().maxCoeff(&big);
    if (d[big] < 0) d = -d;
    return d;
}

double distanceFromPlane(const Vec& start, const Vec& goal, const Vec& d, const Vec& w) {
    const Vec delta = start - goal;
    const double len = delta.norm();
    if (len == 0) return (w - goal).norm();
    const Vec q = deviation(goal, delta / len, w);
    return (q - d * d.dot(q)).norm();
}

int farthestFromPlane(const Vec& start, const Vec& goal, const Vec& d, const std::vector<Vec>& path) {
    int best = -1;
    double far = -1;
    for (size_t i = 1; i + 1 < path.size(); ++i) {
        const double r = distanceFromPlane(start, goal, d, path[i]);
        if (r > far) {
            far = r;
            best = static_cast<int>(i);
        }
    }
    return best;
}

std::pair<double, double> planeCoordinates(const Vec& start, const Vec& goal, const Vec& d, const Vec& w) {
    const Vec delta = start - goal;
    const double len2 = delta.squaredNorm();
    const double lam = len2 > 0 ? 1.0 - (w - goal).dot(delta) / len2 : 0.0;
    return {d.dot(w - goal - (1.0 - lam) * delta), lam};
}

}  // namespace hppm::tune
