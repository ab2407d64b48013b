#pragma once
// The controller interface: one control update maps the hand's kinematics, its joint velocities
// and the object's pose (when it is available) to joint torques. Controllers are const objects;
// everything that changes between updates is in ControllerState, so a run can be replayed (and a
// "what if" update computed on a copy of the state). Controllers are registered by name
// (control/controller_registry.h); a scenario picks one with `controller.variant`.

#include <Eigen/Core>
#include <optional>

#include "control/grasp_controller.h"
#include "control/virtual_frame.h"
#include "core/enum_names.h"
#include "model/kinematics.h"

namespace vfg::control {

/// What the position and attitude terms act on in a control update.
enum class ControlMode {
  kObject,        ///< the measured object (eqs. 14-15)
  kVirtualFrame,  ///< the virtual frame (eqs. 17, 19)
  kStaleObject,   ///< the last measurement, held (hold_last)
  kGraspOnly,     ///< no target: u = u_s
};
inline constexpr EnumTable<ControlMode, 4> kControlModeNames = {
    {{ControlMode::kObject, "object"},
     {ControlMode::kVirtualFrame, "virtual_frame"},
     {ControlMode::kStaleObject, "stale_object"},
     {ControlMode::kGraspOnly, "grasp_only"}}};
constexpr const auto& NamesOf(ControlMode) { return kControlModeNames; }

/// How R_d,vir is latched.
enum class VirtualGoalRule {
  kPaper,       ///< eq. 20: R_vir R^T R_d (keeps the body-frame error)
  kWorldError,  ///< R_d R^T R_vir (keeps the world-frame error: u_o continuous at the switch)
};
inline constexpr EnumTable<VirtualGoalRule, 2> kVirtualGoalRuleNames = {
    {{VirtualGoalRule::kPaper, "paper"}, {VirtualGoalRule::kWorldError, "world_error"}}};
constexpr const auto& NamesOf(VirtualGoalRule) { return kVirtualGoalRuleNames; }

/// An object pose as the controller receives it.
struct PoseMeasurement {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
};

/// Everything a controller is built from (the scenario's `controller:` section, resolved).
struct ControllerContext {
  GraspGains gains;
  Eigen::Vector3d x_d = Eigen::Vector3d::Zero();      ///< goal position
  Eigen::Matrix3d R_d = Eigen::Matrix3d::Identity();  ///< goal attitude
  VirtualFrameKind virtual_frame = VirtualFrameKind::kFingertipAttitudes;
  VirtualGoalRule virtual_goal = VirtualGoalRule::kPaper;
};

/// What one control update sees.
struct ControlInput {
  double t_s;                        ///< simulated time of the update [s]
  const Eigen::VectorXd& q;          ///< joint angles now [rad]
  const model::KinematicsData& kin;  ///< the hand's kinematics now (at q)
  const Eigen::VectorXd& qd;         ///< joint velocities now [rad/s]
  /// The object's pose now, when it is available (absent: lost, stale or not yet seen).
  const std::optional<PoseMeasurement>& measurement;
  /// True when the loop asks, on a copy of the state, what the other mode's torque would have
  /// been (the torque jump at a switch); a controller with memory outside ControllerState must
  /// not update it then.
  bool what_if = false;
};

/// Mutable state carried between control updates.
struct ControllerState {
  ControlMode mode = ControlMode::kGraspOnly;
  std::optional<PoseMeasurement> last;                    ///< last valid measurement
  Eigen::Vector3d x_d_vir = Eigen::Vector3d::Zero();      ///< latched at the loss (eq. 18)
  Eigen::Matrix3d R_d_vir = Eigen::Matrix3d::Identity();  ///< latched at the loss (eq. 20)
  VirtualFrameAnchor anchor;                              ///< for option B
  int switches = 0;                                       ///< object <-> virtual-frame transitions
  /// Free for controllers that need more memory than the fields above (replayed like them).
  Eigen::VectorXd memory;
};

/// What one update produced.
struct ControlOutput {
  ControlTorques torques;
  ControlMode mode = ControlMode::kGraspOnly;
  bool switched = false;                                ///< the mode changed in this update
  ControlTarget target;                                 ///< what the position/attitude terms used
  Eigen::Matrix3d R_vir = Eigen::Matrix3d::Identity();  ///< virtual frame attitude now
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// One control update; changes nothing but `state`.
  virtual ControlOutput Compute(const ControlInput& in, ControllerState* state) const = 0;
};

/// True for an update that crossed between the object and the virtual frame.
inline bool IsObjectVirtualSwitch(ControlMode before, ControlMode after) {
  return (before == ControlMode::kObject && after == ControlMode::kVirtualFrame) ||
         (before == ControlMode::kVirtualFrame && after == ControlMode::kObject);
}

}  // namespace vfg::control
