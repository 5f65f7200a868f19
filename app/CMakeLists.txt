# The hppm command-line tool: one file per subcommand under cli/, listed in cli/main.cpp.
add_executable(hppm
  cli/main.cpp cli/Cli.h
  cli/Plan.cpp
  cli/Verify.cpp
  cli/ListCat.cpp
)
target_compile_definitions(hppm PRIVATE HPPM_VERSION="${PROJECT_VERSION}")
target_link_libraries(hppm PRIVATE hppm::io hppm_warnings)

# Heap accounting (replaces malloc/free) for measuring executables only: hppm-bench and allocation tests.
add_library(hppm_allochook OBJECT bench/AllocHook.cpp bench/AllocHook.h)
target_include_directories(hppm_allochook PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/bench)
target_link_libraries(hppm_allochook PRIVATE hppm_warnings)
