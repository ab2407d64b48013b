#pragma once
// Description of the hand-arm: a fixed-base tree of revolute joints with rigid bodies, loaded
// from URDF with urdfdom. Constant after loading (the mutable state lives elsewhere).
//
// Conventions. Joint i moves body i; q[i] is its angle and joints are stored in the controller's
// order (for the paper: q_a1..q_a5, q_11..q_15, q_21..q_24, q_31..q_34). Each body frame B is the
// URDF child-link frame of its joint; links attached by fixed joints are merged into the body
// they hang from. Fingertip i is a sphere whose centre x_0i and attitude R_0i are the frame
// X_BT of its URDF link, rigidly attached to a body.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "model/visual.h"

namespace vfg::model {

/// Mass properties and looks of one rigid body.
struct Body {
  std::string name;   ///< URDF link name
  double mass = 0.0;  ///< [kg]; 0 for massless frames between co-located joints
  Eigen::Vector3d com_B = Eigen::Vector3d::Zero();         ///< centre of mass in the body frame [m]
  Eigen::Vector3d inertia_diag = Eigen::Vector3d::Zero();  ///< about the CoM, body axes [kg m^2]
  std::vector<VisualGeometry> visuals;
};

/// A revolute joint.
struct Joint {
  std::string name;
  int parent = -1;  ///< parent body index, -1 = the fixed base
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  ///< joint frame in the parent body frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit axis in the joint (= child body) frame
};

/// A hemispherical (modelled as spherical) soft fingertip.
struct Fingertip {
  std::string link_name;
  int body = -1;                                           ///< body the tip is rigidly attached to
  Eigen::Isometry3d X_BT = Eigen::Isometry3d::Identity();  ///< tip frame: origin = sphere centre
  double radius = 0.0;                                     ///< [m]
  std::vector<int> chain;                                  ///< joints that move this tip, ascending
};

/// The whole hand-arm description.
struct HandArmModel {
  std::string name;
  std::filesystem::path urdf_file;
  Body base;                          ///< fixed to the world at the origin
  std::vector<Joint> joints;          ///< controller order
  std::vector<Body> bodies;           ///< bodies[i] moves with joints[i]
  std::vector<Fingertip> fingertips;  ///< in finger order (thumb first)

  int num_dofs() const { return static_cast<int>(joints.size()); }
  /// Index of the joint named `name`, or -1.
  int JointIndex(const std::string& name) const;
  /// Index of the body (URDF link) named `name`, or -1 (merged links resolve to their body).
  int BodyIndex(const std::string& name) const;
  /// All URDF link names merged into each body (bodies first, then the base as index -1).
  std::vector<std::pair<std::string, int>> link_to_body;
};

/// Loads a hand-arm URDF. `joint_order` lists every movable joint exactly once, parents before
/// children; `fingertip_links` names the links carrying the fingertip spheres (each must have one
/// sphere collision and hang from a body through fixed joints). Only fingertip spheres may have
/// collision geometry; inertias must be diagonal in the link frame. Throws vfg::Error naming the
/// file and the offending element.
HandArmModel LoadHandArmUrdf(const std::filesystem::path& urdf_file,
                             const std::vector<std::string>& joint_order,
                             const std::vector<std::string>& fingertip_links);

}  // namespace vfg::model
