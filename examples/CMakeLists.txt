add_executable(01_plan_and_sample 01_plan_and_sample.cpp)
target_link_libraries(01_plan_and_sample PRIVATE sidestep::sidestep)
target_compile_options(01_plan_and_sample PRIVATE ${SIDESTEP_WARNINGS} -Wno-maybe-uninitialized)
add_test(NAME example_01_plan_and_sample COMMAND 01_plan_and_sample)
