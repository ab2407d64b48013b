#pragma once
// What the controller registry (controller_registry.h) holds for each controller: its name, its
// description, where its object pose comes from and how to make it. Below both the registry and
// the built-in controllers (builtin_controllers.h) that it lists.

#include <functional>
#include <memory>
#include <string>

#include "control/controller.h"
#include "core/enum_names.h"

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

}  // namespace vfg::control
