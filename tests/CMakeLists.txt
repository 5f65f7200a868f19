# hppm_add_test(NAME SOURCES... [LIBS targets...] [LABELS labels...])
# Builds a Qt Test executable that links the given library targets and registers it with CTest.
function(hppm_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE Qt6::Test ${T_LIBS} hppm_warnings)
  target_compile_definitions(${name} PRIVATE
    HPPM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HPPM_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}" ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
endfunction()

hppm_add_test(tst_planner SOURCES core/tst_planner.cpp LIBS hppm::io LABELS core)
hppm_add_test(tst_jacobian SOURCES core/tst_jacobian.cpp LIBS hppm::io LABELS core)
hppm_add_test(tst_verifier SOURCES core/tst_verifier.cpp LIBS hppm::io LABELS core)
hppm_add_test(tst_scenario_io SOURCES core/tst_scenario_io.cpp LIBS hppm::io LABELS io)
hppm_add_test(tst_cli SOURCES core/tst_cli.cpp LIBS hppm::io LABELS cli)
target_compile_definitions(tst_cli PRIVATE HPPM_CLI="$<TARGET_FILE:hppm>")
add_dependencies(tst_cli hppm)
hppm_add_test(tst_scenario_gen SOURCES core/tst_scenario_gen.cpp LIBS hppm::io LABELS io)
# Planner soak (docs/reliability.md): 500 generated scenarios, bounded by a step and a time limit per run.
add_test(NAME soak_500 COMMAND hppm soak --count 500 --seed 1 --max-steps 3000 --time-limit-ms 2000 --slowest 5)
set_tests_properties(soak_500 PROPERTIES LABELS soak TIMEOUT 900)
