#pragma once
// hppm-studio --bench-retune N [SCENARIO]: N edits that each move one obstacle by 5 % of its size; an edit
// that breaks the plan is re-tuned incrementally (Retuner), and the time from the edit to the re-tuned,
// verified path drawn is the figure (docs/autotune.md).

namespace hppm::ui {

class MainWindow;
class StudioTuner;

/// Runs the bench in the application's event loop and prints its table; the exit code (0 = it ran).
int benchRetune(MainWindow& w, StudioTuner& tuner, int n);

}  // namespace hppm::ui
