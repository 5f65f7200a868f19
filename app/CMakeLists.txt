# What the hppm subcommands share beyond Cli.h: the progress line of the long commands.
add_library(hppm_cli_support STATIC cli/Progress.cpp cli/Progress.h)
target_include_directories(hppm_cli_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(hppm_cli_support PRIVATE hppm_warnings)
set_target_properties(hppm_cli_support PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)

# The hppm command-line tool: one file per subcommand under cli/, listed in cli/main.cpp.
add_executable(hppm
  cli/main.cpp cli/Cli.h
  cli/Plan.cpp cli/RunOptions.cpp cli/RunOptions.h cli/Settings.cpp
  cli/Verify.cpp
  cli/ListCat.cpp
  cli/CSpace.cpp cli/CSpacePng.h
  cli/Sim.cpp cli/Send.cpp cli/Export.cpp cli/RobotPath.cpp cli/RobotPath.h
  cli/BenchExec.cpp
  cli/Tune.cpp
  cli/Soak.cpp
  cli/SendPlan.cpp
  cli/SerialSoak.cpp
  cli/TuneSuite.cpp
  cli/TuneSuite.h
  cli/TuneSuiteReport.cpp
  cli/PlainChecks.cpp cli/PlainChecks.h
)
target_compile_definitions(hppm PRIVATE HPPM_VERSION="${PROJECT_VERSION}")
target_link_libraries(hppm PRIVATE hppm::io hppm::serial hppm::tune hppm::scene hppm_cli_support hppm_warnings)

# The desktop studio (only with the GUI).
if(HPPM_BUILD_GUI)
  qt_add_executable(hppm-studio studio/main.cpp)
  target_compile_definitions(hppm-studio PRIVATE HPPM_VERSION="${PROJECT_VERSION}")
  target_link_libraries(hppm-studio PRIVATE hppm::studio hppm_warnings)
endif()
# hppm-cspace-png: `hppm cspace` with the PNG, drawn with QCustomPlot like the studio's C-space dock (GUI
# builds only). hppm runs it for --png, so hppm itself links no Qt Widgets.
if(TARGET hppm_cspace_ui)
  add_executable(hppm-cspace-png cli/CSpacePng.cpp cli/CSpacePng.h cli/CSpace.cpp cli/BenchExec.cpp cli/Cli.h)
  target_compile_definitions(hppm-cspace-png PRIVATE HPPM_CSPACE_PNG)
  target_link_libraries(hppm-cspace-png PRIVATE hppm::io hppm::scene hppm::pictures hppm_cspace_ui hppm_cli_support
                        hppm_warnings)
  add_dependencies(hppm hppm-cspace-png)
endif()

# Heap accounting (replaces malloc/free) for measuring executables only: hppm-bench and allocation tests.
add_library(hppm_allochook OBJECT bench/AllocHook.cpp bench/AllocHook.h)
target_include_directories(hppm_allochook PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/bench)
target_link_libraries(hppm_allochook PRIVATE hppm_warnings)

target_link_libraries(hppm PRIVATE hppm::sampling)  # hppm tune-suite compares with OMPL RRTConnect

# hppm-bench: the benchmark (hppm bench execs it). Carries the allocation hook; --plot uses QCustomPlot.
add_executable(hppm-bench cli/BenchMain.cpp cli/Bench.cpp cli/BenchRun.cpp cli/BenchRun.h cli/BenchReport.cpp
  cli/BenchReport.h cli/BenchScenarios.cpp cli/BenchScenarios.h)
target_link_libraries(hppm-bench PRIVATE hppm::io hppm::sampling hppm::tune hppm_allochook hppm_cli_support hppm_warnings)
target_compile_definitions(hppm-bench PRIVATE HPPM_VERSION="${PROJECT_VERSION}")
if(HPPM_BUILD_GUI)
  target_sources(hppm-bench PRIVATE cli/ScalingPlot.cpp)
  target_compile_definitions(hppm-bench PRIVATE HPPM_BENCH_PLOT)
  target_link_libraries(hppm-bench PRIVATE hppm::pictures Qt6::Widgets Qt6::PrintSupport QCustomPlotQt6::QCustomPlotQt6)
else()
  target_sources(hppm-bench PRIVATE cli/ScalingPlotNone.cpp)
endif()
add_dependencies(hppm hppm-bench)
