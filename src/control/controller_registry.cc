#include "control/controller_registry.h"

#include "control/builtin_controllers.h"
#include "core/named_registry.h"

namespace vfg::control {
namespace {

// The registry, created with the built-in controllers on first use (one line each).
NamedRegistry<ControllerEntry>& Registry() {
  static auto* registry = new NamedRegistry<ControllerEntry>(
      "controller", {PaperControllerEntry(), HoldLastControllerEntry(), GraspOnlyControllerEntry(),
                     OracleControllerEntry()});
  return *registry;
}

}  // namespace

void RegisterController(ControllerEntry entry) { Registry().Add(std::move(entry)); }

const ControllerEntry* FindController(std::string_view name) { return Registry().Find(name); }

std::vector<std::string> ControllerNames() { return Registry().Names(); }

std::unique_ptr<Controller> MakeController(std::string_view name,
                                           const ControllerContext& context) {
  return Registry().Get(name).make(context);
}

}  // namespace vfg::control
