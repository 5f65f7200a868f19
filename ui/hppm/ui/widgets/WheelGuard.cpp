#include "hppm/ui/widgets/WheelGuard.h"

#include <QAbstractScrollArea>
#include <QAbstractSlider>
#include <QAbstractSpinBox>
#include <QApplication>
#include <QComboBox>
#include <QScrollBar>
#include <QWheelEvent>

namespace hppm::ui {

namespace {
constexpr const char* kProperty = "hppmWheelPolicy";

// A control whose value the wheel would change (a scroll bar only scrolls).
bool isValueControl(const QObject* o) {
    if (qobject_cast<const QScrollBar*>(o)) return false;
    return qobject_cast<const QAbstractSpinBox*>(o) || qobject_cast<const QAbstractSlider*>(o) ||
           qobject_cast<const QComboBox*>(o);
}

class Guard : public QObject {
public:
    using QObject::QObject;

protected:
    bool eventFilter(QObject* o, QEvent* e) override {
        if (e->type() == QEvent::Polish && isValueControl(o)) {
            auto* w = static_cast<QWidget*>(o);
            // The wheel must not give them the focus (Qt::WheelFocus would, before any filter runs).
            if (wheelPolicy(w) != WheelPolicy::Free && (w->focusPolicy() & Qt::WheelFocus) == Qt::WheelFocus)
                w->setFocusPolicy(Qt::StrongFocus);
            return false;
        }
        if (e->type() != QEvent::Wheel || !isValueControl(o)) return false;
        auto* w = static_cast<QWidget*>(o);
        const WheelPolicy p = wheelPolicy(w);
        if (p == WheelPolicy::Free || (p == WheelPolicy::FocusOnly && w->hasFocus())) return false;
        // To the scroll area around it, as if the control were not there.
        for (QWidget* up = w->parentWidget(); up; up = up->parentWidget()) {
            if (auto* area = qobject_cast<QAbstractScrollArea*>(up)) {
                auto* we = static_cast<QWheelEvent*>(e);
                QScrollBar* bar = we->angleDelta().x() != 0 && we->angleDelta().y() == 0
                                      ? area->horizontalScrollBar()
                                      : area->verticalScrollBar();
                if (bar && bar->isVisible()) QCoreApplication::sendEvent(bar, e);
                break;
            }
        }
        return true;  // never to the control
    }
};
}  // namespace

void setWheelPolicy(QWidget* root, WheelPolicy policy) {
    static Guard* guard = nullptr;
    if (!guard) {
        guard = new Guard(qApp);
        qApp->installEventFilter(guard);
    }
    root->setProperty(kProperty, static_cast<int>(policy));
    // Controls polished already keep the wheel focus Qt gave them: take it now.
    if (policy == WheelPolicy::Free) return;
    for (QWidget* w : root->findChildren<QWidget*>()) {
        if (isValueControl(w) && (w->focusPolicy() & Qt::WheelFocus) == Qt::WheelFocus &&
            wheelPolicy(w) != WheelPolicy::Free)
            w->setFocusPolicy(Qt::StrongFocus);
    }
}

WheelPolicy wheelPolicy(const QWidget* w) {
    for (const QWidget* up = w; up; up = up->parentWidget()) {
        const QVariant v = up->property(kProperty);
        if (v.isValid()) return static_cast<WheelPolicy>(v.toInt());
    }
    return WheelPolicy::Free;
}

}  // namespace hppm::ui
