#include "sim/physics_config.h"

#include <fmt/format.h>

#include "core/time.h"

namespace vfg::sim {

const char* ToString(SolverKind kind) {
  return kind == SolverKind::kMlcp ? "mlcp" : "sequential_impulse";
}

PhysicsConfig ParsePhysicsConfig(const vfg::ConfigNode* physics, const vfg::ConfigNode* contact) {
  PhysicsConfig c;
  if (physics) {
    const vfg::ConfigNode& p = *physics;
    c.dt_s = p.GetSeconds("dt_s", c.dt_s, 0.0);
    p.Require(c.dt_s >= 1e-6 && c.dt_s <= 0.01, "dt_s", "must be in [1e-6, 0.01] s");
    p.Require(IsWholeMicroseconds(c.dt_s), "dt_s", "must be a whole number of microseconds");
    c.gravity = p.Get<Eigen::Vector3d>("gravity", c.gravity);
    const std::string solver = p.Get<std::string>("solver", ToString(c.solver));
    if (solver == "mlcp")
      c.solver = SolverKind::kMlcp;
    else if (solver == "sequential_impulse")
      c.solver = SolverKind::kSequentialImpulse;
    else
      p.Fail("solver", fmt::format("must be 'mlcp' or 'sequential_impulse', got '{}'", solver));
    c.solver_iterations = p.Get<int>("solver_iterations", c.solver_iterations);
    p.Require(c.solver_iterations >= 1 && c.solver_iterations <= 10000, "solver_iterations",
              "must be in [1, 10000]");
    p.Finish();
  }
  if (contact) {
    const vfg::ConfigNode& k = *contact;
    ContactParams& cp = c.contact;
    cp.stiffness_k = k.Get<double>("stiffness_k", cp.stiffness_k);
    k.Require(cp.stiffness_k > 0.0, "stiffness_k", "must be > 0 N/m^2");
    bool ok = true;
    const std::string law = k.Get<std::string>("damping_law", ToString(cp.damping_law));
    cp.damping_law = ParseContactDampingLaw(law, &ok);
    k.Require(ok, "damping_law", fmt::format("must be 'area', 'printed' or 'none', got '{}'", law));
    cp.damping_c = k.Get<double>("damping_c", cp.damping_c);
    k.Require(cp.damping_c >= 0.0, "damping_c", "must be >= 0");
    cp.friction_mu = k.Get<double>("friction_mu", cp.friction_mu);
    k.Require(cp.friction_mu > 0.0, "friction_mu", "must be > 0 (rolling needs friction)");
    cp.spin_mu_m = k.Get<double>("spin_mu_m", cp.spin_mu_m);
    k.Require(cp.spin_mu_m >= 0.0, "spin_mu_m", "must be >= 0 m");
    cp.rolling_mu_m = k.Get<double>("rolling_mu_m", cp.rolling_mu_m);
    k.Require(cp.rolling_mu_m >= 0.0, "rolling_mu_m", "must be >= 0 m");
    k.Finish();
  }
  return c;
}

}  // namespace vfg::sim
