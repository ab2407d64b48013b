// Baselines that keep driving the object: the last valid measurement while the pose is
// unavailable (hold_last), and the simulation's true pose, never unavailable (oracle).

#include "control/builtin_controllers.h"
#include "control/fallback_controller.h"

namespace vfg::control {
namespace {

class HoldLastController final : public FallbackController {
 public:
  using FallbackController::FallbackController;

 protected:
  void WhileUnavailable(const ControlInput&, const Eigen::Vector3d&, ControllerState* state,
                        ControlTarget* target) const override {
    state->mode = ControlMode::kStaleObject;
    target->position = state->last->x;
    target->attitude = state->last->R;
  }
};

std::unique_ptr<Controller> MakeHoldLast(const ControllerContext& c) {
  return std::make_unique<HoldLastController>(c);
}

}  // namespace

ControllerEntry HoldLastControllerEntry() {
  return {"hold_last", "eqs. 11-15 on the last valid measurement while the pose is unavailable",
          PoseSource::kEstimator, MakeHoldLast};
}

ControllerEntry OracleControllerEntry() {
  return {"oracle", "eqs. 11-15 on the true object pose (always available; no camera needed)",
          PoseSource::kTruth, MakeHoldLast};
}

}  // namespace vfg::control
