# A project that uses sidestep the way a user's would (tests/package/run_consumer.cmake drives
# it). SIDESTEP_CONSUMER_MODE picks how sidestep comes in:
#   find_package      an installed sidestep (CMAKE_PREFIX_PATH = the install prefix)
#   add_subdirectory  sidestep's source tree (SIDESTEP_SOURCE_DIR) as a subdirectory
#   fetchcontent      FetchContent from the local source tree (SIDESTEP_SOURCE_DIR)
# Either way it links sidestep::sidestep into a C++ program and sidestep::c into a C one.
cmake_minimum_required(VERSION 3.20)
project(sidestep_consumer LANGUAGES C CXX)

set(SIDESTEP_CONSUMER_MODE "find_package" CACHE STRING "find_package, add_subdirectory or fetchcontent")
# Only the library: none of sidestep's tests, benchmarks, tools or bindings.
set(SIDESTEP_BUILD_TESTS OFF CACHE BOOL "")
set(SIDESTEP_BUILD_BENCHMARKS OFF CACHE BOOL "")
set(SIDESTEP_BUILD_HOST_SIM OFF CACHE BOOL "")
set(SIDESTEP_WITH_NLOPT OFF CACHE BOOL "")
set(SIDESTEP_BUILD_EXAMPLES OFF CACHE BOOL "")
set(SIDESTEP_BUILD_PYTHON OFF CACHE BOOL "")

if(SIDESTEP_CONSUMER_MODE STREQUAL "find_package")
  find_package(sidestep 0.2 REQUIRED)
  set(expected_version ${sidestep_VERSION})
elseif(SIDESTEP_CONSUMER_MODE STREQUAL "add_subdirectory")
  add_subdirectory(${SIDESTEP_SOURCE_DIR} sidestep EXCLUDE_FROM_ALL)
  set(expected_version ${SIDESTEP_VERSION})
elseif(SIDESTEP_CONSUMER_MODE STREQUAL "fetchcontent")
  include(FetchContent)
  FetchContent_Declare(sidestep SOURCE_DIR ${SIDESTEP_SOURCE_DIR})
  FetchContent_MakeAvailable(sidestep)
  set(expected_version ${SIDESTEP_VERSION})
else()
  message(FATAL_ERROR "unknown SIDESTEP_CONSUMER_MODE '${SIDESTEP_CONSUMER_MODE}'")
endif()
if(NOT TARGET sidestep::sidestep OR NOT TARGET sidestep::c)
  message(FATAL_ERROR "sidestep::sidestep or sidestep::c missing")
endif()
if(NOT expected_version)
  message(FATAL_ERROR "sidestep's version is unknown to the consumer")
endif()

add_executable(consumer_cpp main.cpp)
target_link_libraries(consumer_cpp PRIVATE sidestep::sidestep)
target_compile_definitions(consumer_cpp PRIVATE EXPECTED_VERSION="${expected_version}")
add_executable(consumer_c main.c)
set_target_properties(consumer_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(consumer_c PRIVATE sidestep::c)
target_compile_definitions(consumer_c PRIVATE EXPECTED_VERSION="${expected_version}")
# Cross-compiled (a bare-metal toolchain file): newlib's stubs for the system calls, so that the
# programs link; they are built, not run.
if(CMAKE_CROSSCOMPILING)
  target_link_options(consumer_cpp PRIVATE --specs=nosys.specs)
  target_link_options(consumer_c PRIVATE --specs=nosys.specs)
endif()
