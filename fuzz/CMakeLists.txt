# libFuzzer targets (issue #13): the scenario loader, the planner fed fuzzed numbers, and the C
# API. Clang only (libFuzzer ships with it); the whole build is instrumented for coverage and
# runs under AddressSanitizer + UndefinedBehaviorSanitizer (the "fuzz" preset). scripts/run_fuzz.sh
# runs each target for a bounded time from its seed corpus in fuzz/corpus/.
foreach(target scenario_loader planner c_api)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_compile_options(fuzz_${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${SIDESTEP_WARNINGS}>)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_scenario_loader PRIVATE sidestep_host_sim_core)
target_link_libraries(fuzz_planner PRIVATE sidestep::sidestep)
# Its enum-valued calls are made from C (c_calls.c), as a C caller makes them.
target_sources(fuzz_c_api PRIVATE c_calls.c)
set_source_files_properties(c_calls.c PROPERTIES COMPILE_OPTIONS "${SIDESTEP_C_WARNINGS}")
target_link_libraries(fuzz_c_api PRIVATE sidestep::c)
