add_library(sidestep STATIC src/instantiations.cpp)
add_library(sidestep::sidestep ALIAS sidestep)
target_include_directories(sidestep PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(sidestep PUBLIC Eigen3::Eigen)
target_compile_features(sidestep PUBLIC cxx_std_17)
# The library itself: no exceptions, no RTTI, every warning an error.
target_compile_options(sidestep PRIVATE ${SIDESTEP_WARNINGS} -fno-exceptions -fno-rtti)
