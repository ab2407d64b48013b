#include "cosim/estimator.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <map>
#include <mutex>

#include "core/error.h"

namespace vfg::cosim {
namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, EstimatorEntry, std::less<>> entries;
};

// The registry, created with the built-in estimators on first use (one line each).
Registry& TheRegistry() {
  static Registry* registry = [] {
    auto* r = new Registry;
    for (EstimatorEntry e : {AprilTagEstimatorEntry(), OracleEstimatorEntry()})
      r->entries[e.name] = std::move(e);
    return r;
  }();
  return *registry;
}

}  // namespace

void RegisterEstimator(EstimatorEntry entry) {
  if (entry.name.empty() || !entry.make)
    throw vfg::Error("RegisterEstimator: an estimator needs a name and a factory");
  Registry& r = TheRegistry();
  const std::lock_guard lock(r.mutex);
  r.entries[entry.name] = std::move(entry);
}

const EstimatorEntry* FindEstimator(std::string_view name) {
  Registry& r = TheRegistry();
  const std::lock_guard lock(r.mutex);
  const auto it = r.entries.find(name);
  return it == r.entries.end() ? nullptr : &it->second;
}

std::vector<std::string> EstimatorNames() {
  Registry& r = TheRegistry();
  const std::lock_guard lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& [name, entry] : r.entries) names.push_back(name);
  return names;
}

std::unique_ptr<Estimator> MakeEstimator(std::string_view name, const EstimatorContext& context) {
  const EstimatorEntry* entry = FindEstimator(name);
  if (!entry)
    throw vfg::Error(fmt::format("no estimator named '{}' (registered: {})", name,
                                 fmt::join(EstimatorNames(), ", ")));
  return entry->make(context);
}

}  // namespace vfg::cosim
