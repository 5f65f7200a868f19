# The hppm command-line tool: one file per subcommand under cli/, listed in cli/main.cpp.
add_executable(hppm
  cli/main.cpp cli/Cli.h
  cli/Plan.cpp
  cli/Verify.cpp
  cli/ListCat.cpp
  cli/Soak.cpp
)
target_compile_definitions(hppm PRIVATE HPPM_VERSION="${PROJECT_VERSION}")
target_link_libraries(hppm PRIVATE hppm::io hppm_warnings)
