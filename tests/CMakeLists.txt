find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per component, discovered test by test so ctest reports each one.
function(sidestep_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE sidestep::sidestep GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${SIDESTEP_WARNINGS} -Wno-useless-cast)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)
endfunction()

sidestep_test(test_shapes test_shapes.cpp)
sidestep_test(test_trajectory test_trajectory.cpp)
sidestep_test(test_kinematics test_kinematics.cpp)
sidestep_test(test_obstacles test_obstacles.cpp)
# Replaces the global allocator: a binary of its own.
sidestep_test(test_no_heap test_no_heap.cpp heap_guard.cpp)
