#include "hppm/model/Shape.h"

// A table of shape operations (hppm/model/Shape.h): a switch that misses a shape is an error, default or not.
#pragma GCC diagnostic error "-Wswitch-enum"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "hppm/model/SinCos.h"

namespace hppm {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();
// The smallest size an editor drag leaves (scenario units).
constexpr double kMinSize = 1e-3;

Vec2 turned(const Vec2& v, double c, double s) {
    return Vec2(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}

Vec2 centroid(const std::vector<Vec2>& v) {
    Vec2 c = Vec2::Zero();
    for (const Vec2& p : v) c += p;
    return v.empty() ? c : Vec2(c / static_cast<double>(v.size()));
}

double cross(const Vec2& a, const Vec2& b) {
    return a.x() * b.y() - a.y() * b.x();
}

// The superellipse's support value along the unit direction (nx, ny) of its own axes: the q-norm of
// (a nx, b ny), 1/e + 1/q = 1.
double superSupport(const Vec2& h, int e, double nx, double ny) {
    const double q = e / (e - 1.0);
    const double mx = std::abs(h.x() * nx), my = std::abs(h.y() * ny);
    const double m = std::max(mx, my);
    if (m == 0) return 0;
    return m * std::pow(std::pow(mx / m, q) + std::pow(my / m, q), 1.0 / q);
}

// A point of the superellipse boundary (own axes) at parameter t and its unit outward normal.
void superPoint(const Vec2& h, int e, double t, Vec2& p, Vec2& n) {
    const double c = std::cos(t), s = std::sin(t), k = 2.0 / e;
    p = Vec2(h.x() * std::copysign(std::pow(std::abs(c), k), c),
             h.y() * std::copysign(std::pow(std::abs(s), k), s));
    // grad of |x/a|^e + |y/b|^e, up to a factor.
    const Vec2 g(std::copysign(std::pow(std::abs(p.x()) / h.x(), e - 1), p.x()) / h.x(),
                 std::copysign(std::pow(std::abs(p.y()) / h.y(), e - 1), p.y()) / h.y());
    const double len = g.norm();
    n = len > 0 ? Vec2(g / len) : Vec2(c, s);
}

// An arc of radius r about c from angle a0 to a1 (counter-clockwise), `steps` pieces, both ends included.
void arc(std::vector<Vec2>& out, const Vec2& c, double r, double a0, double a1, int steps) {
    for (int i = 0; i <= steps; ++i) {
        const double a = a0 + (a1 - a0) * i / steps;
        out.push_back(c + r * Vec2(std::cos(a), std::sin(a)));
    }
}

// Smallest width of a convex polygon: over its edges, the farthest vertex from the edge's line.
double polygonWidth(const std::vector<Vec2>& v) {
    const size_t n = v.size();
    double best = kInf;
    for (size_t i = 0; i < n; ++i) {
        const Vec2 e = v[(i + 1) % n] - v[i];
        const double len = e.norm();
        if (!(len > 0)) continue;
        double far = 0;
        for (const Vec2& p : v) far = std::max(far, std::abs(cross(e, p - v[i])) / len);
        best = std::min(best, far);
    }
    return std::isfinite(best) ? best : 0.0;
}

// The polygon problem of vertices v, if any: field names the key ("obstacles[3].vertices").
std::optional<ScenarioIssue> polygonIssue(const std::vector<Vec2>& v, const std::string& field) {
    const size_t n = v.size();
    auto at = [&](size_t k) { return field + "[" + std::to_string(k) + "]"; };
    if (n < 3) return ScenarioIssue{field, "a polygon needs at least 3 vertices, has " + std::to_string(n)};
    if (static_cast<int>(n) > Limits::kMaxPolygonVertices) {
        return ScenarioIssue{field, "too many vertices (" + std::to_string(n) + "; the cap is " +
                                        std::to_string(Limits::kMaxPolygonVertices) + ")"};
    }
    for (size_t k = 0; k < n; ++k) {
        if (!std::isfinite(v[k].x()) || !std::isfinite(v[k].y()) ||
            v[k].cwiseAbs().maxCoeff() > Limits::kMaxCoordinate) {
            return ScenarioIssue{at(k), "must be two finite coordinates within 1e6"};
        }
    }
    for (size_t k = 0; k < n; ++k) {
        if (v[k] == v[(k + 1) % n]) {
            return ScenarioIssue{at((k + 1) % n), "coincides with vertices[" + std::to_string(k) + "]"};
        }
    }
    // Convex and simple: every turn has the same sign (none straight) and the turns add up to one full turn
    // (a star pentagon turns the same way at every vertex but twice around).
    double total = 0;
    int sign = 0;
    const double scale = [&] {
        double s = 0;
        for (const Vec2& p : v) s = std::max(s, (p - v[0]).cwiseAbs().maxCoeff());
        return s;
    }();
    for (size_t k = 0; k < n; ++k) {
        const Vec2 e0 = v[k] - v[(k + n - 1) % n], e1 = v[(k + 1) % n] - v[k];
        const double c = cross(e0, e1);
        if (std::abs(c) <= 1e-12 * scale * scale) {
            return ScenarioIssue{at(k),
                                 "lies on the line through its neighbours (drop it: the polygon must be "
                                 "strictly convex)"};
        }
        const int s = c > 0 ? 1 : -1;
        if (sign == 0) sign = s;
        if (s != sign) {
            return ScenarioIssue{at(k), "the polygon is not convex: it turns the other way at this vertex"};
        }
        total += std::atan2(c, e0.dot(e1));
    }
    if (std::abs(std::abs(total) - 2 * kPi) > 1e-6) {
        return ScenarioIssue{field,
                             "the polygon is self-intersecting (its edges wind " +
                                 std::to_string(static_cast<int>(std::lround(std::abs(total) / (2 * kPi)))) +
                                 " times around)"};
    }
    return std::nullopt;
}

bool finitePoint(const Vec2& p) {
    return std::isfinite(p.x()) && std::isfinite(p.y()) && p.cwiseAbs().maxCoeff() <= Limits::kMaxCoordinate;
}

double wrapAngle(double a) {
    return std::remainder(a, 2 * kPi);
}

}  // namespace

const char* shapeName(Shape s) {
    switch (s) {
        case Shape::Circle:
            return "circle";
        case Shape::Superellipse:
            return "superellipse";
        case Shape::Wall:
            return "wall";
        case Shape::Polygon:
            return "polygon";
    }
    return "?";
}

std::optional<Shape> shapeFromName(std::string_view name) {
    for (const Shape s : kShapes) {
        if (name == shapeName(s)) return s;
    }
    return std::nullopt;
}

Box2 extents(const Obstacle& o, double margin) {
    const Vec2 m = Vec2::Constant(margin);
    switch (o.shape) {
        case Shape::Circle: {
            const Vec2 h = Vec2::Constant(o.radius) + m;
            return {o.center - h, o.center + h};
        }
        case Shape::Superellipse: {
            if (o.angle == 0) return {o.center - o.semiAxes - m, o.center + o.semiAxes + m};
            double s, c;
            sinCos(o.angle, s, c);
            // The support values along the world's axes, seen in the shape's own axes.
            const Vec2 h(superSupport(o.semiAxes, o.exponent, c, -s),
                         superSupport(o.semiAxes, o.exponent, s, c));
            return {o.center - h - m, o.center + h + m};
        }
        case Shape::Wall:
        case Shape::Polygon: {
            Box2 b{Vec2::Constant(kInf), Vec2::Constant(-kInf)};
            for (const Vec2& p : o.vertices) {
                b.lo = b.lo.cwiseMin(p);
                b.hi = b.hi.cwiseMax(p);
            }
            if (o.vertices.empty()) b = {Vec2::Zero(), Vec2::Zero()};
            const Vec2 r = Vec2::Constant(o.shape == Shape::Wall ? 0.5 * o.thickness + margin : margin);
            return {b.lo - r, b.hi + r};
        }
    }
    return {o.center, o.center};
}

Vec2 anchor(const Obstacle& o) {
    switch (o.shape) {
        case Shape::Circle:
        case Shape::Superellipse:
            return o.center;
        case Shape::Wall:
        case Shape::Polygon:
            return centroid(o.vertices);
    }
    return o.center;
}

double featureSize(const Obstacle& o) {
    switch (o.shape) {
        case Shape::Circle:
            return 2 * o.radius;
        case Shape::Superellipse:
            return 2 * o.semiAxes.minCoeff();
        case Shape::Wall:
            return o.vertices.size() == 2 ? std::max((o.vertices[1] - o.vertices[0]).norm(), o.thickness)
                                          : 0.0;
        case Shape::Polygon:
            return polygonWidth(o.vertices);
    }
    return 0;
}

double farthestDistance(const Obstacle& o, const Vec2& p) {
    switch (o.shape) {
        case Shape::Circle:
            return (p - o.center).norm() + o.radius;
        case Shape::Superellipse:
            return (p - o.center).norm() + o.semiAxes.norm();
        case Shape::Wall:
        case Shape::Polygon: {
            double far = 0;
            for (const Vec2& q : o.vertices) far = std::max(far, (q - p).norm());
            return far + (o.shape == Shape::Wall ? 0.5 * o.thickness : 0.0);
        }
    }
    return kInf;
}

std::vector<Vec2> outline(const Obstacle& o, double margin, int segments) {
    std::vector<Vec2> pts;
    segments = std::max(segments, 8);
    switch (o.shape) {
        case Shape::Circle:
            arc(pts, o.center, o.radius + margin, 0, 2 * kPi, segments);
            pts.pop_back();
            break;
        case Shape::Superellipse: {
            double s = 0, c = 1;
            if (o.angle != 0) sinCos(o.angle, s, c);
            pts.reserve(static_cast<size_t>(segments));
            for (int i = 0; i < segments; ++i) {
                Vec2 p, n;
                superPoint(o.semiAxes, o.exponent, 2 * kPi * i / segments, p, n);
                pts.push_back(o.center + turned(p + margin * n, c, s));
            }
            break;
        }
        case Shape::Wall: {
            if (o.vertices.size() != 2) break;
            const Vec2 a = o.vertices[0], b = o.vertices[1];
            const double r = 0.5 * o.thickness + margin;
            if (!(r > 0)) {
                pts = {a, b};
                break;
            }
            const double th = std::atan2(b.y() - a.y(), b.x() - a.x());
            const int half = std::max(4, segments / 2);
            arc(pts, b, r, th - kPi / 2, th + kPi / 2, half);
            arc(pts, a, r, th + kPi / 2, th + 3 * kPi / 2, half);
            break;
        }
        case Shape::Polygon: {
            const std::vector<Vec2> v = counterClockwise(o.vertices);
            if (!(margin > 0)) {
                pts = v;
                break;
            }
            const size_t n = v.size();
            const int per = std::max(2, segments / static_cast<int>(std::max<size_t>(n, 1)));
            for (size_t k = 0; k < n; ++k) {
                const Vec2 e0 = v[k] - v[(k + n - 1) % n], e1 = v[(k + 1) % n] - v[k];
                // Outward normals of the edges before and after vertex k (counter-clockwise: (y, -x)).
                const double a0 = std::atan2(-e0.x(), e0.y()), a1 = std::atan2(-e1.x(), e1.y());
                double d = a1 - a0;
                while (d < 0) d += 2 * kPi;
                arc(pts, v[k], margin, a0, a0 + d, per);
            }
            break;
        }
    }
    return pts;
}

bool contains(const Obstacle& o, const Vec2& p, double margin) {
    return segmentDistance(o, p, p).lower <= margin;
}

std::optional<ScenarioIssue> checkShape(const Obstacle& o, const std::string& f) {
    switch (o.shape) {
        case Shape::Circle:
        case Shape::Superellipse:
            if (!finitePoint(o.center))
                return ScenarioIssue{f + ".center", "must be two finite coordinates within 1e6"};
            break;
        case Shape::Wall:
        case Shape::Polygon:
            break;
    }
    switch (o.shape) {
        case Shape::Circle:
            if (!std::isfinite(o.radius) || o.radius <= 0) return ScenarioIssue{f + ".radius", "must be > 0"};
            if (o.radius > Limits::kMaxCoordinate)
                return ScenarioIssue{f + ".radius", "is absurdly large (> 1e6)"};
            return std::nullopt;
        case Shape::Superellipse:
            if (!std::isfinite(o.semiAxes.x()) || !std::isfinite(o.semiAxes.y()) ||
                o.semiAxes.minCoeff() <= 0) {
                return ScenarioIssue{f + ".semi_axes", "both semi-axes must be > 0"};
            }
            if (o.semiAxes.maxCoeff() > Limits::kMaxCoordinate) {
                return ScenarioIssue{f + ".semi_axes", "is absurdly large (> 1e6)"};
            }
            if (o.exponent < 2 || o.exponent % 2 != 0) {
                return ScenarioIssue{f + ".exponent",
                                     "must be an even integer >= 2, is " + std::to_string(o.exponent)};
            }
            if (o.exponent > Limits::kMaxExponent) {
                return ScenarioIssue{f + ".exponent",
                                     "is too large (cap " + std::to_string(Limits::kMaxExponent) + ")"};
            }
            if (!std::isfinite(o.angle) || std::abs(o.angle) > 1e6)
                return ScenarioIssue{f + ".angle", "must be a finite angle in radians"};
            return std::nullopt;
        case Shape::Wall:
            if (o.vertices.size() != 2) {
                return ScenarioIssue{f + ".ends",
                                     "must be two points, has " + std::to_string(o.vertices.size())};
            }
            for (size_t k = 0; k < 2; ++k) {
                if (!finitePoint(o.vertices[k])) {
                    return ScenarioIssue{f + ".ends[" + std::to_string(k) + "]",
                                         "must be two finite coordinates within 1e6"};
                }
            }
            if (o.vertices[0] == o.vertices[1]) return ScenarioIssue{f + ".ends", "the wall has zero length"};
            if (!std::isfinite(o.thickness) || o.thickness < 0)
                return ScenarioIssue{f + ".thickness", "must be >= 0"};
            if (o.thickness > Limits::kMaxCoordinate)
                return ScenarioIssue{f + ".thickness", "is absurdly large (> 1e6)"};
            return std::nullopt;
        case Shape::Polygon:
            return polygonIssue(o.vertices, f + ".vertices");
    }
    return std::nullopt;
}

void translate(Obstacle& o, const Vec2& d) {
    switch (o.shape) {
        case Shape::Circle:
        case Shape::Superellipse:
            o.center += d;
            return;
        case Shape::Wall:
        case Shape::Polygon:
            for (Vec2& p : o.vertices) p += d;
            return;
    }
}

void rotate(Obstacle& o, const Vec2& pivot, double angle) {
    double s, c;
    sinCos(angle, s, c);
    switch (o.shape) {
        case Shape::Circle:
            o.center = pivot + turned(o.center - pivot, c, s);
            return;
        case Shape::Superellipse:
            o.center = pivot + turned(o.center - pivot, c, s);
            o.angle = wrapAngle(o.angle + angle);
            return;
        case Shape::Wall:
        case Shape::Polygon:
            for (Vec2& p : o.vertices) p = pivot + turned(p - pivot, c, s);
            return;
    }
}

Obstacle drawnShape(Shape shape, const Vec2& from, const Vec2& to) {
    Obstacle o;
    o.shape = shape;
    const Vec2 d = to - from;
    const bool click = !(d.norm() >= kMinSize);
    switch (shape) {
        case Shape::Circle:
            o.center = from;
            o.radius = click ? 0.3 : d.norm();
            break;
        case Shape::Superellipse:
            o.center = from;
            o.semiAxes = click ? Vec2(0.5, 0.2) : Vec2(d.cwiseAbs().cwiseMax(Vec2::Constant(kMinSize)));
            o.exponent = 4;
            break;
        case Shape::Wall:
            o.vertices = {from, click ? Vec2(from + Vec2(0.5, 0)) : to};
            o.thickness = 0.0;
            break;
        case Shape::Polygon: {
            const Vec2 r = click ? Vec2(0.3, 0) : d;
            for (int k = 0; k < 6; ++k) {
                double s, c;
                sinCos(k * kPi / 3, s, c);
                o.vertices.push_back(from + turned(r, c, s));
            }
            break;
        }
    }
    return o;
}

Obstacle reshaped(const Obstacle& o, Shape shape) {
    if (o.shape == shape) return o;
    const Vec2 c = anchor(o);
    const double size = std::clamp(0.5 * featureSize(o), kMinSize, Limits::kMaxCoordinate);
    Obstacle r = drawnShape(shape, shape == Shape::Wall ? Vec2(c - Vec2(size, 0)) : c, c + Vec2(size, 0));
    if (shape == Shape::Superellipse) r.semiAxes = Vec2::Constant(size);
    r.name = o.name;
    r.repulsion = o.repulsion;
    return r;
}

std::vector<Handle> handles(const Obstacle& o) {
    std::vector<Handle> hs;
    switch (o.shape) {
        case Shape::Circle:
            hs.push_back({HandleKind::Radius, 0, o.center + Vec2(o.radius, 0)});
            break;
        case Shape::Superellipse: {
            double s = 0, c = 1;
            if (o.angle != 0) sinCos(o.angle, s, c);
            const Vec2 h = o.semiAxes;
            hs.push_back({HandleKind::SemiAxisA, 0, o.center + turned(Vec2(h.x(), 0), c, s)});
            hs.push_back({HandleKind::SemiAxisB, 0, o.center + turned(Vec2(0, h.y()), c, s)});
            // Outside the corner of the box the shape fills (the corner itself is on the curve for e -> inf).
            hs.push_back({HandleKind::Rotate, 0, o.center + turned(1.15 * h, c, s)});
            break;
        }
        case Shape::Wall: {
            if (o.vertices.size() != 2) break;
            const Vec2 a = o.vertices[0], b = o.vertices[1], m = 0.5 * (a + b);
            const Vec2 e = (b - a).normalized(), n(-e.y(), e.x());
            hs.push_back({HandleKind::Vertex, 0, a});
            hs.push_back({HandleKind::Vertex, 1, b});
            hs.push_back({HandleKind::Thickness, 0, m + 0.5 * o.thickness * n});
            hs.push_back({HandleKind::Rotate, 0, m + 0.25 * (b - a).norm() * n + 0.5 * o.thickness * n});
            break;
        }
        case Shape::Polygon: {
            for (size_t k = 0; k < o.vertices.size(); ++k)
                hs.push_back({HandleKind::Vertex, static_cast<int>(k), o.vertices[k]});
            if (o.vertices.empty()) break;
            const Vec2 c = centroid(o.vertices);
            const Vec2 r = o.vertices[0] - c;
            hs.push_back({HandleKind::Rotate, 0, c + 1.3 * r});
            hs.push_back({HandleKind::Scale, 0, c - 1.3 * r});
            break;
        }
    }
    return hs;
}

std::optional<Obstacle> dragHandle(const Obstacle& o, const Handle& h, const Vec2& to) {
    Obstacle r = o;
    const Vec2 c = anchor(o);
    auto angleOf = [](const Vec2& v) { return std::atan2(v.y(), v.x()); };
    switch (h.kind) {
        case HandleKind::Radius:
            r.radius = std::max(kMinSize, (to - o.center).norm());
            break;
        case HandleKind::SemiAxisA:
        case HandleKind::SemiAxisB: {
            double s = 0, co = 1;
            if (o.angle != 0) sinCos(o.angle, s, co);
            const Vec2 d = to - o.center;
            const Vec2 local(co * d.x() + s * d.y(), co * d.y() - s * d.x());
            if (h.kind == HandleKind::SemiAxisA) {
                r.semiAxes.x() = std::max(kMinSize, std::abs(local.x()));
            } else {
                r.semiAxes.y() = std::max(kMinSize, std::abs(local.y()));
            }
            break;
        }
        case HandleKind::Rotate: {
            if ((to - c).norm() < kMinSize) return std::nullopt;
            rotate(r, c, wrapAngle(angleOf(to - c) - angleOf(h.at - c)));
            break;
        }
        case HandleKind::Vertex: {
            if (h.index < 0 || h.index >= static_cast<int>(r.vertices.size())) return std::nullopt;
            r.vertices[static_cast<size_t>(h.index)] = to;
            break;
        }
        case HandleKind::Thickness: {
            if (o.vertices.size() != 2) return std::nullopt;
            const Vec2 e = (o.vertices[1] - o.vertices[0]).normalized();
            r.thickness = 2 * std::abs(cross(e, to - o.vertices[0]));
            break;
        }
        case HandleKind::Scale: {
            const double was = (h.at - c).norm(), now = (to - c).norm();
            if (!(was > 0)) return std::nullopt;
            const double k = now / was;
            for (Vec2& p : r.vertices) p = c + k * (p - c);
            if (featureSize(r) < kMinSize) return std::nullopt;
            break;
        }
    }
    if (checkShape(r, "")) return std::nullopt;
    return r;
}

std::vector<Vec2> convexHull(std::vector<Vec2> p) {
    std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) {
        return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
    });
    p.erase(std::unique(p.begin(), p.end()), p.end());
    if (p.size() < 3) return p;
    // Andrew's monotone chain.
    std::vector<Vec2> h(2 * p.size());
    size_t k = 0;
    for (size_t i = 0; i < p.size(); ++i) {
        while (k >= 2 && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0) --k;
        h[k++] = p[i];
    }
    for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
        while (k >= t && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0) --k;
        h[k++] = p[i];
    }
    h.resize(k - 1);
    return h;
}

}  // namespace hppm
