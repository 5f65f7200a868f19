#pragma once
// The model layer's table of shape operations: a shape's name in files, its extents, anchor, size, outline,
// validation, edits and editor handles, each one `switch (o.shape)` (-Wswitch-enum: a missing case does not
// compile). The other layers' tables: hppm/model/Obstacle.h (the field's implicit function, the exact
// segment distance), hppm/method/Field.cpp (the field kernels), hppm/geometry/Shapes.h (the certified
// distance bounds of the collision rule and the verifier), hppm/io/ScenarioJson.cpp (the file format).
// docs/shapes.md describes every shape and operation.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hppm/model/Obstacle.h"
#include "hppm/model/Scenario.h"

namespace hppm {

/// Every shape, in the order the studio offers them.
inline constexpr std::array<Shape, 4> kShapes{Shape::Circle, Shape::Superellipse, Shape::Wall,
                                              Shape::Polygon};

/// The name in scenario files ("circle", "superellipse", "wall", "polygon").
const char* shapeName(Shape s);
/// The shape of a file name, nullopt for an unknown one.
std::optional<Shape> shapeFromName(std::string_view name);

/// An axis-aligned box.
struct Box2 {
    Vec2 lo, hi;
};
/// The smallest axis-aligned box holding the obstacle inflated by `margin` (>= 0).
Box2 extents(const Obstacle& o, double margin = 0.0);
/// The point that labels the obstacle and that a move drags: the centre of a circle or superellipse, the
/// middle of a wall, the vertex centroid of a polygon.
Vec2 anchor(const Obstacle& o);
/// The obstacle's smallest size, for the default points-per-link rule (n = ceil(L / size), so that the
/// obstacle cannot fit between two singular points): a circle's diameter, a superellipse's smaller axis
/// (2 min(a, b)), a wall's length (its width may be 0), a polygon's smallest width.
double featureSize(const Obstacle& o);
/// The largest distance from p to a point of the obstacle (bounds of the field's Lipschitz constants).
double farthestDistance(const Obstacle& o, const Vec2& p);
/// The boundary of the obstacle inflated by `margin` (its exact offset curve), a closed polyline of about
/// `segments` points (a wall of width and margin 0: its two ends).
std::vector<Vec2> outline(const Obstacle& o, double margin, int segments = 96);
/// Whether p is within `margin` of the obstacle (a superellipse counts an ambiguous point as inside).
bool contains(const Obstacle& o, const Vec2& p, double margin = 0.0);

/// The first problem with the obstacle's own geometry, `field` its JSON path ("obstacles[3]"): the issue
/// names the key (radius, semi_axes, exponent, angle, ends, thickness, vertices[k]).
std::optional<ScenarioIssue> checkShape(const Obstacle& o, const std::string& field);

/// Moves the obstacle by d.
void translate(Obstacle& o, const Vec2& d);
/// Turns the obstacle counter-clockwise by `angle` about `pivot` (a circle only moves).
void rotate(Obstacle& o, const Vec2& pivot, double angle);
/// An obstacle of `shape` drawn by dragging from `from` to `to` (a circle or superellipse centred at from, a
/// wall from -> to, a regular hexagon centred at from with a vertex at to); a click (from == to) gives a
/// default size. Every result passes checkShape.
Obstacle drawnShape(Shape shape, const Vec2& from, const Vec2& to);

/// The obstacle turned into `shape` (the property table's shape box): the same name, repulsion and anchor, a
/// size like its own (featureSize); the same obstacle when it has that shape already.
Obstacle reshaped(const Obstacle& o, Shape shape);

/// An editor handle: a point of the obstacle that a drag moves (dragHandle says how the shape follows).
enum class HandleKind {
    Radius,     // a circle's rim
    SemiAxisA,  // the end of a superellipse's first axis
    SemiAxisB,  // the end of its second axis
    Rotate,     // turns the obstacle about its anchor
    Vertex,     // a wall's end or a polygon's vertex (index)
    Thickness,  // a wall's side: its width
    Scale,      // scales a polygon about its anchor
};
struct Handle {
    HandleKind kind;
    int index = 0;  // Vertex: which one
    Vec2 at;
};
/// The obstacle's handles, where they are drawn.
std::vector<Handle> handles(const Obstacle& o);
/// The obstacle with handle h dragged to `to`, or nullopt when that would make it invalid (a polygon that
/// would stop being convex, a wall of zero length).
std::optional<Obstacle> dragHandle(const Obstacle& o, const Handle& h, const Vec2& to);

/// The convex hull of points, counter-clockwise, without collinear points.
std::vector<Vec2> convexHull(std::vector<Vec2> points);

}  // namespace hppm
