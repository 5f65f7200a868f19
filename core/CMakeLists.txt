# hppm::core — the numerical core: Eigen and the standard library only, so it can be embedded anywhere.
add_library(hppm_core STATIC
  hppm/Arm.cpp hppm/Arm.h
  hppm/Obstacle.cpp hppm/Obstacle.h
  hppm/Scenario.cpp hppm/Scenario.h
  hppm/Homotopy.cpp hppm/Homotopy.h hppm/SinCos.h hppm/Numeric.h
  hppm/Tracker.cpp hppm/Tracker.h
  hppm/Verifier.cpp hppm/Verifier.h
  hppm/CollisionChecker.cpp hppm/CollisionChecker.h hppm/PairBounds.h
  hppm/Planner.cpp hppm/Planner.h
  hppm/CSpace.cpp hppm/CSpace.h
  hppm/ScenarioGen.cpp hppm/ScenarioGen.h
)
add_library(hppm::core ALIAS hppm_core)
target_include_directories(hppm_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(Threads REQUIRED)  # CSpace's computeGrid splits rows over std::thread workers
target_link_libraries(hppm_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE hppm_warnings)
set_target_properties(hppm_core PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)

# hppm::io — file formats (scenario JSON, path CSV, report JSON, built-in scenarios); QtCore only.
add_library(hppm_io STATIC
  hppm/io/ScenarioJson.cpp hppm/io/ScenarioJson.h
  hppm/io/PathCsv.cpp hppm/io/PathCsv.h
  hppm/io/Report.cpp hppm/io/Report.h
  hppm/io/Builtins.cpp hppm/io/Builtins.h
)
add_library(hppm::io ALIAS hppm_io)
target_include_directories(hppm_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hppm_io PUBLIC hppm_core Qt6::Core PRIVATE hppm_warnings)

# The built-in scenarios travel inside every binary that links hppm::io (":/scenarios/case1.json").
file(GLOB HPPM_BUILTIN_SCENARIOS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/resources/scenarios/*.json)
qt_add_resources(hppm_io "hppm_builtin_scenarios" PREFIX "/" BASE ${PROJECT_SOURCE_DIR}/resources
                 FILES ${HPPM_BUILTIN_SCENARIOS})
add_subdirectory(hppm/robot)

# hppm::tune — the auto-tuner (plane search, LP fit of the repulsion values). The LP solver (GLPK) sits
# behind tune/LinearProgram.h so it can be swapped.
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)
add_library(hppm_tune STATIC
  hppm/tune/AutoTune.cpp hppm/tune/AutoTune.h
  hppm/tune/Suite.cpp hppm/tune/Suite.h
  hppm/tune/LinearProgram.h hppm/tune/GlpkSolver.cpp
)
add_library(hppm::tune ALIAS hppm_tune)
target_include_directories(hppm_tune PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${GLPK_INCLUDE_DIR})
target_link_libraries(hppm_tune PUBLIC hppm_core PRIVATE ${GLPK_LIBRARY} hppm_warnings)
set_target_properties(hppm_tune PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)
