#pragma once
// The repulsion P's slider: a window of the signed logarithmic scale (repulsionToSlider) one decade either
// side of the value, so a drag is fine control (30 px change P by a factor of about 2, not 200). Holding the
// handle at an end moves the window on (a quarter decade every 60 ms) to go further; on release, and when P
// is changed elsewhere, the window re-centres once the value is off its middle. Its positions stay those of
// the whole scale (-1000 .. 1000), so value() is repulsionToSlider(P).

#include <QSlider>

class QTimer;

namespace hppm::ui {

class RepulsionSlider : public QSlider {
    Q_OBJECT
public:
    /// Ticks either side of the value: one decade (repulsionToSlider has 99.9 ticks a decade).
    static constexpr int kWindow = 100;
    /// How far the window moves while the handle is held at an end, ticks per kEdgeMs.
    static constexpr int kEdgeStep = 25;
    static constexpr int kEdgeMs = 60;

    explicit RepulsionSlider(QWidget* parent = nullptr);

    /// Shows P without emitting edited() (the window re-centres when P is off its middle 60 %).
    void showRepulsion(double p);
    /// Centres the window on scale position `pos`.
    void centreOn(int pos);

signals:
    /// The user changed P: by a drag (isSliderDown()), or by a step (arrow keys, Page Up/Down, the wheel)
    /// when `step` is true.
    void edited(double p, bool step);

private:
    void onEdgeTimer();
    QTimer* m_edge;
    bool m_step = false;  // the value change under way comes from a step action
};

}  // namespace hppm::ui
