#include "Convert.h"

#include <QJsonArray>
#include <QJsonObject>
#include <QVariant>
#include <cmath>

namespace hppm::py {

namespace {
// The exception type, owned by the module (kept alive by it; a handle needs no destructor at exit).
pyb::handle g_scenarioError;
}  // namespace

pyb::object toPython(const QJsonValue& v) {
    switch (v.type()) {
        case QJsonValue::Bool:
            return pyb::bool_(v.toBool());
        case QJsonValue::Double:
            // Qt keeps a number written without a fraction as an integer (counts, indices): int, like
            // json.loads.
            if (v.toVariant().typeId() == QMetaType::LongLong) return pyb::int_(v.toInteger());
            return pyb::float_(v.toDouble());
        case QJsonValue::String:
            return pyb::str(v.toString().toStdString());
        case QJsonValue::Array: {
            const QJsonArray a = v.toArray();
            pyb::list out(a.size());
            for (qsizetype i = 0; i < a.size(); ++i) out[static_cast<size_t>(i)] = toPython(a.at(i));
            return out;
        }
        case QJsonValue::Object: {
            const QJsonObject o = v.toObject();
            pyb::dict out;
            for (auto it = o.begin(); it != o.end(); ++it)
                out[pyb::str(it.key().toStdString())] = toPython(*it);
            return out;
        }
        case QJsonValue::Null:
        case QJsonValue::Undefined:
            break;
    }
    return pyb::none();
}

QJsonValue toJson(const pyb::handle& o, const std::string& where) {
    if (o.is_none()) return QJsonValue(QJsonValue::Null);
    if (pyb::isinstance<pyb::bool_>(o)) return QJsonValue(o.cast<bool>());
    if (pyb::isinstance<pyb::int_>(o)) return QJsonValue(static_cast<double>(o.cast<long long>()));
    if (pyb::isinstance<pyb::float_>(o)) return QJsonValue(o.cast<double>());
    if (pyb::isinstance<pyb::str>(o)) return QJsonValue(QString::fromStdString(o.cast<std::string>()));
    if (pyb::isinstance<pyb::dict>(o)) {
        QJsonObject out;
        for (const auto& [k, v] : o.cast<pyb::dict>()) {
            if (!pyb::isinstance<pyb::str>(k)) {
                throw pyb::type_error(where + ": keys must be strings, got " +
                                      std::string(pyb::str(pyb::type::of(k).attr("__name__"))));
            }
            const std::string key = k.cast<std::string>();
            out.insert(QString::fromStdString(key), toJson(v, where.empty() ? key : where + "." + key));
        }
        return out;
    }
    if (pyb::isinstance<pyb::list>(o) || pyb::isinstance<pyb::tuple>(o)) {
        QJsonArray out;
        size_t i = 0;
        for (const auto& v : o) out.append(toJson(v, where + "[" + std::to_string(i++) + "]"));
        return out;
    }
    // NumPy arrays and scalars (and anything else that offers tolist / item): their Python values.
    if (pyb::hasattr(o, "tolist")) return toJson(o.attr("tolist")(), where);
    throw pyb::type_error((where.empty() ? std::string("value") : where) + ": cannot store a " +
                          std::string(pyb::str(pyb::type::of(o).attr("__name__"))) + " in a scenario");
}

pyb::array_t<double> rowsToArray(const std::vector<Vec>& rows, int v) {
    const auto n = static_cast<pyb::ssize_t>(rows.size());
    const pyb::ssize_t cols = rows.empty() ? v : rows.front().size();
    pyb::array_t<double> a({n, cols});
    auto m = a.mutable_unchecked<2>();
    for (pyb::ssize_t i = 0; i < n; ++i) {
        const Vec& r = rows[static_cast<size_t>(i)];
        for (pyb::ssize_t j = 0; j < cols; ++j) m(i, j) = j < r.size() ? r[j] : std::nan("");
    }
    return a;
}

std::vector<Vec> arrayToRows(const pyb::handle& h, int v, const char* what) {
    const auto a = pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast>::ensure(h);
    if (!a) throw pyb::type_error(std::string(what) + ": expected an array of numbers");
    if (a.ndim() != 2 || a.shape(1) != v) {
        std::string shape = "(";
        for (pyb::ssize_t k = 0; k < a.ndim(); ++k) shape += (k ? ", " : "") + std::to_string(a.shape(k));
        shape += a.ndim() == 1 ? ",)" : ")";
        throw pyb::value_error(std::string(what) + ": expected an N x " + std::to_string(v) +
                               " array (one row of absolute link angles per pose), got shape " + shape);
    }
    const auto m = a.unchecked<2>();
    std::vector<Vec> rows(static_cast<size_t>(a.shape(0)), Vec(v));
    for (pyb::ssize_t i = 0; i < a.shape(0); ++i) {
        for (int j = 0; j < v; ++j) rows[static_cast<size_t>(i)][j] = m(i, j);
    }
    return rows;
}

void raiseScenarioError(const std::string& message, const std::string& field) {
    pyb::object e = pyb::reinterpret_borrow<pyb::object>(g_scenarioError)(message);
    e.attr("field") = field.empty() ? pyb::object(pyb::none()) : pyb::object(pyb::str(field));
    PyErr_SetObject(g_scenarioError.ptr(), e.ptr());
    throw pyb::error_already_set();
}

void registerExceptions(pyb::module_& m) {
    PyObject* t = PyErr_NewExceptionWithDoc(
        "hppm.ScenarioError",
        "A scenario that cannot be loaded or planned: the message names the source, the field and the\n"
        "problem, exactly as the hppm command line prints it (\"case.json: arm.links[2].length: must be > "
        "0\").\n"
        "`field` is the JSON path of the offending value when it is known (else None).",
        PyExc_ValueError, nullptr);
    if (!t) throw pyb::error_already_set();
    m.add_object("ScenarioError", pyb::handle(t));  // the module holds the reference
    g_scenarioError = pyb::handle(t);
}

}  // namespace hppm::py
