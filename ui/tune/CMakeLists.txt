# hppm_tune_ui — the studio's Auto-tune: worker-thread runner (TuneController), progress dialog, and the
# action that applies the tuned scenario as one undoable edit (StudioTuner).
add_library(hppm_tune_ui STATIC
  TuneController.cpp TuneController.h
  AutoTuneDialog.cpp AutoTuneDialog.h
  StudioTuner.cpp StudioTuner.h
)
add_library(hppm::tune_ui ALIAS hppm_tune_ui)
target_include_directories(hppm_tune_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hppm_tune_ui PUBLIC hppm::ui hppm_cspace_ui hppm::tune PRIVATE hppm_warnings)
set_target_properties(hppm_tune_ui PROPERTIES AUTOMOC ON)
