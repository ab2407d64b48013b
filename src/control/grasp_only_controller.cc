// Baseline: only the grasp (u = u_s) while the object's pose is unavailable.

#include "control/builtin_controllers.h"
#include "control/fallback_controller.h"

namespace vfg::control {
namespace {

class GraspOnlyController final : public FallbackController {
 public:
  using FallbackController::FallbackController;

 protected:
  void WhileUnavailable(const ControlInput&, const Eigen::Vector3d&, ControllerState* state,
                        ControlTarget* target) const override {
    GraspOnlyTarget(context(), state, target);
  }
};

}  // namespace

ControllerEntry GraspOnlyControllerEntry() {
  return {"grasp_only", "u_s alone (the grasp, no position or attitude term) while unavailable",
          PoseSource::kEstimator,
          [](const ControllerContext& c) { return std::make_unique<GraspOnlyController>(c); }};
}

}  // namespace vfg::control
