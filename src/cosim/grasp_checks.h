#pragma once
// Physical checks of a grasp in progress: the closed loop's energy terms,
// the force balance at the end of a run, and whether the state has blown up.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "control/controller.h"
#include "core/record_fields.h"
#include "cosim/scenario.h"
#include "model/hand_arm_model.h"
#include "model/object_model.h"
#include "sim/simulation.h"

namespace vfg::cosim {

/// Potential and kinetic energy terms of the closed loop [J].
struct EnergyTerms {
  double kinetic = 0, elastic = 0, grasp = 0, position = 0, attitude = 0;
  double total() const { return kinetic + elastic + grasp + position + attitude; }
};

EnergyTerms ComputeEnergy(const model::HandArmModel& hand, const model::RigidObjectModel& object,
                          const model::KinematicsData& kin, const sim::Simulation& sim,
                          const control::GraspGains& gains, const control::ControlTarget& target,
                          const Eigen::Vector3d& x_c);

/// Forces at the end of a run, compared with the soft-tip law and the pure-normal balance.
struct EquilibriumCheck {
  std::vector<double> normal_force_N;          ///< f_i
  std::vector<double> k_dr2_N;                 ///< k dr_i^2
  std::vector<double> balance_force_N;         ///< forces with sum f_i n_i = 0 and the same total
  std::vector<double> tangential_over_normal;  ///< |f_t,i| / f_i
  double max_law_error = 0.0;                  ///< max_i |f_i - k dr_i^2| / f_i
  double max_balance_error = 0.0;              ///< max_i |f_i - balance_i| / balance_i

  // summary.json's equilibrium block, one line each (core/record_fields.h).
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("normal_force_N", s.normal_force_N);
    v("k_dr2_N", s.k_dr2_N);
    v("pure_normal_balance_N", s.balance_force_N);
    v("tangential_over_normal", s.tangential_over_normal);
    v("max_law_error", s.max_law_error);
    v("max_balance_error", s.max_balance_error);
  }
};

EquilibriumCheck CheckEquilibrium(const sim::Simulation& sim);

/// Why the state has blown up (speeds beyond the termination limits), or "" if it has not.
std::string BlownUp(const Termination& limits, const sim::ObjectState& o,
                    const Eigen::VectorXd& qd);

}  // namespace vfg::cosim
