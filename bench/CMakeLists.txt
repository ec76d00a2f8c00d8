find_package(benchmark REQUIRED)
# The paper_like numbers live once, in tests/paper_like_fixture.hpp.
include_directories(${PROJECT_SOURCE_DIR}/tests)
add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE sidestep::sidestep benchmark::benchmark)
target_compile_options(bench_core PRIVATE ${SIDESTEP_WARNINGS} ${SIDESTEP_NO_USELESS_CAST})
if(TARGET sidestep_nlopt_reference)
  add_executable(bench_plan bench_plan.cpp)
  target_link_libraries(bench_plan PRIVATE sidestep::sidestep sidestep_nlopt_reference benchmark::benchmark)
  target_compile_options(bench_plan PRIVATE ${SIDESTEP_WARNINGS} ${SIDESTEP_NO_USELESS_CAST} ${SIDESTEP_NO_MAYBE_UNINITIALIZED})
  add_executable(parity_survey parity_survey.cpp)
  target_link_libraries(parity_survey PRIVATE sidestep::sidestep sidestep_nlopt_reference)
  target_compile_options(parity_survey PRIVATE ${SIDESTEP_WARNINGS} ${SIDESTEP_NO_USELESS_CAST} ${SIDESTEP_NO_MAYBE_UNINITIALIZED})
endif()
if(TARGET parity_survey)
  # The survey's multi-seed totals on a handful of scenarios (a smoke test of its arithmetic and
  # arguments: the figures themselves are benchmarks, quoted in docs/design.md and
  # docs/measurements.md, never asserted).
  add_test(NAME parity_survey_seeds
           COMMAND parity_survey --seeds 5:1,6:1 --samples 401)
  set_tests_properties(parity_survey_seeds PROPERTIES
    PASS_REGULAR_EXPRESSION "all seeds together.*totals: [0-9]+ plans with both ok"
    LABELS bench)
  add_test(NAME parity_survey_refuses_bad_seeds COMMAND parity_survey --seeds 5:x)
  set_tests_properties(parity_survey_refuses_bad_seeds PROPERTIES
    PASS_REGULAR_EXPRESSION "--seeds wants S:K" LABELS bench)
endif()
