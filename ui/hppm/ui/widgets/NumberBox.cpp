#include "hppm/ui/widgets/NumberBox.h"

#include <QRegularExpression>
#include <cmath>
#include <limits>

namespace hppm::ui {

namespace {
// Up to ±1e-300 and more decimals than any value needs: QDoubleSpinBox rounds every value to its decimals,
// which would turn 3.1e-8 into 0 with 7 of them.
constexpr int kDecimals = 40;

// "1.0000e-07" -> "1e-7", "1.50000" -> "1.5", "2.5e+03" -> "2.5e3".
QString tidy(QString s) {
    const qsizetype e = s.indexOf(QLatin1Char('e'));
    QString mant = e < 0 ? s : s.left(e);
    QString exp = e < 0 ? QString() : s.mid(e + 1);
    if (mant.contains(QLatin1Char('.'))) {
        while (mant.endsWith(QLatin1Char('0'))) mant.chop(1);
        if (mant.endsWith(QLatin1Char('.'))) mant.chop(1);
    }
    if (exp.isEmpty()) return mant;
    const bool neg = exp.startsWith(QLatin1Char('-'));
    if (exp.startsWith(QLatin1Char('+')) || neg) exp.remove(0, 1);
    while (exp.size() > 1 && exp.startsWith(QLatin1Char('0'))) exp.remove(0, 1);
    return mant + QLatin1Char('e') + (neg ? QStringLiteral("-") : QString()) + exp;
}
}  // namespace

QString formatNumber(double v, int significant, double zeroBelow) {
    if (!std::isfinite(v))
        return std::isnan(v) ? QStringLiteral("—") : (v > 0 ? QStringLiteral("∞") : QStringLiteral("−∞"));
    if (v == 0 || std::abs(v) < zeroBelow) return QStringLiteral("0");
    const double a = std::abs(v);
    // Plain decimals from 1e-4 to 1e6 ("0.0002", "110"), scientific outside ("1e-7", "2.5e7").
    if (a >= 1e-4 && a < 1e6) {
        const int decimals = std::max(0, significant - 1 - static_cast<int>(std::floor(std::log10(a))));
        return tidy(QString::number(v, 'f', std::min(decimals, 12)));
    }
    return tidy(QString::number(v, 'e', std::max(0, significant - 1)));
}

QString formatAngle(double radians, bool degrees) {
    const double v = degrees ? radians * 180.0 / M_PI : radians;
    QString s = tidy(QString::number(v, 'f', degrees ? 3 : 5));
    return s == QLatin1String("-0") ? QStringLiteral("0") : s;
}

bool parseNumber(const QString& text, double& out) {
    static const QRegularExpression re(QStringLiteral(R"(^\s*[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?\s*$)"));
    if (!re.match(text).hasMatch()) return false;
    bool ok = false;
    const double v = text.trimmed().toDouble(&ok);
    if (!ok || !std::isfinite(v)) return false;
    out = v;
    return true;
}

NumberBox::NumberBox(QWidget* parent) : QDoubleSpinBox(parent) {
    setDecimals(kDecimals);
    setStepType(QAbstractSpinBox::AdaptiveDecimalStepType);
    setKeyboardTracking(false);
    setAccelerated(true);
}

void NumberBox::stepBy(int steps) {
    m_stepping = true;
    // From 0 the adaptive step has no decade: step by the smallest value shown in full (1e-6 of the range's
    // larger end, at least 1e-7).
    if (value() == 0) {
        const double unit = std::max(1e-7, 1e-6 * std::max(std::abs(minimum()), std::abs(maximum())));
        setValue(steps * unit);
    } else {
        QDoubleSpinBox::stepBy(steps);
    }
    m_stepping = false;
}

QString NumberBox::stripped(const QString& text) const {
    QString t = text;
    if (!prefix().isEmpty() && t.startsWith(prefix())) t.remove(0, prefix().size());
    if (!suffix().isEmpty() && t.endsWith(suffix())) t.chop(suffix().size());
    return t.trimmed();
}

QString NumberBox::textFromValue(double value) const {
    return formatNumber(value);
}

double NumberBox::valueFromText(const QString& text) const {
    double v = 0;
    return parseNumber(stripped(text), v) ? v : value();
}

QValidator::State NumberBox::validate(QString& text, int& /*pos*/) const {
    const QString t = stripped(text);
    double v = 0;
    if (parseNumber(t, v))
        return v >= minimum() && v <= maximum() ? QValidator::Acceptable : QValidator::Intermediate;
    // On the way to a number: "", "-", "1.", "1e", "1e-".
    static const QRegularExpression partial(QStringLiteral(R"(^[+-]?(\d*\.?\d*)([eE][+-]?\d*)?$)"));
    return partial.match(t).hasMatch() ? QValidator::Intermediate : QValidator::Invalid;
}

void NumberBox::fixup(QString& text) const {
    double v = 0;
    if (!parseNumber(stripped(text), v)) v = value();
    text = prefix() + textFromValue(std::clamp(v, minimum(), maximum())) + suffix();
}

void StepSpinBox::stepBy(int steps) {
    m_stepping = true;
    QSpinBox::stepBy(steps);
    m_stepping = false;
}

}  // namespace hppm::ui
