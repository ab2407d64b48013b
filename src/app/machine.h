#pragma once
// A one-line description of the machine benchmarks ran on (CPU model, cores).

#include <string>

namespace vfg::app {

std::string MachineDescription();

}  // namespace vfg::app
