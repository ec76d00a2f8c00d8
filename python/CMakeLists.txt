# The Python module `sidestep` (pybind11 from Debian's pybind11-dev; docs/python.md). Built into
# BUILD/python/, where the tests put it on PYTHONPATH. Host only; SIDESTEP_BUILD_PYTHON=OFF skips
# it, otherwise a missing pybind11 fails the configure loudly.
# Debian's interpreter (its python3-numpy and python3-matplotlib), not whichever python3 comes
# first on PATH; -DPython3_EXECUTABLE=... chooses another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
# pybind11's own lookup uses the same interpreter.
set(PYTHON_EXECUTABLE ${Python3_EXECUTABLE})
find_package(pybind11 2.6 CONFIG REQUIRED)
# NO_EXTRAS: no LTO (a serial LTRANS link on this build machine) and no strip.
pybind11_add_module(sidestep_python MODULE NO_EXTRAS sidestep_module.cpp)
set_target_properties(sidestep_python PROPERTIES OUTPUT_NAME sidestep
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(sidestep_python PRIVATE sidestep::sidestep)
# As the tests: Py_ssize_t and Eigen::Index are one type on some hosts, not on others.
target_compile_options(sidestep_python PRIVATE ${SIDESTEP_WARNINGS} ${SIDESTEP_NO_USELESS_CAST}
  ${SIDESTEP_NO_MAYBE_UNINITIALIZED})
set(SIDESTEP_PYTHON_DIR ${CMAKE_BINARY_DIR}/python PARENT_SCOPE)
set(SIDESTEP_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)
