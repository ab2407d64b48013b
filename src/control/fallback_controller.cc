#include "control/fallback_controller.h"

namespace vfg::control {

void GraspOnlyTarget(const ControllerContext& context, ControllerState* state,
                     ControlTarget* target) {
  state->mode = ControlMode::kGraspOnly;
  target->position = context.x_d;
  target->attitude = context.R_d;
}

ControlOutput FallbackController::Compute(const ControlInput& in, ControllerState* state) const {
  ControlOutput out;
  const ControlMode previous = state->mode;
  ControlTarget& target = out.target;
  target.goal_position = context_.x_d;
  target.goal_attitude = context_.R_d;
  const Eigen::Vector3d x_c = FingertipCentroid(in.kin);
  if (in.measurement) {
    // Pose available: eqs. 11-15 on the live measurement.
    state->last = *in.measurement;
    state->mode = ControlMode::kObject;
    target.position = in.measurement->x;
    target.attitude = in.measurement->R;
  } else if (!state->last) {
    // Nothing known yet: u = u_s.
    GraspOnlyTarget(context_, state, &target);
  } else {
    WhileUnavailable(in, x_c, state, &target);
  }
  if (IsObjectVirtualSwitch(previous, state->mode)) ++state->switches;
  out.switched = state->mode != previous;
  out.mode = state->mode;
  out.R_vir = state->mode == ControlMode::kVirtualFrame
                  ? target.attitude
                  : VirtualAttitude(context_.virtual_frame, in.kin, AnchorVirtualFrame(in.kin));
  ComputeGraspTorques(context_.gains, in.kin, in.qd, target, &out.torques);
  return out;
}

}  // namespace vfg::control
