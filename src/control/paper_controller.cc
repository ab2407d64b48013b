// The paper's scheme: the virtual frame while the object's pose is unavailable (eqs. 16-20).

#include "control/builtin_controllers.h"
#include "control/fallback_controller.h"

namespace vfg::control {
namespace {

class PaperController final : public FallbackController {
 public:
  using FallbackController::FallbackController;

 protected:
  void WhileUnavailable(const ControlInput& in, const Eigen::Vector3d& x_c, ControllerState* state,
                        ControlTarget* target) const override {
    const ControllerContext& c = context();
    // On entering, latch the virtual targets from the last valid measurement.
    if (state->mode != ControlMode::kVirtualFrame) {
      state->anchor = AnchorAtLoss(c.virtual_frame, in.kin, state->last->R);
      const Eigen::Matrix3d& R = state->last->R;
      const Eigen::Matrix3d& R_vir = state->anchor.R_vir;
      state->x_d_vir = x_c + (c.x_d - state->last->x);  // eq. 18
      state->R_d_vir = c.virtual_goal == VirtualGoalRule::kPaper
                           ? Eigen::Matrix3d(R_vir * R.transpose() * c.R_d)  // eq. 20
                           : Eigen::Matrix3d(c.R_d * R.transpose() * R_vir);
    }
    state->mode = ControlMode::kVirtualFrame;
    target->position = x_c;
    target->attitude = VirtualAttitude(c.virtual_frame, in.kin, state->anchor);
    target->goal_position = state->x_d_vir;
    target->goal_attitude = state->R_d_vir;
  }
};

}  // namespace

ControllerEntry PaperControllerEntry() {
  return {"paper",
          "eqs. 11-15 while the pose is available, the virtual frame (eqs. 16-20) while not",
          PoseSource::kEstimator,
          [](const ControllerContext& c) { return std::make_unique<PaperController>(c); }};
}

}  // namespace vfg::control
