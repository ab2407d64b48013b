#include "cosim/grasp_checks.h"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <cmath>
#include <limits>

#include "model/kinematics.h"

namespace vfg::cosim {

std::string BlownUp(const Termination& limits, const sim::ObjectState& o,
                    const Eigen::VectorXd& qd) {
  if (o.v_WO.norm() > limits.max_object_speed_m_s)
    return fmt::format("object speed {:.3g} m/s exceeds termination.max_object_speed_m_s = {:g}",
                       o.v_WO.norm(), limits.max_object_speed_m_s);
  const double joint = qd.cwiseAbs().maxCoeff();
  if (joint > limits.max_joint_speed_rad_s)
    return fmt::format("joint speed {:.3g} rad/s exceeds termination.max_joint_speed_rad_s = {:g}",
                       joint, limits.max_joint_speed_rad_s);
  return "";
}

EnergyTerms ComputeEnergy(const model::HandArmModel& hand, const model::RigidObjectModel& object,
                          const model::KinematicsData& kin, const sim::Simulation& sim,
                          const control::GraspGains& gains, const control::ControlTarget& target,
                          const Eigen::Vector3d& x_c) {
  EnergyTerms e;
  const sim::ObjectState& o = sim.object();
  const Eigen::Matrix3d& R = o.X_WO.linear();
  const Eigen::Vector3d w_O = R.transpose() * o.w_WO;
  e.kinetic = model::KineticEnergy(hand, kin, sim.qd()) + 0.5 * object.mass * o.v_WO.squaredNorm() +
              0.5 * w_O.dot(object.inertia_diag.cwiseProduct(w_O));
  const double n = static_cast<double>(kin.X_WT.size());
  double sum_r = 0;
  for (double r : gains.radii) sum_r += r;
  for (std::size_t i = 0; i < kin.X_WT.size(); ++i) {
    e.elastic += sim::ContactElasticEnergy(sim.config().contact, sim.contacts()[i].dr);
    e.grasp += 0.5 * gains.f_d / sum_r * (kin.X_WT[i].translation() - x_c).squaredNorm();
  }
  e.position = 0.5 * gains.K_p * n * (target.goal_position - target.position).squaredNorm();
  e.attitude = gains.K_o * n * (3.0 - (target.goal_attitude.transpose() * target.attitude).trace());
  return e;
}

EquilibriumCheck CheckEquilibrium(const sim::Simulation& sim) {
  EquilibriumCheck eq;
  const auto& contacts = sim.contacts();
  const double k = sim.config().contact.stiffness_k;
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  double total = 0;
  for (std::size_t i = 0; i < contacts.size() && i < 3; ++i) {
    const sim::ContactState& c = contacts[i];
    eq.normal_force_N.push_back(c.normal_force);
    eq.k_dr2_N.push_back(c.dr > 0 ? k * c.dr * c.dr : 0.0);
    eq.tangential_over_normal.push_back(c.normal_force > 0
                                            ? c.tangential_force_W.norm() / c.normal_force
                                            : std::numeric_limits<double>::quiet_NaN());
    N.col(static_cast<Eigen::Index>(i)) = c.normal_W;
    total += c.normal_force;
    if (c.normal_force > 0)
      eq.max_law_error =
          std::max(eq.max_law_error, std::abs(c.normal_force - eq.k_dr2_N.back()) / c.normal_force);
  }
  // Pure-normal balance: sum f_i n_i = 0 has the null vector of N = [n_1 n_2 n_3] as solution.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(N, Eigen::ComputeFullV);
  Eigen::Vector3d f = svd.matrixV().col(2);
  if (f.sum() < 0) f = -f;
  f *= total / f.sum();
  for (int i = 0; i < 3 && i < static_cast<int>(contacts.size()); ++i) {
    eq.balance_force_N.push_back(f[i]);
    eq.max_balance_error =
        std::max(eq.max_balance_error, std::abs(eq.normal_force_N[i] - f[i]) / std::abs(f[i]));
  }
  return eq;
}

}  // namespace vfg::cosim
