// host_sim header SCENARIO.json (header.cpp): the scenario as a C++ header for the firmware.
#pragma once

#include <string>

namespace host_sim {

// Prints the header to stdout; returns the exit status.
int header_command(const std::string& path, const std::string& ns);

}  // namespace host_sim
