#include "control/switching_controller.h"

namespace vfg::control {

ControllerVariant ParseControllerVariant(const std::string& name, bool* ok) {
  *ok = true;
  if (name == "paper") return ControllerVariant::kPaper;
  if (name == "hold_last") return ControllerVariant::kHoldLast;
  if (name == "grasp_only") return ControllerVariant::kGraspOnly;
  if (name == "oracle") return ControllerVariant::kOracle;
  *ok = false;
  return ControllerVariant::kPaper;
}

const char* ToString(ControllerVariant v) {
  switch (v) {
    case ControllerVariant::kPaper:
      return "paper";
    case ControllerVariant::kHoldLast:
      return "hold_last";
    case ControllerVariant::kGraspOnly:
      return "grasp_only";
    case ControllerVariant::kOracle:
      return "oracle";
  }
  return "?";
}

const char* ToString(ControlMode m) {
  switch (m) {
    case ControlMode::kObject:
      return "object";
    case ControlMode::kVirtualFrame:
      return "virtual_frame";
    case ControlMode::kStaleObject:
      return "stale_object";
    case ControlMode::kGraspOnly:
      return "grasp_only";
  }
  return "?";
}

VirtualGoalRule ParseVirtualGoalRule(const std::string& name, bool* ok) {
  *ok = true;
  if (name == "paper") return VirtualGoalRule::kPaper;
  if (name == "world_error") return VirtualGoalRule::kWorldError;
  *ok = false;
  return VirtualGoalRule::kPaper;
}

const char* ToString(VirtualGoalRule r) {
  return r == VirtualGoalRule::kPaper ? "paper" : "world_error";
}

SwitchingController::SwitchingController(const GraspGains& gains, const SwitchingConfig& config,
                                         const Eigen::Vector3d& x_d, const Eigen::Matrix3d& R_d)
    : gains_(gains), config_(config), x_d_(x_d), R_d_(R_d) {}

void SwitchingController::Update(const model::KinematicsData& kin, const Eigen::VectorXd& qd,
                                 const std::optional<PoseMeasurement>& measurement,
                                 SwitchingState* state, ControlTorques* torques,
                                 SwitchingOutput* out) const {
  const ControlMode previous = state->mode;
  ControlTarget& target = out->target;
  target.goal_position = x_d_;
  target.goal_attitude = R_d_;
  const Eigen::Vector3d x_c = FingertipCentroid(kin);

  if (measurement) {
    // Pose available: eqs. 11-15 on the live measurement.
    state->last = *measurement;
    state->mode = ControlMode::kObject;
    target.position = measurement->x;
    target.attitude = measurement->R;
  } else if (!state->last || config_.variant == ControllerVariant::kGraspOnly) {
    // Nothing known yet (or the baseline that only holds the grasp): u = u_s.
    state->mode = ControlMode::kGraspOnly;
    target.position = x_d_;
    target.attitude = R_d_;
  } else if (config_.variant == ControllerVariant::kHoldLast ||
             config_.variant == ControllerVariant::kOracle) {
    state->mode = ControlMode::kStaleObject;
    target.position = state->last->x;
    target.attitude = state->last->R;
  } else {
    // The paper: on entering, latch the virtual targets from the last valid measurement.
    if (previous != ControlMode::kVirtualFrame) {
      state->anchor = AnchorVirtualFrame(kin);
      if (config_.virtual_frame == VirtualFrameKind::kFingertipAttitudesFromObject)
        state->anchor.R_vir = state->last->R;
      const Eigen::Matrix3d& R = state->last->R;
      const Eigen::Matrix3d& R_vir = state->anchor.R_vir;
      state->x_d_vir = x_c + (x_d_ - state->last->x);  // eq. 18
      state->R_d_vir = config_.virtual_goal == VirtualGoalRule::kPaper
                           ? Eigen::Matrix3d(R_vir * R.transpose() * R_d_)  // eq. 20
                           : Eigen::Matrix3d(R_d_ * R.transpose() * R_vir);
    }
    state->mode = ControlMode::kVirtualFrame;
    target.position = x_c;
    target.attitude = VirtualAttitude(config_.virtual_frame, kin, state->anchor);
    target.goal_position = state->x_d_vir;
    target.goal_attitude = state->R_d_vir;
  }
  const bool object_virtual_switch =
      (previous == ControlMode::kObject && state->mode == ControlMode::kVirtualFrame) ||
      (previous == ControlMode::kVirtualFrame && state->mode == ControlMode::kObject);
  if (object_virtual_switch) ++state->switches;
  out->switched = state->mode != previous;
  out->mode = state->mode;
  out->R_vir = state->mode == ControlMode::kVirtualFrame
                   ? target.attitude
                   : VirtualAttitude(config_.virtual_frame, kin, AnchorVirtualFrame(kin));
  ComputeGraspTorques(gains_, kin, qd, target, torques);
}

}  // namespace vfg::control
