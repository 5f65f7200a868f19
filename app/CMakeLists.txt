add_executable(hppm hppm_cli.cpp)
target_compile_definitions(hppm PRIVATE HPPM_VERSION="${PROJECT_VERSION}")
target_link_libraries(hppm PRIVATE hppm::io hppm_warnings)
