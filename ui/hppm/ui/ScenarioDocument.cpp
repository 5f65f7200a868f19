#include "hppm/ui/ScenarioDocument.h"

#include <QFileInfo>
#include <QUndoCommand>

#include "hppm/geometry/TipGoal.h"
#include "hppm/io/Builtins.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/model/Shape.h"

namespace hppm::ui {

namespace {

// One edit: the scenario before and after. Scenarios are small values, so whole copies keep undo exact.
class ScenarioEdit : public QUndoCommand {
public:
    ScenarioEdit(ScenarioDocument* doc, Scenario before, Scenario after, const QString& text, int mergeKey)
        : QUndoCommand(text),
          m_doc(doc),
          m_before(std::move(before)),
          m_after(std::move(after)),
          m_key(mergeKey) {}
    void redo() override { m_doc->applyFromCommand(m_after); }
    void undo() override { m_doc->applyFromCommand(m_before); }
    int id() const override { return m_key == 0 ? -1 : 1; }
    bool mergeWith(const QUndoCommand* other) override {
        const auto* o = dynamic_cast<const ScenarioEdit*>(other);
        if (o == nullptr || o->m_key != m_key) return false;
        m_after = o->m_after;
        return true;
    }

private:
    ScenarioDocument* m_doc;
    Scenario m_before, m_after;
    int m_key;
};

bool validObstacleIndex(const Scenario& s, int i) {
    return i >= 0 && i < static_cast<int>(s.obstacles.size());
}

}  // namespace

void resizeForLinks(Scenario& s, int oldCount) {
    const int v = s.dof();
    auto fit = [&](Vec& w) {
        Vec n = Vec::Zero(v);
        const int keep = std::min<int>(static_cast<int>(w.size()), v);
        n.head(keep) = w.head(keep);
        for (int i = keep; i < v; ++i) {
            const int p = s.arm.link(i).parent;
            n[i] = p >= 0 && p < i ? n[p] : 0.0;
        }
        w = n;
    };
    fit(s.start);
    fit(s.goal);
    for (Vec& w : s.via) fit(w);
    s.planner.pointsPerLink.resize(static_cast<size_t>(v),
                                   s.planner.pointsPerLink.empty() ? 5 : s.planner.pointsPerLink.back());
    if (v != oldCount) s.planner.aux.reset();
}

// The undo stack is destroyed after this body and its cleanChanged would then reach a half-destroyed
// document (UBSan: downcast of an object that is no longer a ScenarioDocument).
ScenarioDocument::~ScenarioDocument() {
    disconnect(&m_undo, nullptr, this, nullptr);
}

ScenarioDocument::ScenarioDocument(QObject* parent) : QObject(parent) {
    connect(&m_undo, &QUndoStack::cleanChanged, this, &ScenarioDocument::titleChanged);
}

QString ScenarioDocument::displayName() const {
    return m_recovered ? tr("%1 (recovered)").arg(baseName()) : baseName();
}

QString ScenarioDocument::baseName() const {
    if (!m_filePath.isEmpty()) return QFileInfo(m_filePath).fileName();
    if (!m_builtinName.isEmpty()) return m_builtinName;
    return tr("untitled");
}

int ScenarioDocument::stepMergeKey(const QObject* source) {
    if (source != m_stepSource || !m_stepClock.isValid() || m_stepClock.elapsed() >= kStepMergeMs ||
        m_stepKey == 0) {
        m_stepSource = source;
        m_stepKey = newMergeKey();
    }
    m_stepClock.start();
    return m_stepKey;
}

bool ScenarioDocument::edit(const Scenario& edited, const QString& text, int mergeKey) {
    Scenario after = edited;
    reconcileSegments(
        after);  // an added or removed obstacle, link or via pose invalidates per-segment values
    if (auto issue = validateStructure(after)) {
        m_lastError = QString::fromStdString(issue->text());
        return false;
    }
    // The tip targets' poses follow the edit (the start, an obstacle, a limit or the target moved); a target
    // without a valid pose keeps the pose to draw, and the plan says why (checkTipTargets).
    resolveTipTargets(after);
    m_lastError.clear();
    if (io::identical(after, m_scenario)) return true;  // e.g. focus left an unchanged field: no undo step
    m_undo.push(new ScenarioEdit(this, m_scenario, after, text, mergeKey));
    return true;
}

void ScenarioDocument::setScenario(const Scenario& s) {
    m_scenario = s;
    m_validity.reset();
}

const Validity& ScenarioDocument::validity() const {
    if (!m_validity) m_validity = std::make_unique<const Validity>(Validity::forScenario(m_scenario));
    return *m_validity;
}

void ScenarioDocument::applyFromCommand(const Scenario& s) {
    setScenario(s);
    emit changed();
}

bool ScenarioDocument::addObstacle(const Obstacle& o) {
    Scenario s = m_scenario;
    s.obstacles.push_back(o);
    if (s.obstacles.back().name.empty()) {
        const char* prefix = "O";
        switch (o.shape) {
            case Shape::Circle:
                prefix = "C";
                break;
            case Shape::Superellipse:
                prefix = "E";
                break;
            case Shape::Wall:
                prefix = "W";
                break;
            case Shape::Polygon:
                prefix = "P";
                break;
        }
        for (int k = 1;; ++k) {
            const std::string n = QStringLiteral("%1%2").arg(QLatin1String(prefix)).arg(k).toStdString();
            bool used = false;
            for (const auto& x : m_scenario.obstacles) used = used || x.name == n;
            if (!used) {
                s.obstacles.back().name = n;
                break;
            }
        }
    }
    return edit(s, tr("Add obstacle %1").arg(QString::fromStdString(s.obstacles.back().name)));
}

bool ScenarioDocument::removeObstacle(int index) {
    if (!validObstacleIndex(m_scenario, index)) return false;
    Scenario s = m_scenario;
    const QString name = QString::fromStdString(s.obstacles[static_cast<size_t>(index)].name);
    s.obstacles.erase(s.obstacles.begin() + index);
    return edit(s, tr("Delete obstacle %1").arg(name));
}

bool ScenarioDocument::duplicateObstacle(int index) {
    if (!validObstacleIndex(m_scenario, index)) return false;
    Obstacle o = m_scenario.obstacles[static_cast<size_t>(index)];
    o.name.clear();
    translate(o, Vec2(0.3, -0.3));
    return addObstacle(o);
}

bool ScenarioDocument::setObstacle(int index, const Obstacle& o, const QString& text, int mergeKey) {
    if (!validObstacleIndex(m_scenario, index)) return false;
    Scenario s = m_scenario;
    s.obstacles[static_cast<size_t>(index)] = o;
    return edit(s, text, mergeKey);
}

bool ScenarioDocument::moveObstacle(int index, const Vec2& center, int mergeKey) {
    if (!validObstacleIndex(m_scenario, index)) return false;
    Obstacle o = m_scenario.obstacles[static_cast<size_t>(index)];
    translate(o, center - anchor(o));
    return setObstacle(index, o, tr("Move %1").arg(QString::fromStdString(o.name)), mergeKey);
}

bool ScenarioDocument::setRepulsion(int index, double repulsion, int mergeKey) {
    if (!validObstacleIndex(m_scenario, index)) return false;
    Obstacle o = m_scenario.obstacles[static_cast<size_t>(index)];
    o.repulsion = repulsion;
    return setObstacle(index, o, tr("Repulsion of %1").arg(QString::fromStdString(o.name)), mergeKey);
}

bool ScenarioDocument::setPose(PoseKind kind, const Vec& w, int viaIndex, int mergeKey) {
    Scenario s = m_scenario;
    if (w.size() != s.dof()) return false;
    QString text;
    size_t end = 0;  // the segment end whose tip target the pose replaces
    switch (kind) {
        case PoseKind::Start:
            s.start = w;
            text = tr("Set start pose");
            return edit(s, text, mergeKey);
        case PoseKind::Goal:
            s.goal = w;
            end = s.via.size();
            text = tr("Set goal pose");
            break;
        case PoseKind::Via:
            if (viaIndex < 0 || viaIndex >= static_cast<int>(s.via.size())) return false;
            s.via[static_cast<size_t>(viaIndex)] = w;
            end = static_cast<size_t>(viaIndex);
            text = tr("Set via pose %1").arg(viaIndex + 1);
            break;
    }
    if (s.tipTarget(end)) s.tips[end].reset();
    return edit(s, text, mergeKey);
}

bool ScenarioDocument::setTipTarget(size_t end, const std::optional<TipTarget>& target, const QString& text,
                                    int mergeKey) {
    Scenario s = m_scenario;
    if (end > s.via.size()) return false;
    if (s.tips.size() != s.via.size() + 1) s.tips.assign(s.via.size() + 1, std::nullopt);
    s.tips[end] = target;
    return edit(s, text, mergeKey);
}

bool ScenarioDocument::setPlanner(const PlannerSettings& p, const QString& text, int mergeKey) {
    Scenario s = m_scenario;
    s.planner = p;
    return edit(s, text, mergeKey);
}

bool ScenarioDocument::addLink(int parent, double length) {
    Scenario s = m_scenario;
    const int old = s.dof();
    if (parent < -1 || parent >= old || old >= Limits::kMaxLinks) return false;
    std::vector<Link> links = s.arm.links();
    Link l;
    l.length = length;
    l.parent = parent;
    for (int k = old + 1;; ++k) {
        const std::string n = QStringLiteral("L%1").arg(k).toStdString();
        bool used = false;
        for (const auto& x : links) used = used || x.name == n;
        if (!used) {
            l.name = n;
            break;
        }
    }
    links.push_back(l);
    s.arm = s.arm.withLinks(links);
    resizeForLinks(s, old);
    return edit(s, tr("Add link %1").arg(QString::fromStdString(l.name)));
}

bool ScenarioDocument::removeLink(int index) {
    Scenario s = m_scenario;
    const int old = s.dof();
    if (index < 0 || index >= old || old <= 1) return false;
    std::vector<Link> links = s.arm.links();
    const int p = links[static_cast<size_t>(index)].parent;
    const QString name = QString::fromStdString(links[static_cast<size_t>(index)].name);
    for (auto& l : links) {
        if (l.parent == index) l.parent = p;
    }
    links.erase(links.begin() + index);
    for (auto& l : links) {
        if (l.parent > index) --l.parent;
    }
    // A tip target on the removed link places its parent's tip (or the default link's); later links move up.
    for (auto& t : s.tips) {
        if (!t || !t->link) continue;
        if (*t->link == index)
            t->link = p >= 0 ? std::optional<int>(p > index ? p - 1 : p) : std::nullopt;
        else if (*t->link > index)
            --*t->link;
    }
    auto drop = [&](Vec& w) {
        Vec n(old - 1);
        for (int i = 0, j = 0; i < old; ++i) {
            if (i != index) n[j++] = w[i];
        }
        w = n;
    };
    drop(s.start);
    drop(s.goal);
    for (Vec& w : s.via) drop(w);
    if (static_cast<int>(s.planner.pointsPerLink.size()) == old) {
        s.planner.pointsPerLink.erase(s.planner.pointsPerLink.begin() + index);
    }
    s.arm = s.arm.withLinks(links);
    resizeForLinks(s, old);
    return edit(s, tr("Delete link %1").arg(name));
}

bool ScenarioDocument::setLinkLength(int index, double length, int mergeKey) {
    if (index < 0 || index >= m_scenario.dof()) return false;
    Scenario s = m_scenario;
    std::vector<Link> links = s.arm.links();
    links[static_cast<size_t>(index)].length = length;
    s.arm = s.arm.withLinks(links);
    return edit(s, tr("Length of %1").arg(QString::fromStdString(links[static_cast<size_t>(index)].name)),
                mergeKey);
}

void ScenarioDocument::reset(const Scenario& s, const QString& filePath) {
    setScenario(s);
    m_filePath = filePath;
    m_builtinName.clear();
    m_recovered = false;
    m_undo.clear();
    m_undo.setClean();
    emit replaced();
    emit changed();
    emit titleChanged();
}

QString ScenarioDocument::load(const QString& pathOrName) {
    // Collisions in the start or goal are allowed in the editor (they are drawn red and the planner says so).
    const io::ScenarioLoad r = io::loadScenario(pathOrName, false);
    if (!r.ok()) return QString::fromStdString(r.error);
    const bool builtin = !QFileInfo::exists(pathOrName) && io::builtinScenarioJson(pathOrName).has_value();
    reset(*r.scenario, builtin ? QString() : QFileInfo(pathOrName).absoluteFilePath());
    if (builtin) {
        m_builtinName = pathOrName;
        emit titleChanged();
    }
    return {};
}

void ScenarioDocument::restoreRecovered(const Scenario& s, const QString& filePath, const QString& name) {
    const QString path = filePath.isEmpty() ? QString() : QFileInfo(filePath).absoluteFilePath();
    // The undo base: the file as it is on disk, or the built-in the recovered edits were made to.
    const std::optional<QByteArray> builtin =
        path.isEmpty() ? io::builtinScenarioJson(name) : std::optional<QByteArray>();
    const io::ScenarioLoad base = !path.isEmpty() && QFileInfo(path).isFile() ? io::loadScenario(path, false)
                                  : builtin
                                      ? io::parseScenario(*builtin, "builtin:" + name.toStdString(), false)
                                      : io::ScenarioLoad{};
    reset(base.ok() ? *base.scenario : s, path);
    if (base.ok() && !edit(s, tr("Recovered changes"))) reset(s, path);  // edit refuses only invalid ones
    if (path.isEmpty()) m_builtinName = name;
    m_recovered = true;
    // Modified even when the autosave equals the file: the user decides by saving or discarding.
    if (m_undo.isClean()) m_undo.resetClean();
    emit titleChanged();
}

QString ScenarioDocument::saveAs(const QString& path) {
    const std::string err = io::saveScenario(m_scenario, path);
    if (!err.empty()) return QString::fromStdString(err);
    m_filePath = QFileInfo(path).absoluteFilePath();
    m_builtinName.clear();
    m_recovered = false;
    m_undo.setClean();
    emit titleChanged();
    return {};
}

}  // namespace hppm::ui
