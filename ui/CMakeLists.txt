# hppm::pictures — PNG / PDF / SVG drawn in memory and written with the one safe-write routine (QtGui +
# QtSvg, no Widgets), for the studio and the command-line drawers alike.
add_library(hppm_pictures STATIC hppm/ui/PictureSave.cpp hppm/ui/PictureSave.h)
add_library(hppm::pictures ALIAS hppm_pictures)
target_include_directories(hppm_pictures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hppm_pictures PUBLIC hppm::io Qt6::Gui Qt6::Svg PRIVATE hppm_warnings)

# hppm::ui — the Qt Widgets studio: document model with undo, worker re-planning, views, plots, main window.
add_library(hppm_ui STATIC
  hppm/ui/ScenarioDocument.cpp hppm/ui/ScenarioDocument.h
  hppm/ui/PlanController.cpp hppm/ui/PlanController.h
  hppm/ui/Animation.cpp hppm/ui/Animation.h hppm/ui/RowTimer.h
  hppm/ui/WorkspaceView.cpp hppm/ui/WorkspaceView.h
  hppm/ui/ParameterPanel.cpp hppm/ui/ParameterPanel.h
  hppm/ui/PropertyPanel.cpp hppm/ui/PropertyPanel.h
  hppm/ui/PlotPanel.cpp hppm/ui/PlotPanel.h
  hppm/ui/MainWindow.cpp hppm/ui/MainWindow.h
  hppm/ui/PlanExplain.cpp hppm/ui/PlanExplain.h
  hppm/ui/RecoveryStore.cpp hppm/ui/RecoveryStore.h
  hppm/ui/Autosave.cpp hppm/ui/Autosave.h
)
add_library(hppm::ui ALIAS hppm_ui)
target_include_directories(hppm_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hppm_ui PUBLIC hppm::io hppm::pictures Qt6::Widgets Qt6::Concurrent Qt6::Svg Qt6::PrintSupport
                      QCustomPlotQt6::QCustomPlotQt6 PRIVATE hppm_warnings)
set_target_properties(hppm_ui PROPERTIES AUTOMOC ON)
