#pragma once
// Mode switching between the object (eqs. 11-15) and the virtual frame (eqs. 16-20) as the
// object's pose becomes unavailable and available again, plus the baselines vfgrasp compares
// the paper's scheme with. The state is explicit, so a run can be replayed.
//
// Variants while the pose is unavailable:
//   paper       latch x_d,vir = x_c + (x_d - x), R_d,vir = R_vir R^T R_d from the last valid
//               measurement (eqs. 18, 20) and drive the virtual frame (eqs. 16, 17, 19)
//   hold_last   keep using the last valid measurement in eqs. 14-15
//   grasp_only  u_s alone
//   oracle      never unavailable (the caller feeds the true pose)
// Before the first measurement arrives, every variant applies u_s alone.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "control/grasp_controller.h"
#include "control/virtual_frame.h"
#include "model/kinematics.h"

namespace vfg::control {

enum class ControllerVariant { kPaper, kHoldLast, kGraspOnly, kOracle };
ControllerVariant ParseControllerVariant(const std::string& name, bool* ok);
const char* ToString(ControllerVariant v);

/// What the position and attitude terms act on in a control update.
enum class ControlMode {
  kObject,        ///< the measured object (eqs. 14-15)
  kVirtualFrame,  ///< the virtual frame (eqs. 17, 19)
  kStaleObject,   ///< the last measurement, held (hold_last)
  kGraspOnly,     ///< no target: u = u_s
};
const char* ToString(ControlMode m);

/// How R_d,vir is latched.
enum class VirtualGoalRule {
  kPaper,       ///< eq. 20: R_vir R^T R_d (keeps the body-frame error)
  kWorldError,  ///< R_d R^T R_vir (keeps the world-frame error: u_o continuous at the switch)
};
VirtualGoalRule ParseVirtualGoalRule(const std::string& name, bool* ok);
const char* ToString(VirtualGoalRule r);

struct SwitchingConfig {
  ControllerVariant variant = ControllerVariant::kPaper;
  VirtualFrameKind virtual_frame = VirtualFrameKind::kFingertipAttitudes;
  VirtualGoalRule virtual_goal = VirtualGoalRule::kPaper;
};

/// An object pose as the controller receives it.
struct PoseMeasurement {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
};

/// Mutable state carried between control updates.
struct SwitchingState {
  ControlMode mode = ControlMode::kGraspOnly;
  std::optional<PoseMeasurement> last;                    ///< last valid measurement
  Eigen::Vector3d x_d_vir = Eigen::Vector3d::Zero();      ///< latched at the loss (eq. 18)
  Eigen::Matrix3d R_d_vir = Eigen::Matrix3d::Identity();  ///< latched at the loss (eq. 20)
  VirtualFrameAnchor anchor;                              ///< for option B
  int switches = 0;                                       ///< object <-> virtual-frame transitions
};

/// What one update did (for logging).
struct SwitchingOutput {
  ControlMode mode = ControlMode::kGraspOnly;
  bool switched = false;                                ///< the mode changed in this update
  ControlTarget target;                                 ///< what the position/attitude terms used
  Eigen::Matrix3d R_vir = Eigen::Matrix3d::Identity();  ///< virtual frame attitude now
};

class SwitchingController {
 public:
  SwitchingController(const GraspGains& gains, const SwitchingConfig& config,
                      const Eigen::Vector3d& x_d, const Eigen::Matrix3d& R_d);

  /// One control update. `measurement` is present when the pose is available now.
  void Update(const model::KinematicsData& kin, const Eigen::VectorXd& qd,
              const std::optional<PoseMeasurement>& measurement, SwitchingState* state,
              ControlTorques* torques, SwitchingOutput* out) const;

  const SwitchingConfig& config() const { return config_; }
  const GraspGains& gains() const { return gains_; }

 private:
  GraspGains gains_;
  SwitchingConfig config_;
  Eigen::Vector3d x_d_;
  Eigen::Matrix3d R_d_;
};

}  // namespace vfg::control
