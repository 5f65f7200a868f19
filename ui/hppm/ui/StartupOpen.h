#pragma once
// What the studio does when the scenario named on its command line cannot be opened.

#include <QString>

class QMessageBox;

namespace hppm::ui {

class MainWindow;

/// `hppm-studio FILE` where FILE could not be opened (`error` from MainWindow::openFile): the window keeps
/// the scenario it started with (the built-in Case 1), so the user must not be left thinking they edit
/// FILE. Says so in the status bar and, when `w` is visible, in a window-modal message box (non-blocking),
/// both naming the file and the reason and saying that FILE was neither opened nor changed. Returns the box
/// (nullptr when `w` is hidden). Headless runs print the error and exit 2 instead (app/studio/main.cpp).
QMessageBox* reportStartupOpenFailure(MainWindow& w, const QString& named, const QString& error);

}  // namespace hppm::ui
