# libFuzzer targets (KOSMODYN_FUZZ=ON, Clang): see docs/hardening.md.
# The library is built with -fsanitize=fuzzer-no-link (top-level CMakeLists.txt) so that
# the fuzzer sees its coverage; only the fuzz executables link libFuzzer's main().
add_executable(fuzz_scenario_loader fuzz_scenario_loader.cpp)
target_link_libraries(fuzz_scenario_loader PRIVATE kosmodyn_core)
target_link_options(fuzz_scenario_loader PRIVATE -fsanitize=fuzzer)
