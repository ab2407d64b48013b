#pragma once
// The controller's settings as a scenario gives them: Table 2 values, the deviations from them
// (each an explicit field), and the control rate.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "control/controller.h"
#include "control/grasp_controller.h"
#include "core/config_node.h"
#include "core/field_list.h"
#include "core/rotation.h"
#include "model/hand_arm_model.h"
#include "model/joint_groups.h"

namespace vfg::control {

struct ControllerConfig : GainValues {
  double rate_hz = 1000.0;  ///< control rate; torques are held between updates
  /// Joint damping C per group in joint order: arm (5), thumb (5), finger 2 (4), finger 3 (4).
  Eigen::VectorXd damping;
  /// Deviations from Table 2: multipliers on the arm's and on all fingers' damping.
  double arm_damping_scale = 1.0;
  double finger_damping_scale = 1.0;
  Eigen::Vector3d x_d = Eigen::Vector3d(0.100, 0.500, 0.700);
  /// R_d as given (Table 2 prints it to two decimals) and its projection onto SO(3), which is
  /// the goal.
  GivenRotation R_d;
  /// The registered controller (control/controller_registry.h) that runs; `variant_given` is
  /// false when the scenario left it to its default (paper with a camera, oracle without).
  std::string variant = "paper";
  bool variant_given = false;
  /// The virtual frame option and the R_d,vir rule (for the paper's controller).
  VirtualFrameKind virtual_frame = VirtualFrameKind::kFingertipAttitudes;
  VirtualGoalRule virtual_goal = VirtualGoalRule::kPaper;

  /// The field list (core/field_list.h).
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("rate_hz", s.rate_hz, AboveUpTo(0, 1e5, "Hz"));
    GainValues::Fields(s, v);
    auto damping_per_group = model::GroupSectionOf(s.damping, AtLeast(0));
    v.Section("damping", damping_per_group);
    v("R_d", s.R_d);
    v("arm_damping_scale", s.arm_damping_scale, AtLeast(0));
    v("finger_damping_scale", s.finger_damping_scale, AtLeast(0));
    v("x_d", s.x_d);
    v("variant", s.variant);
    v("virtual_frame", s.virtual_frame);
    v("virtual_goal", s.virtual_goal);
  }
  /// A damping value per joint, a registered variant.
  void Check(FieldChecker& c) const;
  /// Checks a config built in code (throws vfg::Error "controller.KEY ...: reason").
  void Validate() const;

  /// Gains in the form the control law takes (scales applied, radii from the model).
  GraspGains Gains(const model::HandArmModel& model) const;
  /// What the controller is built from.
  ControllerContext Context(const model::HandArmModel& model) const;
};

/// Table 2 of the paper, exactly as printed (R_d not yet projected).
ControllerConfig PaperTable2();

/// Reads `controller:` over the Table 2 defaults. The damping lists are `damping: {arm: [..5],
/// thumb: [..5], finger2: [..4], finger3: [..4]}`; R_d is projected to the nearest rotation.
/// `variant` (a registered controller: paper | hold_last | grasp_only | oracle | yours),
/// `virtual_frame` (attitudes | positions | attitudes_from_object) and `virtual_goal`
/// (paper | world_error) choose the behaviour without the object's pose.
ControllerConfig ParseControllerConfig(const vfg::ConfigNode& node, int num_dofs);

}  // namespace vfg::control
