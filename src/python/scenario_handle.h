#pragma once
// vfgrasp.Scenario: a loaded scenario and the overrides it was loaded with.

#include <string>
#include <vector>

#include "cosim/scenario.h"

namespace vfg::python {

struct ScenarioHandle {
  cosim::Scenario scenario;
  std::vector<std::string> overrides;
};

}  // namespace vfg::python
