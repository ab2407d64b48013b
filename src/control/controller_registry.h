#pragma once
// Controllers by name. The built-in ones (paper, hold_last, grasp_only, oracle) are listed in
// controller_registry.cc; a program or a test adds its own with RegisterController before the
// scenario that names it is loaded.

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "control/controller.h"

namespace vfg::control {

/// Where a controller's object pose comes from.
enum class PoseSource {
  kEstimator,  ///< the scenario's estimator on the camera's frames (available or not)
  kTruth,      ///< the simulation's true pose, always available (no camera needed)
};
inline constexpr EnumTable<PoseSource, 2> kPoseSourceNames = {
    {{PoseSource::kEstimator, "estimator"}, {PoseSource::kTruth, "truth"}}};
constexpr const auto& NamesOf(PoseSource) { return kPoseSourceNames; }

struct ControllerEntry {
  std::string name;         ///< as `controller.variant` names it
  std::string description;  ///< one line, for `vfgrasp run --help` and the README
  PoseSource pose_source = PoseSource::kEstimator;
  std::function<std::unique_ptr<Controller>(const ControllerContext&)> make;
};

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
