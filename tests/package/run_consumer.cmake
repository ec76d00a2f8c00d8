# Builds and runs tests/package/consumer against sidestep one way (a ctest of label package):
#
#   cmake -DMODE=find_package|add_subdirectory|fetchcontent -DSOURCE_DIR=<sidestep source>
#         -DWORK_DIR=<scratch dir> [-DSIDESTEP_BUILD_DIR=<built tree to install, find_package>]
#         [-DPKG_CONFIG=<pkg-config> -DC_COMPILER=<cc> -DVERSION=<x.y.z>]
#         [-DTOOLCHAIN_FILE=<toolchain file>] [-DJOBS=<build jobs, default 1>] -P run_consumer.cmake
#
# With TOOLCHAIN_FILE (a cross build tree in SIDESTEP_BUILD_DIR) the consumer is configured with
# that toolchain file and built, not run.
#
# find_package installs SIDESTEP_BUILD_DIR into WORK_DIR/prefix first; with PKG_CONFIG it also
# compiles the C consumer with `cc $(pkg-config --cflags --libs sidestep)`. Builds run -jJOBS.
foreach(v MODE SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_consumer.cmake: -D${v}=... is required")
  endif()
endforeach()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " line "${ARGN}")
    message(FATAL_ERROR "failed (${rc}): ${line}")
  endif()
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(consumer_build ${WORK_DIR}/consumer)
set(configure_args -S ${SOURCE_DIR}/tests/package/consumer -B ${consumer_build}
  -DCMAKE_BUILD_TYPE=Release -DSIDESTEP_CONSUMER_MODE=${MODE})
if(TOOLCHAIN_FILE)
  list(APPEND configure_args -DCMAKE_TOOLCHAIN_FILE=${TOOLCHAIN_FILE})
endif()
if(MODE STREQUAL "find_package")
  if(NOT DEFINED SIDESTEP_BUILD_DIR)
    message(FATAL_ERROR "find_package needs -DSIDESTEP_BUILD_DIR")
  endif()
  set(prefix ${WORK_DIR}/prefix)
  run(${CMAKE_COMMAND} --install ${SIDESTEP_BUILD_DIR} --prefix ${prefix})
  foreach(f include/sidestep.h include/sidestep/version.hpp include/sidestep/planner.hpp
      lib/cmake/sidestep/sidestep-config.cmake lib/cmake/sidestep/sidestep-config-version.cmake
      lib/pkgconfig/sidestep.pc)
    if(NOT EXISTS ${prefix}/${f})
      message(FATAL_ERROR "the install lacks ${f}")
    endif()
  endforeach()
  list(APPEND configure_args -DCMAKE_PREFIX_PATH=${prefix})
else()
  list(APPEND configure_args -DSIDESTEP_SOURCE_DIR=${SOURCE_DIR})
endif()
run(${CMAKE_COMMAND} ${configure_args})
if(NOT DEFINED JOBS)
  set(JOBS 1)
endif()
run(${CMAKE_COMMAND} --build ${consumer_build} -j${JOBS})
if(TOOLCHAIN_FILE)
  message(STATUS "package consumer (${MODE}, cross): built")
  return()
endif()
run(${consumer_build}/consumer_cpp)
run(${consumer_build}/consumer_c)

if(MODE STREQUAL "find_package" AND PKG_CONFIG AND C_COMPILER)
  set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
  execute_process(COMMAND ${PKG_CONFIG} --cflags --libs sidestep
    OUTPUT_VARIABLE flags OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "pkg-config --cflags --libs sidestep failed (${rc})")
  endif()
  separate_arguments(flags UNIX_COMMAND "${flags}")
  run(${C_COMPILER} -std=c99 -Wall -Wextra -Werror -pedantic -O2 "-DEXPECTED_VERSION=\"${VERSION}\""
    ${SOURCE_DIR}/tests/package/consumer/main.c ${flags} -o ${WORK_DIR}/consumer_pkg_config)
  run(${WORK_DIR}/consumer_pkg_config)
endif()
message(STATUS "package consumer (${MODE}): built and ran")
