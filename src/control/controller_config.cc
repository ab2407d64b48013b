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
  c.R_d_given << 0.88, -0.32, -0.34, 0.34, 0.94, 0.00, 0.32, -0.12, 0.94;
  c.R_d = ProjectToSO3(c.R_d_given);
  c.R_d_projection_residual = (c.R_d - c.R_d_given).norm();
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
  return {Gains(model), x_d, R_d, virtual_frame, virtual_goal};
}

void ControllerConfig::Check(FieldChecker& c) const {
  c.Require(damping.size() == model::kPaperJointCount && (damping.array() >= 0.0).all(), "damping",
            fmt::format("needs {} values >= 0", model::kPaperJointCount));
  c.Require(R_d_given.determinant() > 0.5, "R_d", "must be close to a rotation matrix (det > 0.5)");
  c.Require(R_d_projection_residual < 0.05, "R_d",
            fmt::format("is {} (Frobenius) away from the nearest rotation; give it to at least "
                        "two decimals",
                        FormatNumber(R_d_projection_residual)));
  c.Require(FindController(variant) != nullptr, "variant",
            fmt::format("must be a registered controller ({}), got '{}'",
                        fmt::join(ControllerNames(), " | "), variant));
}

void ControllerConfig::Validate() const { ValidateFields(*this, "controller"); }

namespace {

// `damping: {arm: [..5], thumb: [..5], ...}` over the Table 2 values.
void ReadDamping(const vfg::ConfigNode& d, Eigen::VectorXd* damping) {
  for (const model::JointGroup& g : model::kPaperJointGroups) {
    if (!d.Has(g.name)) continue;
    const std::vector<double> v = d.Get<std::vector<double>>(g.name);
    d.Require(static_cast<int>(v.size()) == g.size, g.name,
              fmt::format("needs {} values, got {}", g.size, v.size()));
    for (int i = 0; i < g.size; ++i) {
      d.Require(v[i] >= 0.0, g.name, "damping must be >= 0");
      (*damping)[g.offset + i] = v[i];
    }
  }
  d.Finish();
}

}  // namespace

ControllerConfig ParseControllerConfig(const vfg::ConfigNode& node, int num_dofs) {
  ControllerConfig c = PaperTable2();
  node.Require(
      num_dofs == model::kPaperJointCount, "damping",
      fmt::format("the controller expects the paper's 18 joints, the model has {}", num_dofs));
  c.variant_given = node.Has("variant");
  ReadListedFields(node, c);
  if (auto d = node.MaybeChild("damping")) ReadDamping(*d, &c.damping);
  if (node.Has("R_d")) c.R_d_given = node.Get<Eigen::Matrix3d>("R_d");
  c.R_d = ProjectToSO3(c.R_d_given);
  c.R_d_projection_residual = (c.R_d - c.R_d_given).norm();
  CheckFieldsAt(node, c);
  node.Finish();
  return c;
}

}  // namespace vfg::control
