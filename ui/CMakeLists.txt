# hppm::pictures — PNG / PDF / SVG drawn in memory and written with the one safe-write routine (QtGui +
# QtSvg, no Widgets), for the studio and the command-line drawers alike.
add_library(hppm_pictures STATIC hppm/ui/PictureSave.cpp hppm/ui/PictureSave.h)
add_library(hppm::pictures ALIAS hppm_pictures)
target_include_directories(hppm_pictures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hppm_pictures PUBLIC hppm::io Qt6::Gui Qt6::Svg PRIVATE hppm_warnings)

# hppm::widgets — controls every dock uses: number fields that read and show 1e-7, and the wheel guard
# (scrolling a dock never changes the value under the pointer). Qt Widgets only.
add_library(hppm_widgets STATIC
  hppm/ui/widgets/NumberBox.cpp hppm/ui/widgets/NumberBox.h
  hppm/ui/widgets/WheelGuard.cpp hppm/ui/widgets/WheelGuard.h
)
add_library(hppm::widgets ALIAS hppm_widgets)
target_include_directories(hppm_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hppm_widgets PUBLIC Qt6::Widgets PRIVATE hppm_warnings)
set_target_properties(hppm_widgets PROPERTIES AUTOMOC ON)

# hppm::ui — the Qt Widgets studio: document model with undo, worker re-planning, views, plots, main window.
add_library(hppm_ui STATIC
  hppm/ui/ScenarioDocument.cpp hppm/ui/ScenarioDocument.h
  hppm/ui/PlanController.cpp hppm/ui/PlanController.h
  hppm/ui/Animation.cpp hppm/ui/Animation.h hppm/ui/RowTimer.h
  hppm/ui/WorkspaceView.cpp hppm/ui/WorkspacePaint.cpp hppm/ui/WorkspaceEdit.cpp hppm/ui/WorkspaceView.h
  hppm/ui/WorkspaceStyle.h
  hppm/ui/ParameterPanel.cpp hppm/ui/ParameterPanel.h
  hppm/ui/RepulsionSlider.cpp hppm/ui/RepulsionSlider.h
  hppm/ui/RepulsionTable.cpp hppm/ui/RepulsionTable.h
  hppm/ui/PropertyPanel.cpp hppm/ui/PropertyPanel.h
  hppm/ui/PlotPanel.cpp hppm/ui/PlotPanel.h
  hppm/ui/MainWindow.cpp hppm/ui/MainWindowMenus.cpp hppm/ui/MainWindowFiles.cpp hppm/ui/MainWindow.h
  hppm/ui/PlanHistory.cpp hppm/ui/PlanHistory.h hppm/ui/DrawTimings.h
  hppm/ui/ResultText.cpp hppm/ui/ResultText.h
  hppm/ui/GuideWindow.cpp hppm/ui/GuideWindow.h
  hppm/ui/PlanExplain.cpp hppm/ui/PlanExplain.h
  hppm/ui/RecoveryStore.cpp hppm/ui/RecoveryStore.h
  hppm/ui/Autosave.cpp hppm/ui/Autosave.h
  hppm/ui/StartupOpen.cpp hppm/ui/StartupOpen.h
)
add_library(hppm::ui ALIAS hppm_ui)
target_include_directories(hppm_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hppm_ui PUBLIC hppm::io hppm::pictures hppm::widgets Qt6::Widgets Qt6::Concurrent Qt6::Svg Qt6::PrintSupport
                      QCustomPlotQt6::QCustomPlotQt6 PRIVATE hppm_warnings)
set_target_properties(hppm_ui PROPERTIES AUTOMOC ON)
# Help > User guide: the guides travel in the binary; their pictures are read from the source tree's docs/.
# All of docs/*.md, so that the guides' links between each other work.
set(HPPM_GUIDE_PAGES studio robot autotune cspace scenario-format reliability bench)
list(TRANSFORM HPPM_GUIDE_PAGES PREPEND ${PROJECT_SOURCE_DIR}/docs/)
list(TRANSFORM HPPM_GUIDE_PAGES APPEND .md)
qt_add_resources(hppm_ui "hppm_guide" PREFIX "/guide" BASE ${PROJECT_SOURCE_DIR}/docs FILES ${HPPM_GUIDE_PAGES})
target_compile_definitions(hppm_ui PRIVATE HPPM_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")

# hppm_cspace_ui — C-space pictures: QCustomPlot drawing (CSpacePlot) of a hppm::scene CSpaceScene and the
# CSpaceView widget. hppm-cspace-png links it for `hppm cspace --png`.
add_library(hppm_cspace_ui STATIC
  hppm/ui/cspace/CSpacePlot.cpp hppm/ui/cspace/CSpacePlot.h
  hppm/ui/cspace/CSpaceView.cpp hppm/ui/cspace/CSpaceView.h
)
add_library(hppm::cspace_ui ALIAS hppm_cspace_ui)
target_include_directories(hppm_cspace_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hppm_cspace_ui PUBLIC hppm::core hppm::scene Qt6::Core Qt6::Gui Qt6::Widgets Qt6::Concurrent
                      QCustomPlotQt6::QCustomPlotQt6 PRIVATE hppm_warnings)
set_target_properties(hppm_cspace_ui PROPERTIES AUTOMOC ON)

# hppm_robot_ui — the robot dock (SerialPanel) for the studio; the link itself lives in hppm::serial.
add_library(hppm_robot_ui STATIC hppm/ui/robot/SerialPanel.cpp hppm/ui/robot/SerialPanelUi.cpp
            hppm/ui/robot/SerialPanel.h)
add_library(hppm::robot_ui ALIAS hppm_robot_ui)
target_include_directories(hppm_robot_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hppm_robot_ui PUBLIC hppm::serial hppm::io hppm::widgets Qt6::Widgets PRIVATE hppm_warnings)
set_target_properties(hppm_robot_ui PROPERTIES AUTOMOC ON)

# hppm_tune_ui — the studio's Auto-tune: worker-thread runner (TuneController), progress dialog, and the
# action that applies the tuned scenario as one undoable edit (StudioTuner).
add_library(hppm_tune_ui STATIC
  hppm/ui/tune/TuneController.cpp hppm/ui/tune/TuneController.h
  hppm/ui/tune/AutoTuneDialog.cpp hppm/ui/tune/AutoTuneDialog.h
  hppm/ui/tune/StudioTuner.cpp hppm/ui/tune/StudioTuner.h
  hppm/ui/tune/Retuner.cpp hppm/ui/tune/Retuner.h
  hppm/ui/tune/RetuneBench.cpp hppm/ui/tune/RetuneBench.h
)
add_library(hppm::tune_ui ALIAS hppm_tune_ui)
target_include_directories(hppm_tune_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hppm_tune_ui PUBLIC hppm::ui hppm_cspace_ui hppm::tune PRIVATE hppm_warnings)
set_target_properties(hppm_tune_ui PROPERTIES AUTOMOC ON)

# hppm_studio — the assembled studio: main window (hppm::ui) plus the docks of the other UI targets.
add_library(hppm_studio STATIC hppm/ui/studio/StudioPanels.cpp hppm/ui/studio/StudioPanels.h)
add_library(hppm::studio ALIAS hppm_studio)
target_include_directories(hppm_studio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hppm_studio PUBLIC hppm::ui hppm_cspace_ui hppm_robot_ui hppm_tune_ui PRIVATE hppm_warnings)
set_target_properties(hppm_studio PROPERTIES AUTOMOC ON)
