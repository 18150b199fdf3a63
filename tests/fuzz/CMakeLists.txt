# libFuzzer targets (HYDROSERVO_BUILD_FUZZ=ON, the `fuzz` preset; run them with tools/run-fuzzers.sh).
# Everything is compiled with -fsanitize=fuzzer-no-link,address,undefined by the preset; only these
# executables link libFuzzer's main (-fsanitize=fuzzer). Qt-free: hs_model only.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "HYDROSERVO_BUILD_FUZZ needs clang++ (libFuzzer); use the fuzz preset")
endif()

foreach(target fuzz_scenario fuzz_csv fuzz_lesson fuzz_measured)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE hs_model hs_warnings)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
