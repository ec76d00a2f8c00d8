find_package(benchmark REQUIRED)
add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE sidestep::sidestep benchmark::benchmark)
target_compile_options(bench_core PRIVATE ${SIDESTEP_WARNINGS} -Wno-useless-cast)
