#include "model/object_model.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>

#include "core/error.h"
#include "model/mesh_checks.h"
#include "model/object_urdf.h"

namespace vfg::model {

namespace {

// Disagreement between a URDF <inertial> and the mesh's own above which a warning is printed.
constexpr double kInertialWarnFraction = 0.01;

Eigen::Matrix3d Diagonal(const Eigen::Vector3d& d) { return d.asDiagonal(); }

// The URDF's inertial against the mesh's at the same mass: COM offset per bounding radius and
// the relative (Frobenius) difference of the inertia tensors.
void WarnIfInertialDisagrees(const ObjectUrdf& u, const MeshMassProperties& mesh, double radius) {
  const double com = (mesh.com - u.inertial->com).norm() / radius;
  const double inertia =
      (mesh.inertia_com - Diagonal(u.inertial->inertia_diag)).norm() / mesh.inertia_com.norm();
  if (com > kInertialWarnFraction || inertia > kInertialWarnFraction)
    spdlog::warn(
        "{}: the <inertial> disagrees with the mesh's own at {} kg (COM {:.2f} % of the bounding "
        "radius apart, inertia {:.2f} % apart); using the URDF's (`vfgrasp tags {}` prints the "
        "mesh's)",
        u.urdf_file.string(), u.inertial->mass, 100 * com, 100 * inertia, u.urdf_file.string());
}

}  // namespace

int RigidObjectModel::NearestFace(const Eigen::Vector3d& normal_O) const {
  int best = -1;
  double best_dot = -2.0;
  for (int i = 0; i < static_cast<int>(faces.size()); ++i) {
    const double d = faces[i].normal.dot(normal_O);
    if (d > best_dot) best_dot = d, best = i;
  }
  return best;
}

RigidObjectModel LoadObjectUrdf(const std::filesystem::path& urdf_file) {
  const ObjectUrdf u = ReadObjectUrdf(urdf_file);
  RigidObjectModel obj;
  obj.name = u.name;
  obj.urdf_file = u.urdf_file;
  obj.mesh_file = u.mesh_file;
  obj.rgba = u.rgba;
  obj.mesh = LoadScaledMesh(u.mesh_file, u.mesh_scale);
  const MeshMassProperties mesh =
      CheckSolidMesh(obj.mesh, ObjectMassSource(u), u.mesh_file.string());
  const double radius = BoundingRadius(obj.mesh, mesh.com);
  if (u.inertial) {
    if (u.inertial->com.norm() > 1e-12)
      throw vfg::Error(
          fmt::format("{}: the inertial origin must be the link origin (body frame at "
                      "the centre of mass)",
                      urdf_file.string()));
    WarnIfInertialDisagrees(u, mesh, radius);
    obj.mass = u.inertial->mass;  // as written (the prism's Table 1)
    obj.inertia_diag = u.inertial->inertia_diag;
  } else {
    if (!PrincipalAtOrigin(mesh, radius))
      throw vfg::Error(fmt::format(
          "{}: the mesh frame is not principal at the centre of mass (COM ({:.6g}, {:.6g}, "
          "{:.6g}) m, or products of inertia); vfgrasp does not support that yet: move and turn "
          "the mesh into its principal frame at the COM (`vfgrasp tags {}` prints both)",
          u.mesh_file.string(), mesh.com.x(), mesh.com.y(), mesh.com.z(), u.mesh_file.string()));
    obj.mass = mesh.mass;
    obj.inertia_diag = mesh.inertia_com.diagonal();
  }
  for (const PlanarFace& f : MergePlanarFaces(obj.mesh)) obj.faces.push_back({f.normal, f.offset});
  return obj;
}

}  // namespace vfg::model
