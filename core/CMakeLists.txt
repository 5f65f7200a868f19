# core/: the embeddable part of HPPM Studio (no Qt Widgets anywhere). One folder per concern, each a library
# target; dependencies run one way, from the bottom up:
#
#   model      arm, obstacles, scenario, IK                         Eigen, std
#   geometry   the validity seam and its parts, shapes, exact verifier              <- model
#   method     field kernel, homotopy, tracker, planner                          <- geometry
#   tools      C-space grids, scenario generator                                 <- method
#   robot      CataLyst-5 profile, joint mapping, protocol codec, simulator, RAPL-3, approach  <- method
#   io         scenario / path / report / profile files, built-ins, safe writes  <- method, robot (QtCore)
#   scene      what a C-space picture shows                                      <- tools, io (QtCore)
#   serial     transports, the robot link, sender, session, transfer workflow, pty  <- robot (QtCore, QtSerialPort)
#   sampling   OMPL planners with the exact checks                               <- geometry (OMPL)
#   tune       the auto-tuner and the suites                                     <- tools, sampling (CLP)
#   ompl       HPPM as an OMPL planner (in sampling/)                            <- sampling, method, tune
#
# hppm::core is model + geometry + method + tools: what a program that only plans links.
function(hppm_core_library name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(hppm_${name} STATIC ${L_SOURCES})
  add_library(hppm::${name} ALIAS hppm_${name})
  target_include_directories(hppm_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(hppm_${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE} hppm_warnings)
  if(HPPM_BUILD_PYTHON)
    # The Python module is a shared object that links these static libraries. No semantic interposition:
    # position-independent code that still inlines and calls its own functions directly, as without -fPIC.
    set_target_properties(hppm_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(hppm_${name} PRIVATE -fno-semantic-interposition)
  endif()
endfunction()

find_package(Threads REQUIRED)  # CSpace's computeGrid splits rows over std::thread workers

hppm_core_library(model PUBLIC Eigen3::Eigen SOURCES
  hppm/model/Arm.cpp hppm/model/Arm.h
  hppm/model/Obstacle.cpp hppm/model/Obstacle.h
  hppm/model/Shape.cpp hppm/model/Shape.h
  hppm/model/Scenario.cpp hppm/model/Scenario.h
  hppm/model/PlannerSettings.cpp hppm/model/PlannerSettings.h hppm/model/Issue.h
  hppm/model/Ik.cpp hppm/model/Ik.h
  hppm/model/Numeric.h hppm/model/SinCos.h
)
hppm_core_library(geometry PUBLIC hppm_model SOURCES
  hppm/geometry/Constraint.h hppm/geometry/PairBounds.h hppm/geometry/Shapes.h
  hppm/geometry/JointLimits.cpp hppm/geometry/JointLimits.h
  hppm/geometry/SelfCollision.cpp hppm/geometry/SelfCollision.h
  hppm/geometry/ObstacleConstraint.cpp hppm/geometry/ObstacleConstraint.h
  hppm/geometry/Verifier.cpp hppm/geometry/Verifier.h
  hppm/geometry/VerifierPasses.cpp hppm/geometry/VerifierPasses.h
  hppm/geometry/Validity.cpp hppm/geometry/Validity.h
  hppm/geometry/TipGoal.cpp hppm/geometry/TipGoal.h
)
hppm_core_library(method PUBLIC hppm_geometry SOURCES
  hppm/method/Field.cpp hppm/method/Field.h hppm/method/FieldFloor.h
  hppm/method/Homotopy.cpp hppm/method/Homotopy.h
  hppm/method/Tracker.cpp hppm/method/Tracker.h
  hppm/method/Planner.cpp hppm/method/Planner.h
)
hppm_core_library(tools PUBLIC hppm_method Threads::Threads SOURCES
  hppm/tools/CSpace.cpp hppm/tools/CSpace.h
  hppm/tools/ScenarioGen.cpp hppm/tools/ScenarioGen.h
)
add_library(hppm_core INTERFACE)
add_library(hppm::core ALIAS hppm_core)
target_link_libraries(hppm_core INTERFACE hppm_tools)

hppm_core_library(robot PUBLIC hppm_method SOURCES
  hppm/robot/RobotProfile.cpp hppm/robot/RobotProfile.h
  hppm/robot/JointPath.cpp hppm/robot/JointPath.h
  hppm/robot/PathTiming.cpp hppm/robot/PathTiming.h
  hppm/robot/Protocol.cpp hppm/robot/Protocol.h
  hppm/robot/SimRobot.cpp hppm/robot/SimRobot.h
  hppm/robot/Rapl3.cpp hppm/robot/Rapl3.h
  hppm/robot/Approach.cpp hppm/robot/Approach.h
)
foreach(t model geometry method tools robot)
  set_target_properties(hppm_${t} PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)
endforeach()

hppm_core_library(io PUBLIC hppm_method hppm_robot Qt6::Core SOURCES
  hppm/io/ScenarioJson.cpp hppm/io/ScenarioJsonWrite.cpp hppm/io/ScenarioJson.h
  hppm/io/PathCsv.cpp hppm/io/PathCsv.h hppm/io/Shortest.h
  hppm/io/Report.cpp hppm/io/Report.h
  hppm/io/ProfileJson.cpp hppm/io/ProfileJson.h
  hppm/io/Builtins.cpp hppm/io/Builtins.h
  hppm/io/SafeWrite.cpp hppm/io/SafeWrite.h hppm/io/AppendFile.h
  hppm/io/Save.cpp hppm/io/Save.h
  hppm/io/BenchmarkLog.cpp hppm/io/BenchmarkLog.h
)
# The built-in scenarios travel inside every binary that links hppm::io (":/scenarios/case1.json").
file(GLOB HPPM_BUILTIN_SCENARIOS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/resources/scenarios/*.json)
qt_add_resources(hppm_io "hppm_builtin_scenarios" PREFIX "/" BASE ${PROJECT_SOURCE_DIR}/resources
                 FILES ${HPPM_BUILTIN_SCENARIOS})

hppm_core_library(scene PUBLIC hppm_tools Qt6::Core PRIVATE hppm_io SOURCES
  hppm/scene/CSpaceScene.cpp hppm/scene/CSpaceScene.h)
set_target_properties(hppm_scene PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)

find_package(Qt6 6.4 REQUIRED COMPONENTS SerialPort)
find_package(Qt6 6.4 REQUIRED COMPONENTS Concurrent)
hppm_core_library(serial PUBLIC hppm_robot Qt6::Core Qt6::SerialPort PRIVATE Qt6::Concurrent SOURCES
  hppm/serial/Transport.h
  hppm/serial/SimSession.cpp hppm/serial/SimSession.h
  hppm/serial/SimTransport.cpp hppm/serial/SimTransport.h
  hppm/serial/SerialTransport.cpp hppm/serial/SerialTransport.h
  hppm/serial/RobotLink.cpp hppm/serial/RobotLink.h
  hppm/serial/Sender.cpp hppm/serial/Sender.h
  hppm/serial/RobotSession.cpp hppm/serial/RobotSession.h
  hppm/serial/TransferWorkflow.cpp hppm/serial/TransferWorkflow.h
  hppm/serial/PtyServer.cpp hppm/serial/PtyServer.h
)

# hppm::sampling — sampling planners (OMPL) with the exact validity and motion checks: the benchmark's
# baselines and the auto-tuner's guide paths. Without OMPL (-DHPPM_WITH_OMPL=OFF, or the sanitizer build, since
# Debian's OMPL is not built with ASan) a stub offers none. Only libompl itself is linked: OMPL_LIBRARIES also
# lists Boost development libraries that libompl.so already pulls in at run time and that need not be installed.
hppm_core_library(sampling PUBLIC hppm_geometry SOURCES hppm/sampling/Sampling.h hppm/sampling/Sampling.cpp)
if(HPPM_WITH_OMPL AND NOT HPPM_SANITIZE)
  find_package(ompl REQUIRED)
  find_library(HPPM_OMPL_LIBRARY NAMES ompl HINTS ${OMPL_LIBRARY_DIRS} REQUIRED)
  # OmplChain.h (the chain as an OMPL problem) is public, so OMPL's headers are too.
  target_sources(hppm_sampling PRIVATE hppm/sampling/SamplingOmpl.cpp hppm/sampling/OmplChain.cpp
                 hppm/sampling/OmplChain.h)
  target_include_directories(hppm_sampling SYSTEM PUBLIC ${OMPL_INCLUDE_DIR})
  target_link_libraries(hppm_sampling PUBLIC ${HPPM_OMPL_LIBRARY})
  message(STATUS "hppm::sampling: OMPL ${OMPL_VERSION}")
else()
  target_sources(hppm_sampling PRIVATE hppm/sampling/SamplingNone.cpp)
  message(STATUS "hppm::sampling: built without OMPL (no baselines, no guide paths for the tuner)")
endif()
set_target_properties(hppm_sampling PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)

# hppm::tune — the auto-tuner (plane search, LP fit of the repulsion values). The LP solver (COIN-OR CLP) sits
# behind tune/LinearProgram.h so it can be swapped.
find_path(CLP_INCLUDE_DIR coin/ClpSimplex.hpp REQUIRED)
find_library(CLP_LIBRARY Clp REQUIRED)
find_library(COINUTILS_LIBRARY CoinUtils REQUIRED)
hppm_core_library(tune PUBLIC hppm_tools hppm_sampling PRIVATE hppm_robot ${CLP_LIBRARY} ${COINUTILS_LIBRARY} SOURCES
  hppm/tune/TuneOptions.h hppm/tune/AutoTune.h hppm/tune/Pipeline.h
  hppm/tune/Raster.cpp hppm/tune/Raster.h
  hppm/tune/Channel.cpp
  hppm/tune/RepulsionLp.cpp
  hppm/tune/PlaneFit.cpp hppm/tune/LanePool.cpp hppm/tune/LanePool.h
  hppm/tune/PlaneSearch.cpp
  hppm/tune/GuideJob.cpp hppm/tune/GuideJob.h
  hppm/tune/Split.cpp
  hppm/tune/AutoTune.cpp
  hppm/tune/Guide.cpp hppm/tune/Guide.h
  hppm/tune/Suite.cpp hppm/tune/Suite.h
  hppm/tune/LinearProgram.h hppm/tune/ClpSolver.cpp
)
target_include_directories(hppm_tune SYSTEM PRIVATE ${CLP_INCLUDE_DIR})
set_target_properties(hppm_tune PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)

# hppm::ompl — HPPM as an OMPL planner (hppm/sampling/HppmPlanner.h: an ompl::base::Planner on the chain space
# of OmplChain.h), for ompl::tools::Benchmark and OMPL users. Only with OMPL.
if(TARGET hppm_sampling AND HPPM_WITH_OMPL AND NOT HPPM_SANITIZE)
  hppm_core_library(ompl PUBLIC hppm_sampling hppm_method PRIVATE hppm_tune SOURCES
    hppm/sampling/HppmPlanner.cpp hppm/sampling/HppmPlanner.h)
  set_target_properties(hppm_ompl PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)
endif()
