// The firmware's program, written against sidestep and sidestep::port only, so that the same
// source runs on a Cortex-M image and on the host (firmware/host_reference.sh).
#pragma once

namespace sidestep::firmware {

// Sets up the motion, runs the simulated servo loop, prints the figures, checks them. Returns the
// exit status: 0 when every figure is sane and matches the host reference.
int run();

}  // namespace sidestep::firmware
