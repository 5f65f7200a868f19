#pragma once
// Number fields that read and show numbers as people write them: "1e-7", "-3.1e-6", "0.25", "110" — six
// significant digits, no fixed decimals, no 7.8e-17 of round-off. Arrow keys, the buttons and the wheel step
// by a tenth of the value's decade (0.0002 -> 0.00021, 110 -> 120). isStepping() tells a step from a typed
// value, so that a run of steps can be one undo step.

#include <QDoubleSpinBox>
#include <QSpinBox>
#include <QString>

namespace hppm::ui {

/// `v` with `significant` significant digits, the shortest way: "1e-7", "-3.1e-6", "0.0002", "110", "1.5".
/// Values closer to 0 than `zeroBelow` (round-off of larger numbers beside them) are written "0".
QString formatNumber(double v, int significant = 6, double zeroBelow = 0);
/// An angle for a table cell: degrees with at most 3 decimals, radians with at most 5, no trailing zeros.
QString formatAngle(double radians, bool degrees);
/// Parses what a user typed: decimal or scientific ("1e-7", "-3.1E-6", " 2.5 "). False when it is not a
/// finite number.
bool parseNumber(const QString& text, double& out);

class NumberBox : public QDoubleSpinBox {
    Q_OBJECT
public:
    explicit NumberBox(QWidget* parent = nullptr);

    /// True while the value changes by a step (arrow, button, wheel, Page Up/Down), not by typing.
    bool isStepping() const { return m_stepping; }
    void stepBy(int steps) override;

protected:
    QString textFromValue(double value) const override;
    double valueFromText(const QString& text) const override;
    QValidator::State validate(QString& text, int& pos) const override;
    void fixup(QString& text) const override;

private:
    QString stripped(const QString& text) const;
    bool m_stepping = false;
};

/// QSpinBox that tells a step from a typed value (isStepping()), for undo merging.
class StepSpinBox : public QSpinBox {
    Q_OBJECT
public:
    using QSpinBox::QSpinBox;
    bool isStepping() const { return m_stepping; }
    void stepBy(int steps) override;

private:
    bool m_stepping = false;
};

}  // namespace hppm::ui
