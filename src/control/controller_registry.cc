#include "control/controller_registry.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <map>
#include <mutex>

#include "control/builtin_controllers.h"
#include "core/error.h"

namespace vfg::control {
namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, ControllerEntry, std::less<>> entries;
};

// The registry, created with the built-in controllers on first use (one line each).
Registry& TheRegistry() {
  static Registry* registry = [] {
    auto* r = new Registry;
    for (ControllerEntry e : {PaperControllerEntry(), HoldLastControllerEntry(),
                              GraspOnlyControllerEntry(), OracleControllerEntry()})
      r->entries[e.name] = std::move(e);
    return r;
  }();
  return *registry;
}

}  // namespace

void RegisterController(ControllerEntry entry) {
  if (entry.name.empty() || !entry.make)
    throw vfg::Error("RegisterController: a controller needs a name and a factory");
  Registry& r = TheRegistry();
  const std::lock_guard lock(r.mutex);
  r.entries[entry.name] = std::move(entry);
}

const ControllerEntry* FindController(std::string_view name) {
  Registry& r = TheRegistry();
  const std::lock_guard lock(r.mutex);
  const auto it = r.entries.find(name);
  return it == r.entries.end() ? nullptr : &it->second;
}

std::vector<std::string> ControllerNames() {
  Registry& r = TheRegistry();
  const std::lock_guard lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& [name, entry] : r.entries) names.push_back(name);
  return names;
}

std::unique_ptr<Controller> MakeController(std::string_view name,
                                           const ControllerContext& context) {
  const ControllerEntry* entry = FindController(name);
  if (!entry)
    throw vfg::Error(fmt::format("no controller named '{}' (registered: {})", name,
                                 fmt::join(ControllerNames(), ", ")));
  return entry->make(context);
}

}  // namespace vfg::control
