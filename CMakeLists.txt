cmake_minimum_required(VERSION 3.20)
project(sidestep VERSION 0.2.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Built on its own, sidestep builds everything; as a subproject of another (add_subdirectory,
# FetchContent) only the library, unless the options say otherwise (docs/cmake-package.md).
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(SIDESTEP_TOP_LEVEL ON)
else()
  set(SIDESTEP_TOP_LEVEL OFF)
endif()
# The version for a project that includes this one (find_package sets sidestep_VERSION).
set(SIDESTEP_VERSION ${PROJECT_VERSION} CACHE INTERNAL "sidestep's version")
if(SIDESTEP_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SIDESTEP_BUILD_TESTS "Build the GoogleTest suite" ${SIDESTEP_TOP_LEVEL})
option(SIDESTEP_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${SIDESTEP_TOP_LEVEL})
option(SIDESTEP_BUILD_HOST_SIM "Build host_sim (needs nlohmann_json, CLI11)" ${SIDESTEP_TOP_LEVEL})
option(SIDESTEP_WITH_NLOPT "Build the NLopt reference solver (host only)" ${SIDESTEP_TOP_LEVEL})
option(SIDESTEP_BUILD_EXAMPLES "Build the examples" ${SIDESTEP_TOP_LEVEL})
option(SIDESTEP_BUILD_PYTHON "Build the Python module (pybind11, host only)" ${SIDESTEP_TOP_LEVEL})
option(SIDESTEP_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(SIDESTEP_BUILD_FUZZERS "Build the libFuzzer targets (Clang; instruments the whole build)" OFF)

# Warnings that are errors in everything this project compiles itself.
set(SIDESTEP_WARNINGS
  -Wall -Wextra -Wpedantic -Werror -Wconversion -Wsign-conversion -Wshadow
  -Wdouble-promotion -Wold-style-cast -Wcast-align -Wnull-dereference -Wnon-virtual-dtor
  -Woverloaded-virtual -Wduplicated-cond -Wlogical-op -Wuseless-cast -Wformat=2)
# Clang (the sanitizer and fuzz builds) has the same warnings but GCC's three below.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  list(REMOVE_ITEM SIDESTEP_WARNINGS -Wduplicated-cond -Wlogical-op -Wuseless-cast)
endif()
# What the code around the library (tests, examples, benchmarks, the reference, the Python
# module) relaxes under GCC: -Wmaybe-uninitialized's false positives inside Eigen at -O3, and
# -Wuseless-cast on GoogleTest's and pybind11's macros. Clang has neither warning (the sanitizer
# and fuzz builds use it).
set(SIDESTEP_NO_MAYBE_UNINITIALIZED "")
set(SIDESTEP_NO_USELESS_CAST "")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(SIDESTEP_NO_MAYBE_UNINITIALIZED -Wno-maybe-uninitialized)
  set(SIDESTEP_NO_USELESS_CAST -Wno-useless-cast)
endif()
# The same for C sources (the C API's test): the C++-only warnings removed.
set(SIDESTEP_C_WARNINGS ${SIDESTEP_WARNINGS})
list(REMOVE_ITEM SIDESTEP_C_WARNINGS -Wold-style-cast -Wnon-virtual-dtor -Woverloaded-virtual
  -Wuseless-cast)

if(SIDESTEP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SIDESTEP_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SIDESTEP_BUILD_FUZZERS needs Clang (libFuzzer): use the fuzz preset")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all
                      -fsanitize-coverage-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/fuzz/coverage_ignorelist.txt)
  add_link_options(-fsanitize=address,undefined)
endif()

# Eigen: headers only. Found through the host's CMake package even when cross-compiling.
find_package(Eigen3 3.3 REQUIRED NO_MODULE NO_CMAKE_FIND_ROOT_PATH)

add_subdirectory(lib)

if(NOT CMAKE_CROSSCOMPILING)
  if(SIDESTEP_WITH_NLOPT)
    find_package(NLopt REQUIRED)
    add_subdirectory(reference)
  endif()
  if(SIDESTEP_BUILD_HOST_SIM)
    add_subdirectory(host_sim)
  endif()
  if(SIDESTEP_BUILD_PYTHON)
    add_subdirectory(python)
  endif()
  if(SIDESTEP_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
  endif()
  if(SIDESTEP_BUILD_BENCHMARKS)
    add_subdirectory(bench)
  endif()
  if(SIDESTEP_BUILD_EXAMPLES)
    add_subdirectory(examples)
  endif()
  if(SIDESTEP_BUILD_FUZZERS)
    add_subdirectory(fuzz)
  endif()
endif()

add_subdirectory(port)
if(CMAKE_CROSSCOMPILING AND SIDESTEP_TOP_LEVEL)
  enable_testing()
  add_subdirectory(firmware)
endif()
