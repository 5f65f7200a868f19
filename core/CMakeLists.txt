# hppm::core — the numerical core: Eigen and the standard library only, so it can be embedded anywhere.
add_library(hppm_core STATIC
  hppm/Arm.cpp hppm/Arm.h
  hppm/Obstacle.cpp hppm/Obstacle.h
  hppm/Scenario.cpp hppm/Scenario.h
  hppm/Field.cpp hppm/Field.h hppm/Homotopy.cpp hppm/Homotopy.h hppm/SinCos.h hppm/Numeric.h
  hppm/Tracker.cpp hppm/Tracker.h
  hppm/Verifier.cpp hppm/Verifier.h
  hppm/CollisionChecker.cpp hppm/CollisionChecker.h hppm/PairBounds.h
  hppm/Planner.cpp hppm/Planner.h
  hppm/CSpace.cpp hppm/CSpace.h
  hppm/ScenarioGen.cpp hppm/ScenarioGen.h
  hppm/Ik.cpp hppm/Ik.h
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
  hppm/io/SafeWrite.cpp hppm/io/SafeWrite.h
  hppm/io/Save.cpp hppm/io/Save.h
)
add_library(hppm::io ALIAS hppm_io)
target_include_directories(hppm_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hppm_io PUBLIC hppm_core Qt6::Core PRIVATE hppm_warnings)

# The built-in scenarios travel inside every binary that links hppm::io (":/scenarios/case1.json").
file(GLOB HPPM_BUILTIN_SCENARIOS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/resources/scenarios/*.json)
qt_add_resources(hppm_io "hppm_builtin_scenarios" PREFIX "/" BASE ${PROJECT_SOURCE_DIR}/resources
                 FILES ${HPPM_BUILTIN_SCENARIOS})
add_subdirectory(hppm/robot)

# hppm::scene — what a C-space picture shows (CSpaceScene: grid layers, zero set, path, markers, labels) as
# plain data, computed on any thread; QtCore only, so the hppm CLI and the studio's views share it.
add_library(hppm_scene STATIC hppm/scene/CSpaceScene.cpp hppm/scene/CSpaceScene.h)
add_library(hppm::scene ALIAS hppm_scene)
target_include_directories(hppm_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hppm_scene PUBLIC hppm_core Qt6::Core PRIVATE hppm_io hppm_warnings)
set_target_properties(hppm_scene PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)

# hppm::sampling — sampling planners (OMPL) with the exact validity and motion checks: the benchmark's
# baselines and the auto-tuner's guide paths. Without OMPL (-DHPPM_WITH_OMPL=OFF, or the sanitizer build, since
# Debian's OMPL is not built with ASan) a stub offers none. Only libompl itself is linked: OMPL_LIBRARIES also
# lists Boost development libraries that libompl.so already pulls in at run time and that need not be installed.
add_library(hppm_sampling STATIC hppm/sampling/Sampling.h hppm/sampling/Sampling.cpp)
add_library(hppm::sampling ALIAS hppm_sampling)
if(HPPM_WITH_OMPL AND NOT HPPM_SANITIZE)
  find_package(ompl REQUIRED)
  find_library(HPPM_OMPL_LIBRARY NAMES ompl HINTS ${OMPL_LIBRARY_DIRS} REQUIRED)
  target_sources(hppm_sampling PRIVATE hppm/sampling/SamplingOmpl.cpp)
  target_include_directories(hppm_sampling SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
  target_link_libraries(hppm_sampling PRIVATE ${HPPM_OMPL_LIBRARY})
  message(STATUS "hppm::sampling: OMPL ${OMPL_VERSION}")
else()
  target_sources(hppm_sampling PRIVATE hppm/sampling/SamplingNone.cpp)
  message(STATUS "hppm::sampling: built without OMPL (no baselines, no guide paths for the tuner)")
endif()
target_include_directories(hppm_sampling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hppm_sampling PUBLIC hppm_core PRIVATE hppm_warnings)
set_target_properties(hppm_sampling PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)

# hppm::tune — the auto-tuner (plane search, LP fit of the repulsion values). The LP solver (GLPK) sits
# behind tune/LinearProgram.h so it can be swapped.
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)
add_library(hppm_tune STATIC
  hppm/tune/AutoTune.cpp hppm/tune/AutoTune.h
  hppm/tune/Guide.cpp hppm/tune/Guide.h
  hppm/tune/Suite.cpp hppm/tune/Suite.h
  hppm/tune/LinearProgram.h hppm/tune/GlpkSolver.cpp
)
add_library(hppm::tune ALIAS hppm_tune)
target_include_directories(hppm_tune PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${GLPK_INCLUDE_DIR})
target_link_libraries(hppm_tune PUBLIC hppm_core hppm_sampling PRIVATE ${GLPK_LIBRARY} hppm_warnings)
set_target_properties(hppm_tune PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)
