# The version, one place: project(VERSION) in the top-level CMakeLists.txt, written into
# sidestep/version.hpp (macros only: C and C++ both read it).
include(GNUInstallDirs)
set(SIDESTEP_GENERATED_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/generated/include)
configure_file(cmake/version.hpp.in ${SIDESTEP_GENERATED_INCLUDE}/sidestep/version.hpp @ONLY)

add_library(sidestep STATIC src/instantiations_float.cpp src/instantiations_double.cpp)
add_library(sidestep::sidestep ALIAS sidestep)
target_include_directories(sidestep PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${SIDESTEP_GENERATED_INCLUDE}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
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

# The C API (include/sidestep.h, docs/c-api.md): a library of its own over the C++ one, compiled
# the same way (no exceptions, no RTTI, no heap).
add_library(sidestep_c STATIC src/c_api.cpp)
add_library(sidestep::c ALIAS sidestep_c)
set_target_properties(sidestep_c PROPERTIES EXPORT_NAME c)
target_link_libraries(sidestep_c PUBLIC sidestep)
target_compile_options(sidestep_c PRIVATE ${SIDESTEP_WARNINGS} -fno-exceptions -fno-rtti)

# Installation and the CMake package (docs/cmake-package.md): find_package(sidestep) gives
# sidestep::sidestep and sidestep::c; pkg-config gives sidestep.pc.
include(CMakePackageConfigHelpers)
set(SIDESTEP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/sidestep)
install(TARGETS sidestep sidestep_c EXPORT sidestep-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
install(FILES ${SIDESTEP_GENERATED_INCLUDE}/sidestep/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sidestep)
install(EXPORT sidestep-targets NAMESPACE sidestep:: FILE sidestep-targets.cmake
  DESTINATION ${SIDESTEP_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/sidestep-config.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/sidestep-config.cmake
  INSTALL_DESTINATION ${SIDESTEP_INSTALL_CMAKEDIR})
# 0.x: a minor version may break the API, so only the same major.minor is compatible.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sidestep-config-version.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sidestep-config.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/sidestep-config-version.cmake
  DESTINATION ${SIDESTEP_INSTALL_CMAKEDIR})
configure_file(cmake/sidestep.pc.in ${CMAKE_CURRENT_BINARY_DIR}/sidestep.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sidestep.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
