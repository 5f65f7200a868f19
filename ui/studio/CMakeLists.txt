# hppm_studio — the assembled studio: main window (hppm::ui) plus the docks of the other UI targets.
add_library(hppm_studio STATIC StudioPanels.cpp StudioPanels.h)
add_library(hppm::studio ALIAS hppm_studio)
target_include_directories(hppm_studio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hppm_studio PUBLIC hppm::ui hppm_cspace_ui hppm_robot_ui hppm_tune_ui PRIVATE hppm_warnings)
