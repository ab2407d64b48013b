#include "control/controller_config.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "control/controller_registry.h"
#include "core/rotation.h"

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
  g.f_d = f_d;
  g.K_p = K_p;
  g.K_o = K_o;
  g.damping = damping;
  g.damping.head(5) *= arm_damping_scale;
  g.damping.tail(g.damping.size() - 5) *= finger_damping_scale;
  for (const model::Fingertip& tip : model.fingertips) g.radii.push_back(tip.radius);
  return g;
}

ControllerContext ControllerConfig::Context(const model::HandArmModel& model) const {
  return {Gains(model), x_d, R_d, virtual_frame, virtual_goal};
}

ControllerConfig ParseControllerConfig(const vfg::ConfigNode& node, int num_dofs) {
  ControllerConfig c = PaperTable2();
  node.Require(
      num_dofs == 18, "damping",
      fmt::format("the controller expects the paper's 18 joints, the model has {}", num_dofs));
  c.rate_hz = node.Get<double>("rate_hz", c.rate_hz);
  node.Require(c.rate_hz > 0.0 && c.rate_hz <= 1e5, "rate_hz", "must be in (0, 1e5] Hz");
  c.f_d = node.Get<double>("f_d", c.f_d);
  node.Require(c.f_d > 0.0, "f_d", "must be > 0 N");
  c.K_p = node.Get<double>("K_p", c.K_p);
  node.Require(c.K_p >= 0.0, "K_p", "must be >= 0");
  c.K_o = node.Get<double>("K_o", c.K_o);
  node.Require(c.K_o >= 0.0, "K_o", "must be >= 0");

  if (auto d = node.MaybeChild("damping")) {
    const struct {
      const char* key;
      int offset, size;
    } groups[] = {{"arm", 0, 5}, {"thumb", 5, 5}, {"finger2", 10, 4}, {"finger3", 14, 4}};
    for (const auto& g : groups) {
      if (!d->Has(g.key)) continue;
      const std::vector<double> v = d->Get<std::vector<double>>(g.key);
      d->Require(static_cast<int>(v.size()) == g.size, g.key,
                 fmt::format("needs {} values, got {}", g.size, v.size()));
      for (int i = 0; i < g.size; ++i) {
        d->Require(v[i] >= 0.0, g.key, "damping must be >= 0");
        c.damping[g.offset + i] = v[i];
      }
    }
    d->Finish();
  }
  c.arm_damping_scale = node.Get<double>("arm_damping_scale", c.arm_damping_scale);
  node.Require(c.arm_damping_scale >= 0.0, "arm_damping_scale", "must be >= 0");
  c.finger_damping_scale = node.Get<double>("finger_damping_scale", c.finger_damping_scale);
  node.Require(c.finger_damping_scale >= 0.0, "finger_damping_scale", "must be >= 0");

  c.x_d = node.Get<Eigen::Vector3d>("x_d", c.x_d);
  if (node.Has("R_d")) c.R_d_given = node.Get<Eigen::Matrix3d>("R_d");
  node.Require(c.R_d_given.determinant() > 0.5, "R_d",
               "must be close to a rotation matrix (det > 0.5)");
  c.R_d = ProjectToSO3(c.R_d_given);
  c.R_d_projection_residual = (c.R_d - c.R_d_given).norm();
  node.Require(c.R_d_projection_residual < 0.05, "R_d",
               fmt::format("is {} (Frobenius) away from the nearest rotation; give it to at least "
                           "two decimals",
                           FormatNumber(c.R_d_projection_residual)));
  if (node.Has("variant")) {
    c.variant = node.Get<std::string>("variant");
    node.Require(FindController(c.variant) != nullptr, "variant",
                 fmt::format("must be a registered controller ({}), got '{}'",
                             fmt::join(ControllerNames(), " | "), c.variant));
    c.variant_given = true;
  }
  c.virtual_frame = node.GetEnum("virtual_frame", c.virtual_frame);
  c.virtual_goal = node.GetEnum("virtual_goal", c.virtual_goal);
  node.Finish();
  return c;
}

}  // namespace vfg::control
