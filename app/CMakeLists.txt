# The hppm command-line tool: one file per subcommand under cli/, listed in cli/main.cpp.
add_executable(hppm
  cli/main.cpp cli/Cli.h
  cli/Plan.cpp
  cli/Verify.cpp
  cli/ListCat.cpp
  cli/CSpace.cpp
  cli/Sim.cpp cli/Send.cpp cli/Export.cpp cli/RobotPath.cpp cli/RobotPath.h
)
target_compile_definitions(hppm PRIVATE HPPM_VERSION="${PROJECT_VERSION}")
target_link_libraries(hppm PRIVATE hppm::io hppm::robot hppm_warnings)

# The desktop studio (only with the GUI).
if(HPPM_BUILD_GUI)
  qt_add_executable(hppm-studio studio/main.cpp)
  target_compile_definitions(hppm-studio PRIVATE HPPM_VERSION="${PROJECT_VERSION}")
  target_link_libraries(hppm-studio PRIVATE hppm::studio hppm_warnings)
endif()
if(TARGET hppm_cspace_ui)  # hppm cspace draws with QCustomPlot (GUI builds only)
  target_link_libraries(hppm PRIVATE hppm_cspace_ui)
  target_compile_definitions(hppm PRIVATE HPPM_WITH_CSPACE_PLOT)
endif()
