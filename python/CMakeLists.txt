# The `hppm` Python module (pybind11): scenarios, plan / tune / verify and the C-space grids as NumPy arrays.
# Built against the system Python 3 (Debian 12: /usr/bin/python3, 3.11) unless -DPython3_EXECUTABLE says
# otherwise, into build/python/ next to its type stub, so `PYTHONPATH=build/python python3 -c 'import hppm'`
# works from the build tree. `cmake --install build` puts both in HPPM_PYTHON_INSTALL_DIR.
pybind11_add_module(hppm_python MODULE Module.cpp Convert.cpp Convert.h Run.cpp Run.h)
set_target_properties(hppm_python PROPERTIES OUTPUT_NAME hppm LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                      AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)
target_compile_definitions(hppm_python PRIVATE HPPM_VERSION="${PROJECT_VERSION}"
                           HPPM_PYTHON_EXECUTABLE="${Python3_EXECUTABLE}")
target_link_libraries(hppm_python PRIVATE hppm::io hppm::scene hppm::tune hppm_warnings)
# The stub is the IDE's view of the module (docstrings come from the module itself).
add_custom_command(TARGET hppm_python POST_BUILD
                   COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/hppm.pyi
                           ${CMAKE_CURRENT_BINARY_DIR}/hppm.pyi)

set(HPPM_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where `cmake --install` puts the hppm module (relative to CMAKE_INSTALL_PREFIX; Debian's python3 reads /usr/local/lib/python3/dist-packages)")
install(TARGETS hppm_python LIBRARY DESTINATION ${HPPM_PYTHON_INSTALL_DIR} COMPONENT python)
install(FILES hppm.pyi DESTINATION ${HPPM_PYTHON_INSTALL_DIR} COMPONENT python)

if(HPPM_BUILD_TESTS)
  # The pytest suite, run by ctest (so by scripts/test.sh and .ci/run) with the module from this build.
  add_test(NAME py_hppm COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set(env "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};HPPM_CLI=$<TARGET_FILE:hppm>;HPPM_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
  set_tests_properties(py_hppm PROPERTIES LABELS "python" ENVIRONMENT "${env}")
  if(TARGET hppm_ompl)
    # test_ompl_log.py reads the logs tst_ompl_planner's ompl::tools::Benchmark runs write.
    set_property(TEST py_hppm APPEND PROPERTY ENVIRONMENT "HPPM_OMPL_LOG_DIR=${PROJECT_BINARY_DIR}/tests/ompl-logs")
    set_tests_properties(py_hppm PROPERTIES FIXTURES_REQUIRED ompl_logs LABELS "python;ompl")
  endif()
endif()
