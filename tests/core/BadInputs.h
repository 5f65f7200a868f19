#pragma once
// Bad scenario inputs and the message each must produce. Shared by the parser test and the CLI test.

#include <QByteArray>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QStringList>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "hppm/io/Builtins.h"

namespace hppm::test {

struct BadInput {
    const char* name;
    std::function<QByteArray()> make;
    const char* message;  // must appear in the error
};

inline QJsonObject case1Object() {
    return QJsonDocument::fromJson(*io::builtinScenarioJson("case1")).object();
}
inline QByteArray dump(const QJsonObject& o) {
    return QJsonDocument(o).toJson();
}

// Edit helpers: replace a value one or two levels down.
inline QJsonObject withArmLink(int i, const char* key, const QJsonValue& v) {
    QJsonObject o = case1Object();
    QJsonObject arm = o["arm"].toObject();
    QJsonArray links = arm["links"].toArray();
    QJsonObject l = links[i].toObject();
    l[key] = v;
    links[i] = l;
    arm["links"] = links;
    o["arm"] = arm;
    return o;
}
inline QJsonObject withObstacle(int i, const char* key, const QJsonValue& v) {
    QJsonObject o = case1Object();
    QJsonArray obs = o["obstacles"].toArray();
    QJsonObject ob = obs[i].toObject();
    ob[key] = v;
    obs[i] = ob;
    o["obstacles"] = obs;
    return o;
}
inline QJsonObject withObstacleObject(int i, const QJsonObject& ob) {
    QJsonObject o = case1Object();
    QJsonArray obs = o["obstacles"].toArray();
    obs[i] = ob;
    o["obstacles"] = obs;
    return o;
}
inline QJsonObject withPlanner(const char* key, const QJsonValue& v) {
    QJsonObject o = case1Object();
    QJsonObject p = o["planner"].toObject();
    p[key] = v;
    o["planner"] = p;
    return o;
}

// Tip targets (a goal or via given as a place for the tip): reach, collision, heading, link, keys.
inline void addTipTargetInputs(std::vector<BadInput>& b) {
    auto tipGoal = [](const QJsonObject& target) {
        auto o = case1Object();
        o["goal"] = target;
        return dump(o);
    };
    b.push_back(
        {"tip out of reach",
         [=] {
             return tipGoal({{"tip", QJsonArray{10, 0}}});
         },
         "goal.tip: [10, 0] is out of reach: the tip of L3 reaches 0.1147 to 4.357 from the arm's base"});
    b.push_back({"tip inside the inner rim",
                 [=] {
                     return tipGoal({{"tip", QJsonArray{0.05, 0}}});
                 },
                 "goal.tip: [0.05, 0] is out of reach: the tip of L3 reaches 0.1147 to 4.357"});
    b.push_back({"tip only in collision",
                 [=] {
                     return tipGoal({{"tip", QJsonArray{2.4, 2.5}}});
                 },
                 "goal.tip: [2.4, 2.5] is reachable only in collision: the nearest such pose"});
    b.push_back({"tip heading not a number",
                 [=] {
                     return tipGoal({{"tip", QJsonArray{2.5, 3.5}}, {"heading", "up"}});
                 },
                 "goal.heading: must be a number"});
    b.push_back({"tip link unknown",
                 [=] {
                     return tipGoal({{"tip", QJsonArray{2.5, 3.5}}, {"link", "L9"}});
                 },
                 "goal.link: no link is named 'L9'"});
    b.push_back({"tip unknown key",
                 [=] {
                     return tipGoal({{"tip", QJsonArray{2.5, 3.5}}, {"angle", 1}});
                 },
                 "goal.angle: unknown key"});
    b.push_back({"via tip out of reach",
                 [] {
                     auto o = case1Object();
                     o["via"] = QJsonArray{QJsonObject{{"tip", QJsonArray{0, 9}}}};
                     return dump(o);
                 },
                 "via[0].tip: [0, 9] is out of reach"});
}

inline std::vector<BadInput> badInputs() {
    std::vector<BadInput> b;
    b.push_back({"malformed",
                 [] { return QByteArray("{\"format\": \"hppm-scenario\",\n \"version\": 1,,}"); },
                 "malformed JSON at line 2"});
    b.push_back({"not an object", [] { return QByteArray("[1, 2]"); }, "must be a JSON object"});
    b.push_back({"wrong format",
                 [] {
                     auto o = case1Object();
                     o["format"] = "other";
                     return dump(o);
                 },
                 "format: must be \"hppm-scenario\""});
    b.push_back({"wrong version",
                 [] {
                     auto o = case1Object();
                     o["version"] = 7;
                     return dump(o);
                 },
                 "version: unsupported version 7"});
    b.push_back({"wrong type", [] { return dump(withArmLink(1, "length", "long")); },
                 "arm.links[1].length: must be a number"});
    b.push_back({"missing field",
                 [] {
                     auto o = case1Object();
                     o.remove("goal");
                     return dump(o);
                 },
                 "goal: is missing"});
    b.push_back({"missing length",
                 [] {
                     auto o = case1Object();
                     auto arm = o["arm"].toObject();
                     auto links = arm["links"].toArray();
                     auto l = links[0].toObject();
                     l.remove("length");
                     links[0] = l;
                     arm["links"] = links;
                     o["arm"] = arm;
                     return dump(o);
                 },
                 "arm.links[0].length: is missing"});
    b.push_back({"unknown key",
                 [] {
                     auto o = case1Object();
                     o["colour"] = "red";
                     return dump(o);
                 },
                 "colour: unknown key"});
    b.push_back({"unknown nested key", [] { return dump(withObstacle(1, "mass", 3)); },
                 "obstacles[1].mass: unknown key"});
    b.push_back({"infinite number",
                 [] { return QByteArray(dump(withArmLink(0, "length", 1.5)).replace("1.5", "1e999")); },
                 "illegal number"});  // JSON has no Inf/NaN: Qt rejects 1e999 as an illegal number
    b.push_back({"non-positive length", [] { return dump(withArmLink(2, "length", 0)); },
                 "arm.links[2].length: must be > 0"});
    b.push_back({"negative radius", [] { return dump(withObstacle(0, "radius", -0.5)); },
                 "obstacles[0].radius: must be > 0"});
    b.push_back({"odd exponent",
                 [] {
                     QJsonObject o = case1Object();
                     QJsonArray obs = o["obstacles"].toArray();
                     obs.append(QJsonObject{{"name", "E1"},
                                            {"shape", "superellipse"},
                                            {"center", QJsonArray{9, 9}},
                                            {"semi_axes", QJsonArray{1, 1}},
                                            {"exponent", 3},
                                            {"repulsion", 1}});
                     o["obstacles"] = obs;
                     return dump(o);
                 },
                 "obstacles[2].exponent: must be an even integer >= 2, is 3"});
    b.push_back({"unknown shape", [] { return dump(withObstacle(0, "shape", "square")); },
                 "obstacles[0].shape: must be \"circle\", \"superellipse\", \"wall\" or \"polygon\""});
    // The new shapes' own checks (hppm/model/Shape.h checkShape), each naming its key.
    auto pts = [](std::initializer_list<std::pair<double, double>> v) {
        QJsonArray a;
        for (const auto& [x, y] : v) a.append(QJsonArray{x, y});
        return a;
    };
    b.push_back({"polygon with two vertices",
                 [pts] {
                     return dump(withObstacleObject(
                         0, {{"shape", "polygon"}, {"vertices", pts({{2, 2}, {3, 2}})}, {"repulsion", 1}}));
                 },
                 "obstacles[0].vertices: a polygon needs at least 3 vertices, has 2"});
    b.push_back({"non-convex polygon",
                 [pts] {
                     return dump(
                         withObstacleObject(0, {{"shape", "polygon"},
                                                {"vertices", pts({{2, 2}, {4, 2}, {3, 2.5}, {4, 4}, {2, 4}})},
                                                {"repulsion", 1}}));
                 },
                 "obstacles[0].vertices[2]: the polygon is not convex"});
    b.push_back(
        {"self-intersecting polygon",
         [pts] {
             // A pentagram: it turns the same way at every vertex, but twice around.
             QJsonArray v;
             for (int k = 0; k < 5; ++k) {
                 const double t = 4 * std::numbers::pi * k / 5;
                 v.append(QJsonArray{3 + std::cos(t), 3 + std::sin(t)});
             }
             return dump(withObstacleObject(0, {{"shape", "polygon"}, {"vertices", v}, {"repulsion", 1}}));
         },
         "obstacles[0].vertices: the polygon is self-intersecting"});
    b.push_back({"wall of zero length",
                 [pts] {
                     return dump(withObstacleObject(
                         0, {{"shape", "wall"}, {"ends", pts({{2, 2}, {2, 2}})}, {"repulsion", 1}}));
                 },
                 "obstacles[0].ends: the wall has zero length"});
    b.push_back({"wall of negative thickness",
                 [pts] {
                     return dump(withObstacleObject(0, {{"shape", "wall"},
                                                        {"ends", pts({{2, 2}, {3, 2}})},
                                                        {"thickness", -0.1},
                                                        {"repulsion", 1}}));
                 },
                 "obstacles[0].thickness: must be >= 0"});
    b.push_back(
        {"radius on a wall",
         [pts] {
             return dump(withObstacleObject(
                 0, {{"shape", "wall"}, {"ends", pts({{2, 2}, {3, 2}})}, {"radius", 1}, {"repulsion", 1}}));
         },
         "obstacles[0].radius: applies to circles only"});
    b.push_back({"start wrong length",
                 [] {
                     auto o = case1Object();
                     o["start"] = QJsonArray{0.1, 0.2};
                     return dump(o);
                 },
                 "start: must have 3 angles (one per link), has 2"});
    b.push_back({"unknown parent", [] { return dump(withArmLink(2, "parent", "L9")); },
                 "arm.links[2].parent: no link is named 'L9'"});
    b.push_back({"parent cycle",
                 [] {
                     QJsonObject o = withArmLink(0, "parent", "L3");
                     return dump(o);
                 },
                 "the parent links form a cycle"});
    b.push_back({"singular aux",
                 [] {
                     return dump(withPlanner(
                         "aux", QJsonArray{QJsonArray{1, 2, 3}, QJsonArray{2, 4, 6}, QJsonArray{0, 0, 1}}));
                 },
                 "planner.aux: the aux matrix is singular"});
    b.push_back({"aux wrong shape",
                 [] {
                     return dump(withPlanner("aux", QJsonArray{QJsonArray{1, 2, 3}}));
                 },
                 "planner.aux: must have 3 rows (one per link), has 1"});
    b.push_back({"start collides",
                 [] {
                     return dump(withObstacle(0, "center", QJsonArray{2.0, 1.0}));
                 },
                 "start: link L1 collides with obstacle C1"});
    b.push_back({"goal collides",
                 [] {
                     return dump(withObstacle(1, "center", QJsonArray{1.5, 2.5}));
                 },
                 "goal: link L2 collides with obstacle C2"});
    b.push_back({"empty arm",
                 [] {
                     auto o = case1Object();
                     auto arm = o["arm"].toObject();
                     arm["links"] = QJsonArray{};
                     o["arm"] = arm;
                     return dump(o);
                 },
                 "arm.links: the arm has no links"});
    b.push_back({"too many links",
                 [] {
                     auto o = case1Object();
                     auto arm = o["arm"].toObject();
                     QJsonArray links;
                     for (int i = 0; i < 300; ++i) links.append(QJsonObject{{"length", 1}});
                     arm["links"] = links;
                     o["arm"] = arm;
                     return dump(o);
                 },
                 "arm.links: too many links (300; the cap is 256)"});
    b.push_back({"too many points", [] { return dump(withPlanner("points_per_link", 5000)); },
                 "planner.points_per_link: must be between 1 and 200"});
    b.push_back({"bad corrector", [] { return dump(withPlanner("corrector", "gauss")); },
                 "planner.corrector: must be \"broyden\" or \"newton\""});
    b.push_back({"zero radius", [] { return dump(withPlanner("sphere_radius", 0)); },
                 "planner.sphere_radius: must be > 0"});
    b.push_back({"negative margin", [] { return dump(withPlanner("safety_margin", -1)); },
                 "planner.safety_margin: must be >= 0"});
    b.push_back({"positive lambda_min", [] { return dump(withPlanner("lambda_min", 0.5)); },
                 "planner.lambda_min: must be <= 0"});
    b.push_back({"deep lambda_min", [] { return dump(withPlanner("lambda_min", -11)); },
                 "planner.lambda_min: must be >= -10"});
    b.push_back({"text lambda_min", [] { return dump(withPlanner("lambda_min", "low")); },
                 "planner.lambda_min: must be a number"});
    b.push_back({"limits lo >= hi",
                 [] {
                     return dump(withArmLink(1, "limits", QJsonArray{0.5, 0.2}));
                 },
                 "arm.links[1].limits: lo must be < hi (is [0.5, 0.2])"});
    b.push_back({"limits not a pair", [] { return dump(withArmLink(1, "limits", QJsonArray{0.5})); },
                 "arm.links[1].limits: must be [lo, hi] (radians)"});
    b.push_back({"limits not numbers",
                 [] {
                     return dump(withArmLink(2, "limits", QJsonArray{"a", 1}));
                 },
                 "arm.links[2].limits[0]: must be a number"});
    b.push_back({"limits too wide",
                 [] {
                     return dump(withArmLink(0, "limits", QJsonArray{-20, 1}));
                 },
                 "arm.links[0].limits: must be two finite angles within [-4 pi, 4 pi] radians"});
    // case1's start has L1 at 0.4636 rad, its goal at 1.1071 rad (from +x).
    b.push_back({"start outside its limits",
                 [] {
                     return dump(withArmLink(0, "limits", QJsonArray{0.5, 1.5}));
                 },
                 "start: joint L1 = 0.463648 rad (relative to +x) is below its minimum 0.5 rad"});
    b.push_back({"goal outside its limits",
                 [] {
                     return dump(withArmLink(0, "limits", QJsonArray{0, 1}));
                 },
                 "goal: joint L1 = 1.10715 rad (relative to +x) is above its maximum 1 rad"});
    b.push_back({"self_collision not a bool",
                 [] {
                     auto o = case1Object();
                     auto arm = o["arm"].toObject();
                     arm["self_collision"] = "yes";
                     o["arm"] = arm;
                     return dump(o);
                 },
                 "arm.self_collision: must be true or false"});
    // L2 folded back over L1, L3 hanging down across L1 at x = 0.885.
    b.push_back({"start in self-collision",
                 [] {
                     auto o = case1Object();
                     auto arm = o["arm"].toObject();
                     arm["self_collision"] = true;
                     o["arm"] = arm;
                     o["start"] = QJsonArray{0.0, 3.14159265358979 - 0.3, -1.5707963267949};
                     return dump(o);
                 },
                 "start: links L1 and L3 intersect"});
    addTipTargetInputs(b);
    b.push_back({"text limit_repulsion", [] { return dump(withPlanner("limit_repulsion", "high")); },
                 "planner.limit_repulsion: must be a number"});
    return b;
}

}  // namespace hppm::test
