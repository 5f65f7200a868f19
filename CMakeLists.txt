cmake_minimum_required(VERSION 3.25)
project(hppm-studio VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Collision-free path planning for planar arms by homotopy continuation (HPPM-PRA)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HPPM_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(HPPM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HPPM_BUILD_TESTS "Build the test suite" ON)
option(HPPM_BUILD_GUI "Build the Qt Widgets studio (hppm-studio)" ON)
option(HPPM_WITH_OMPL "Sampling planners (OMPL): the bench baselines and the tuner's guide paths" ON)
option(HPPM_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only; the fuzz preset)" OFF)
# The Python module (python/): on by default when pybind11 and the Python 3 headers are found. Not in
# sanitizer builds: an ASan-instrumented extension needs the ASan runtime preloaded into python3.
if(NOT HPPM_SANITIZE AND NOT HPPM_FUZZ)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)  # the system Python that users and CI have, not a PATH shim
  endif()
  find_package(Python3 3.9 COMPONENTS Interpreter Development.Module QUIET)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(pybind11_FOUND AND Python3_FOUND)
  set(HPPM_PYTHON_DEFAULT ON)
else()
  set(HPPM_PYTHON_DEFAULT OFF)
endif()
option(HPPM_BUILD_PYTHON "Build the hppm Python module (pybind11; python/)" ${HPPM_PYTHON_DEFAULT})
if(HPPM_BUILD_PYTHON AND NOT (pybind11_FOUND AND Python3_FOUND))
  message(FATAL_ERROR "HPPM_BUILD_PYTHON needs pybind11 and the Python 3 headers (Debian: pybind11-dev python3-dev)")
endif()

# Warnings for our own targets only (never for Qt or Eigen headers, which are included as system headers).
add_library(hppm_warnings INTERFACE)
target_compile_options(hppm_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                       -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wnull-dereference
                       $<$<BOOL:${HPPM_WERROR}>:-Werror>)
if(HPPM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # ASan owns malloc: the benchmark's allocation hook stands down, and tests that need it skip.
  add_compile_definitions(HPPM_SANITIZED=1)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HPPM_FUZZ)
  # Coverage instrumentation for everything the fuzz targets reach; the targets add -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Qt6 6.4 REQUIRED COMPONENTS Core)
if(HPPM_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Gui Widgets SerialPort Concurrent Svg PrintSupport)
  find_package(QCustomPlotQt6 REQUIRED)
endif()
qt_standard_project_setup()

add_subdirectory(core)
if(HPPM_BUILD_GUI)
  add_subdirectory(ui)  # hppm::ui, the C-space, robot and Auto-tune docks, and the assembled studio
endif()
add_subdirectory(app)

if(HPPM_BUILD_TESTS)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Test)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HPPM_BUILD_PYTHON)
  # After enable_testing(): python/ registers its pytest suite with ctest.
  add_subdirectory(python)
  message(STATUS "hppm Python module: Python ${Python3_VERSION} (${Python3_EXECUTABLE}), pybind11 ${pybind11_VERSION}")
endif()
if(HPPM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
