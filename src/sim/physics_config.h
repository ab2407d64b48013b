#pragma once
// Settings of the Bullet world and of the fingertip contact.

#include <Eigen/Core>

#include "core/config_node.h"
#include "core/enum_names.h"
#include "sim/soft_contact.h"

namespace vfg::sim {

enum class SolverKind {
  kMlcp,              ///< btMultiBodyMLCPConstraintSolver + Dantzig: exact for the few contact rows
  kSequentialImpulse  ///< btMultiBodyConstraintSolver (projected Gauss-Seidel)
};
inline constexpr EnumTable<SolverKind, 2> kSolverKindNames = {
    {{SolverKind::kMlcp, "mlcp"}, {SolverKind::kSequentialImpulse, "sequential_impulse"}}};
constexpr const auto& NamesOf(SolverKind) { return kSolverKindNames; }

struct PhysicsConfig {
  double dt_s = 2.5e-4;                               ///< physics step [s]
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  ///< [m/s^2]; the paper ignores gravity
  SolverKind solver = SolverKind::kMlcp;
  int solver_iterations = 50;  ///< sequential-impulse iterations (also MLCP's fallback)
  ContactParams contact;       ///< the scenario's `contact:` section (beside `physics:`)

  /// The field list (core/field_list.h): the scenario's `physics:` keys.
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("dt_s", s.dt_s, Between(1e-6, 0.01, "s").Seconds());
    v("gravity", s.gravity);
    v("solver", s.solver);
    v("solver_iterations", s.solver_iterations, Between(1, 10000));
  }
  void Check(FieldChecker& c) const;
};

}  // namespace vfg::sim
