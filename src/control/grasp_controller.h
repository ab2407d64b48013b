#pragma once
// The paper's controller (Kawamura et al., eqs. 11-20), free of any simulator or camera.
//
//   u   = u_s + u_p + u_o                                                    (11), (16)
//   u_s = f_d / (sum_i r_i) * sum_j J_0j^T (x_c - x_0j) - C q'               (12)
//   x_c = (1/N) sum_i x_0i                                                   (13)
//   u_p = K_p sum_j J_0j^T (x_d - x)                                         (14), (17)
//   u_o = K_o sum_i J_Oi^T sum_k (r_k x r_kd)                                (15), (19)
//
// Eqs. 14-15 act on the measured object (x, R -> x_d, R_d); eqs. 17 and 19 have the same form
// with the virtual frame (x_c, R_vir -> x_d,vir, R_d,vir). A ControlTarget carries either.

#include <Eigen/Core>
#include <vector>

#include "core/field_list.h"
#include "model/hand_arm_model.h"
#include "model/kinematics.h"

namespace vfg::control {

/// The scalar gains of Table 2. Its field list names each once: a scenario's `controller:` reads
/// and echoes them, the Python module shows them; a new gain is one line here (+ its use).
struct GainValues {
  double f_d = 10.0;   ///< desired grasping force [N]
  double K_p = 4.762;  ///< position gain
  double K_o = 0.238;  ///< attitude gain

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("f_d", s.f_d, Above(0, "N"));
    v("K_p", s.K_p, AtLeast(0));
    v("K_o", s.K_o, AtLeast(0));
  }
};

/// The gains, damping (Table 2) and the fingertip radii r_i.
struct GraspGains : GainValues {
  Eigen::VectorXd damping;    ///< diagonal of C, one per joint [N m s/rad]
  std::vector<double> radii;  ///< fingertip radii r_i [m]
};

/// What the position and attitude terms drive: a frame (position, attitude) toward a goal.
struct ControlTarget {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();           ///< x (or x_c)
  Eigen::Matrix3d attitude = Eigen::Matrix3d::Identity();       ///< R (or R_vir)
  Eigen::Vector3d goal_position = Eigen::Vector3d::Zero();      ///< x_d (or x_d,vir)
  Eigen::Matrix3d goal_attitude = Eigen::Matrix3d::Identity();  ///< R_d (or R_d,vir)
};

/// The torque and its parts (kept for logging).
struct ControlTorques {
  Eigen::VectorXd u, u_s, u_p, u_o;
  Eigen::Vector3d x_c = Eigen::Vector3d::Zero();
};

/// Centroid of the fingertip centres, eq. 13.
Eigen::Vector3d FingertipCentroid(const model::KinematicsData& kin);

/// e = sum_k r_k x r_kd for attitude R and goal R_d (columns r_k); = 2 sin(theta) k for the
/// rotation (theta, k) that takes R to R_d, expressed in the world.
Eigen::Vector3d AttitudeError(const Eigen::Matrix3d& R, const Eigen::Matrix3d& R_d);

/// Evaluates eqs. 11-15 (or 16-19 with a virtual-frame target). `out` is resized on first use.
void ComputeGraspTorques(const GraspGains& gains, const model::KinematicsData& kin,
                         const Eigen::VectorXd& qd, const ControlTarget& target,
                         ControlTorques* out);

}  // namespace vfg::control
