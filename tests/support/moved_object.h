#pragma once
// A copy of the shipped box (assets/objects/box, centred, principal at its centre) whose mesh file
// is moved and turned: the mesh frame F of the copy is off the centre of mass and not principal,
// as BOP models and CAD exports are. X_FB places the box's own (principal) frame B in F.

#include <fmt/format.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <string>

#include "model/object_urdf.h"
#include "support/paper_fixture.h"

namespace vfg::testing {

/// The shipped box's mesh, in its own frame (the centred box).
inline model::TriangleMesh BoxMesh() {
  return model::LoadScaledMesh(Asset("objects/box/box.obj"), Eigen::Vector3d::Ones());
}

/// A moderate turn and shift: the principal axes stay nearest to the axes they came from.
inline Eigen::Isometry3d OffCentrePose() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.031, -0.012, 0.047);
  return X;
}

/// How the copy's URDF gives its mass properties.
enum class CopyInertial {
  kNone,           ///< no <inertial>: computed from the mesh (default density)
  kFullTensor,     ///< origin xyz at the COM, rpy 0, the full tensor in F's axes
  kTurnedDiagonal  ///< origin xyz and rpy of B, the box's diagonal inertia
};

/// Writes DIR/moved.obj (the box's vertices p_F = X_FB p_B, 17 digits) and DIR/moved.urdf with
/// the box's mass and inertia (assets/objects/box/box.urdf) as `inertial` says; returns the URDF.
inline std::filesystem::path WriteMovedBox(const std::filesystem::path& dir,
                                           const Eigen::Isometry3d& X_FB, CopyInertial inertial) {
  const model::TriangleMesh box = BoxMesh();
  std::string obj;
  for (const Eigen::Vector3d& v : box.vertices) {
    const Eigen::Vector3d p = X_FB * v;
    obj += fmt::format("v {:.17g} {:.17g} {:.17g}\n", p.x(), p.y(), p.z());
  }
  for (const auto& t : box.triangles)
    obj += fmt::format("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
  WriteFile(dir / "moved.obj", obj);
  const double mass = 0.0504;
  const Eigen::Vector3d diag(1.05e-05, 1.89e-05, 2.184e-05);  // box.urdf
  const Eigen::Matrix3d& R = X_FB.linear();
  const Eigen::Matrix3d I = R * diag.asDiagonal() * R.transpose();
  const Eigen::Vector3d c = X_FB.translation();
  const Eigen::Vector3d ypr = R.eulerAngles(2, 1, 0);  // R = Rz(y) Ry(p) Rx(r), URDF's rpy
  std::string in;
  if (inertial == CopyInertial::kFullTensor)
    in = fmt::format(
        "<inertial><origin xyz=\"{:.17g} {:.17g} {:.17g}\"/><mass value=\"{}\"/><inertia "
        "ixx=\"{:.17g}\" ixy=\"{:.17g}\" ixz=\"{:.17g}\" iyy=\"{:.17g}\" iyz=\"{:.17g}\" "
        "izz=\"{:.17g}\"/></inertial>",
        c.x(), c.y(), c.z(), mass, I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2));
  if (inertial == CopyInertial::kTurnedDiagonal)
    in = fmt::format(
        "<inertial><origin xyz=\"{:.17g} {:.17g} {:.17g}\" rpy=\"{:.17g} {:.17g} {:.17g}\"/>"
        "<mass value=\"{}\"/><inertia ixx=\"{:.17g}\" ixy=\"0\" ixz=\"0\" iyy=\"{:.17g}\" "
        "iyz=\"0\" izz=\"{:.17g}\"/></inertial>",
        c.x(), c.y(), c.z(), ypr[2], ypr[1], ypr[0], mass, diag.x(), diag.y(), diag.z());
  return WriteFile(dir / "moved.urdf",
                   "<robot name=\"moved\"><link name=\"moved\">" + in +
                       "<collision><geometry><mesh filename=\"moved.obj\"/></geometry>"
                       "</collision></link></robot>");
}

}  // namespace vfg::testing
