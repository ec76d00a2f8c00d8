// Entry point of the firmware image (and of its host build, firmware/host_reference.sh).
#include "demo.hpp"
#include "sidestep_port/port.hpp"

int main() {
  sidestep::port::init();
  sidestep::port::exit(sidestep::firmware::run());
}
