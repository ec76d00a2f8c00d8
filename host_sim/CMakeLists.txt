# host_sim: the host-side driver for scenario files (docs/scenario-format.md). Host only: the top
# level adds this directory when not cross-compiling. The library never includes anything from
# here.
find_package(nlohmann_json 3.2 REQUIRED)
find_package(CLI11 REQUIRED)

# Loader, sampling and report writing: a library of its own so the tests can link it.
add_library(sidestep_host_sim_core STATIC scenario.cpp evaluate.cpp report.cpp)
target_include_directories(sidestep_host_sim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sidestep_host_sim_core PUBLIC sidestep::sidestep nlohmann_json::nlohmann_json)
target_compile_options(sidestep_host_sim_core PRIVATE ${SIDESTEP_WARNINGS})

# The driver, by stage: main.cpp is the command line; run.cpp one scenario (with replay.cpp, its
# control loop over recorded detections, checks.cpp, plots.cpp and summary.cpp); batch.cpp a
# directory of them; header.cpp the firmware's scenario header.
add_executable(host_sim main.cpp run.cpp replay.cpp checks.cpp plots.cpp summary.cpp batch.cpp
  header.cpp)
find_package(Threads REQUIRED)  # batch --jobs
target_link_libraries(host_sim PRIVATE sidestep_host_sim_core sidestep_port_host CLI11::CLI11
  Threads::Threads)
target_compile_options(host_sim PRIVATE ${SIDESTEP_WARNINGS})
# run --plots runs this script (override with $HOST_SIM_PLOTS_SCRIPT).
target_compile_definitions(host_sim PRIVATE HOST_SIM_PLOTS_PY="${CMAKE_CURRENT_SOURCE_DIR}/plots.py")
# The NLopt reference ("nlopt" and "parity" in report.json), when the build has it.
if(TARGET sidestep_nlopt_reference)
  target_link_libraries(host_sim PRIVATE sidestep_nlopt_reference)
  target_compile_definitions(host_sim PRIVATE HOST_SIM_WITH_NLOPT=1)
endif()
