add_library(sidestep STATIC src/instantiations_float.cpp src/instantiations_double.cpp)
add_library(sidestep::sidestep ALIAS sidestep)
target_include_directories(sidestep PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(sidestep PUBLIC Eigen3::Eigen)
target_compile_features(sidestep PUBLIC cxx_std_17)
# The library itself: no exceptions, no RTTI, every warning an error.
target_compile_options(sidestep PRIVATE ${SIDESTEP_WARNINGS} -fno-exceptions -fno-rtti)
# GCC stops inlining in a translation unit once it has grown by --param inline-unit-growth
# (40 % by default). A unit holding the whole planner's instantiation reaches that early, and
# then even Eigen's three-element assignments in the kinematics stay calls (+14 % instructions
# per plan on the Cortex-M7). The unit may grow further: the hot paths are what it inlines.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(sidestep PRIVATE --param=inline-unit-growth=400)
endif()
