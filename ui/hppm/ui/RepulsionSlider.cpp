#include "hppm/ui/RepulsionSlider.h"

#include <QSignalBlocker>
#include <QTimer>
#include <algorithm>

#include "hppm/ui/ParameterPanel.h"

namespace hppm::ui {

RepulsionSlider::RepulsionSlider(QWidget* parent)
    : QSlider(Qt::Horizontal, parent), m_edge(new QTimer(this)) {
    setSingleStep(1);  // 2.3 %
    setPageStep(10);   // a tenth of a decade
    centreOn(0);
    setToolTip(
        tr("Repulsion P, signed log scale, one decade either side of the value: drag for fine control, "
           "hold at an end to go further, or type any value in the box"));
    m_edge->setInterval(kEdgeMs);
    connect(m_edge, &QTimer::timeout, this, &RepulsionSlider::onEdgeTimer);
    connect(this, &QAbstractSlider::sliderPressed, m_edge, qOverload<>(&QTimer::start));
    connect(this, &QAbstractSlider::sliderReleased, this, [this] {
        m_edge->stop();
        showRepulsion(sliderToRepulsion(value()));
    });
    connect(this, &QAbstractSlider::actionTriggered, this,
            [this](int action) { m_step = action != SliderMove && action != SliderNoAction; });
    connect(this, &QAbstractSlider::valueChanged, this, [this](int v) {
        const bool step = std::exchange(m_step, false);
        emit edited(sliderToRepulsion(v), step && !isSliderDown());
    });
}

void RepulsionSlider::centreOn(int pos) {
    const QSignalBlocker b(this);
    const int lo = std::clamp(pos - kWindow, -1000, 1000 - 2 * kWindow);
    setRange(lo, lo + 2 * kWindow);
}

void RepulsionSlider::showRepulsion(double p) {
    const int pos = repulsionToSlider(p);
    const int margin = 2 * kWindow / 5;  // off the middle 60 %: re-centre
    if (pos < minimum() + margin || pos > maximum() - margin) centreOn(pos);
    const QSignalBlocker b(this);
    setValue(pos);
}

void RepulsionSlider::onEdgeTimer() {
    if (!isSliderDown()) return;
    const bool atMax = sliderPosition() >= maximum() - 1 && maximum() < 1000;
    const bool atMin = sliderPosition() <= minimum() + 1 && minimum() > -1000;
    if (!atMax && !atMin) return;
    const int lo = std::clamp(minimum() + (atMax ? kEdgeStep : -kEdgeStep), -1000, 1000 - 2 * kWindow);
    {
        const QSignalBlocker b(this);
        setRange(lo, lo + 2 * kWindow);
    }
    setSliderPosition(atMax ? maximum() : minimum());  // the handle stays under the mouse, at the end
}

}  // namespace hppm::ui
