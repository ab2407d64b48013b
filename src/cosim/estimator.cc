#include "cosim/estimator.h"

#include "core/named_registry.h"

namespace vfg::cosim {
namespace {

// The registry, created with the built-in estimators on first use (one line each).
NamedRegistry<EstimatorEntry>& Registry() {
  static auto* registry = new NamedRegistry<EstimatorEntry>(
      "estimator", {AprilTagEstimatorEntry(), OracleEstimatorEntry()});
  return *registry;
}

}  // namespace

void RegisterEstimator(EstimatorEntry entry) { Registry().Add(std::move(entry)); }

const EstimatorEntry* FindEstimator(std::string_view name) { return Registry().Find(name); }

std::vector<std::string> EstimatorNames() { return Registry().Names(); }

const EstimatorEntry& EstimatorNamed(std::string_view name) { return Registry().Get(name); }

std::unique_ptr<Estimator> MakeEstimator(std::string_view name, const EstimatorContext& context) {
  return EstimatorNamed(name).make(context);
}

}  // namespace vfg::cosim
