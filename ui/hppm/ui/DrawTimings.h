#pragma once
// What the newest result on screen cost to show (the studio's benches read it): request -> path drawn, and
// the GUI-thread time of its parts.

#include <QtGlobal>

namespace hppm::ui {

struct DrawTimings {
    quint64 request = 0;   // the request whose result is on screen
    double latencyMs = 0;  // from that request to its path drawn (the workspace repainted)
    double drawMs = 0;     // GUI time drawing the path (until pathDrawn)
    double paintMs = 0;    // of which the workspace's repaint
    double finishMs = 0;   // GUI time of the plots and labels after pathDrawn (until planShown)
};

}  // namespace hppm::ui
