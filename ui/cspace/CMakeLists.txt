# hppm_cspace_ui — C-space pictures: QCustomPlot drawing (CSpacePlot) of a hppm::scene CSpaceScene and the
# CSpaceView widget. hppm-cspace-png links it for `hppm cspace --png`.
add_library(hppm_cspace_ui STATIC
  CSpacePlot.cpp CSpacePlot.h
  CSpaceView.cpp CSpaceView.h
)
add_library(hppm::cspace_ui ALIAS hppm_cspace_ui)
target_include_directories(hppm_cspace_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hppm_cspace_ui PUBLIC hppm_core hppm_scene Qt6::Core Qt6::Gui Qt6::Widgets Qt6::Concurrent
                      QCustomPlotQt6::QCustomPlotQt6 PRIVATE hppm_warnings)
