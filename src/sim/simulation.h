#pragma once
// The Bullet co-simulation of the hand-arm and the object. Bullet stays behind this header.
//
// Each Step():
//   1. Bullet's narrowphase (GJK, sphere vs. the object's convex hull, or vs. each convex piece
//      of a non-convex object) gives each fingertip's signed distance, normal and contact
//      centre at the current state: the nearest piece's, one contact per fingertip;
//   2. the soft-tip normal force f = k dr^2 + xi dr' is applied to tip and object (explicit);
//   3. rolling/no-spin constraints with Coulomb-type bounds from f are posted for Bullet's
//      multibody solver; joint torques u are applied;
//   4. btMultiBodyDynamicsWorld advances one step of dt (Featherstone + constraint solve).
// Only fingertip-object pairs interact (the paper's model); nothing else collides.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "core/time.h"
#include "model/hand_arm_model.h"
#include "model/object_model.h"
#include "sim/convex_decomposition.h"
#include "sim/physics_config.h"

namespace vfg::sim {

/// Ground-truth state of the free object (centre of mass frame).
struct ObjectState {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  Eigen::Vector3d v_WO = Eigen::Vector3d::Zero();  ///< linear velocity of the CoM [m/s]
  Eigen::Vector3d w_WO = Eigen::Vector3d::Zero();  ///< angular velocity, world frame [rad/s]
};

/// One fingertip's contact as used in the last step.
struct ContactState {
  bool in_contact = false;
  double dr = 0.0;            ///< deformation r - distance(centre, object) [m]; < 0 is a gap
  double dr_dot = 0.0;        ///< deformation rate [m/s]
  double normal_force = 0.0;  ///< f [N]
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();  ///< object's outward normal
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();   ///< contact centre on the object surface
  Eigen::Vector3d tangential_force_W = Eigen::Vector3d::Zero();  ///< on the tip, from rows [N]
  double spin_torque = 0.0;           ///< about the normal, on the tip [N m]
  bool tangential_saturated = false;  ///< the friction bound was reached (slip possible)
};

class Simulation {
 public:
  Simulation(const model::HandArmModel& hand, const model::RigidObjectModel& object,
             const PhysicsConfig& config);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Sets the full state and time 0.
  void Reset(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const ObjectState& object);

  /// Joint torques applied from the next step on (zero-order hold) [N m].
  void SetJointTorques(const Eigen::VectorXd& u);

  /// Advances one physics step of config().dt_s.
  void Step();

  TimeUs time_us() const;
  TimeUs dt_us() const;
  const PhysicsConfig& config() const;
  const Eigen::VectorXd& q() const;
  const Eigen::VectorXd& qd() const;
  const ObjectState& object() const;
  /// Contacts evaluated at the start of the last step (or at Reset), one per fingertip.
  const std::vector<ContactState>& contacts() const;
  /// Steps in which some contact's tangential bound was reached.
  long long slip_steps() const;
  /// The object's collision pieces: its hull if convex, else its convex decomposition (for a
  /// non-convex mesh only, its hull volumes are filled in).
  const ObjectCollision& object_collision() const;

  /// Bullet's own pose of body b's frame (for cross-checking our kinematics).
  Eigen::Isometry3d BulletBodyPose(int body) const;
  /// Centre of fingertip f's collision sphere as Bullet places it (for cross-checking).
  Eigen::Vector3d BulletFingertipCentre(int f) const;
  /// Contact geometry evaluated now (without stepping), for tests and diagnostics.
  std::vector<ContactState> QueryContacts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vfg::sim
