# hppm_cspace_ui — C-space pictures: scene computation (CSpaceScene), QCustomPlot drawing (CSpacePlot) and the
# CSpaceView widget. The hppm CLI links it for `hppm cspace --png`.
add_library(hppm_cspace_ui STATIC
  CSpaceScene.cpp CSpaceScene.h
  CSpacePlot.cpp CSpacePlot.h
  CSpaceView.cpp CSpaceView.h
)
add_library(hppm::cspace_ui ALIAS hppm_cspace_ui)
target_include_directories(hppm_cspace_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hppm_cspace_ui PUBLIC hppm_core Qt6::Core Qt6::Gui Qt6::Widgets Qt6::Concurrent
                      QCustomPlotQt6::QCustomPlotQt6 PRIVATE hppm_warnings)
