#pragma once
// Settings of the Bullet world and of the fingertip contact.

#include <Eigen/Core>

#include "core/config_node.h"
#include "sim/soft_contact.h"

namespace vfg::sim {

enum class SolverKind {
  kMlcp,              ///< btMultiBodyMLCPConstraintSolver + Dantzig: exact for the few contact rows
  kSequentialImpulse  ///< btMultiBodyConstraintSolver (projected Gauss-Seidel)
};

struct PhysicsConfig {
  double dt_s = 2.5e-4;                               ///< physics step [s]
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  ///< [m/s^2]; the paper ignores gravity
  SolverKind solver = SolverKind::kMlcp;
  int solver_iterations = 50;  ///< sequential-impulse iterations (also MLCP's fallback)
  ContactParams contact;
};

/// Reads `physics:` and `contact:` mappings (either may be absent: defaults). Validates ranges.
PhysicsConfig ParsePhysicsConfig(const vfg::ConfigNode* physics, const vfg::ConfigNode* contact);

const char* ToString(SolverKind kind);

}  // namespace vfg::sim
