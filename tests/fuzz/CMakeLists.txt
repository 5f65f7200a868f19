# libFuzzer targets (opt-in: -DHPPM_FUZZ=ON with clang, the `fuzz` preset). Run them with scripts/fuzz.sh.
foreach(target fuzz_scenario fuzz_pathcsv)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE hppm::io hppm_warnings)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# The robot profile reader (hppm::io) and the serial codec (robot -> host, hppm::robot).
foreach(target fuzz_profile fuzz_protocol)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE hppm::io hppm::robot hppm_warnings)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
