#pragma once
// Controllers by name. The built-in ones (paper, hold_last, grasp_only, oracle) are listed in
// controller_registry.cc; a program or a test adds its own with RegisterController before the
// scenario that names it is loaded.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "control/controller_entry.h"

namespace vfg::control {

/// Adds a controller, or replaces the one of the same name. Throws vfg::Error for an empty name
/// or a missing factory.
void RegisterController(ControllerEntry entry);
/// The registered controller named `name`, or nullptr.
const ControllerEntry* FindController(std::string_view name);
/// Every registered name, sorted.
std::vector<std::string> ControllerNames();
/// Builds the controller named `name` (throws vfg::Error naming the registered ones if unknown).
std::unique_ptr<Controller> MakeController(std::string_view name, const ControllerContext& context);

}  // namespace vfg::control
