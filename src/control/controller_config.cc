#include "control/controller_config.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "control/controller_registry.h"
#include "core/rotation.h"
#include "model/joint_groups.h"

namespace vfg::control {

ControllerConfig PaperTable2() {
  ControllerConfig c;
  c.damping.resize(18);
  c.damping << 1.003e-1, 0.651e-1, 0.735e-1, 0.278e-1, 0.177e-1,  // C_a
      0.606e-2, 0.687e-2, 0.786e-2, 0.642e-2, 0.198e-2,           // C_1 (thumb)
      0.468e-2, 0.780e-2, 0.318e-2, 0.099e-2,                     // C_2
      0.648e-2, 0.780e-2, 0.318e-2, 0.099e-2;                     // C_3
  Eigen::Matrix3d R_d;
  R_d << 0.88, -0.32, -0.34, 0.34, 0.94, 0.00, 0.32, -0.12, 0.94;
  c.R_d = GivenRotation::Of(R_d);
  return c;
}

GraspGains ControllerConfig::Gains(const model::HandArmModel& model) const {
  GraspGains g;
  static_cast<GainValues&>(g) = *this;
  g.damping = damping;
  const int arm = model::kArmGroup.size;
  g.damping.head(arm) *= arm_damping_scale;
  g.damping.tail(g.damping.size() - arm) *= finger_damping_scale;
  for (const model::Fingertip& tip : model.fingertips) g.radii.push_back(tip.radius);
  return g;
}

ControllerContext ControllerConfig::Context(const model::HandArmModel& model) const {
  return {Gains(model), x_d, R_d.rotation, virtual_frame, virtual_goal};
}

void ControllerConfig::Check(FieldChecker& c) const {
  c.Require(damping.size() == model::kPaperJointCount, "damping",
            fmt::format("needs {} values", model::kPaperJointCount));
  c.Require(FindController(variant) != nullptr, "variant",
            fmt::format("must be a registered controller ({}), got '{}'",
                        fmt::join(ControllerNames(), " | "), variant));
}

void ControllerConfig::Validate() const { ValidateFields(*this, "controller"); }

ControllerConfig ParseControllerConfig(const vfg::ConfigNode& node, int num_dofs) {
  ControllerConfig c = PaperTable2();
  node.Require(
      num_dofs == model::kPaperJointCount, "damping",
      fmt::format("the controller expects the paper's 18 joints, the model has {}", num_dofs));
  c.variant_given = node.Has("variant");
  ReadFields(node, c);
  return c;
}

}  // namespace vfg::control
