# The NLopt reference solver (host only; the top level adds this directory when SIDESTEP_WITH_NLOPT
# is ON and not cross-compiling). The library never depends on it.
add_library(sidestep_nlopt_reference STATIC nlopt_reference.cpp)
target_include_directories(sidestep_nlopt_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sidestep_nlopt_reference PUBLIC sidestep::sidestep PRIVATE NLopt::nlopt)
# -Wmaybe-uninitialized: GCC 12 false positives on Eigen fixed-capacity storage past size().
target_compile_options(sidestep_nlopt_reference PRIVATE ${SIDESTEP_WARNINGS} ${SIDESTEP_NO_MAYBE_UNINITIALIZED})
