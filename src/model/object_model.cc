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

// The URDF's inertial against the mesh's at the same mass (both in the mesh frame): COM offset
// per bounding radius and the relative (Frobenius) difference of the inertia tensors.
void WarnIfInertialDisagrees(const ObjectUrdf& u, const MeshMassProperties& mesh, double radius) {
  const double com = (mesh.com - u.inertial->com).norm() / radius;
  const double inertia =
      (mesh.inertia_com - u.inertial->inertia_com).norm() / mesh.inertia_com.norm();
  if (com > kInertialWarnFraction || inertia > kInertialWarnFraction)
    spdlog::warn(
        "{}: the <inertial> disagrees with the mesh's own at {} kg (COM {:.2f} % of the bounding "
        "radius apart, inertia {:.2f} % apart); using the URDF's (`vfgrasp tags {}` prints the "
        "mesh's)",
        u.urdf_file.string(), u.inertial->mass, 100 * com, 100 * inertia, u.urdf_file.string());
}

// The mesh moved into the body frame: p_O = X_OF p_F (nothing done for the identity, so a mesh
// already in its principal frame keeps its exact numbers).
void ExpressInBody(const Eigen::Isometry3d& X_OF, TriangleMesh* mesh) {
  if (X_OF.matrix() == Eigen::Matrix4d::Identity()) return;
  for (Eigen::Vector3d& v : mesh->vertices) v = X_OF * v;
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
  if (u.inertial) WarnIfInertialDisagrees(u, mesh, radius);
  // The URDF's inertial as written (the prism's Table 1), else the mesh's own; both in F.
  const FullMassProperties p =
      u.inertial ? *u.inertial : FullMassProperties{mesh.mass, mesh.com, mesh.inertia_com};
  const Eigen::Isometry3d X_FO = PrincipalFrame(p, radius);
  if (X_FO.matrix() != Eigen::Matrix4d::Identity()) obj.X_OF = X_FO.inverse();
  obj.mass = p.mass;
  const Eigen::Matrix3d R = X_FO.linear();
  obj.inertia_diag = R == Eigen::Matrix3d::Identity()
                         ? Eigen::Vector3d(p.inertia_com.diagonal())
                         : Eigen::Vector3d((R.transpose() * p.inertia_com * R).diagonal());
  ExpressInBody(obj.X_OF, &obj.mesh);
  for (const PlanarFace& f : MergePlanarFaces(obj.mesh)) obj.faces.push_back({f.normal, f.offset});
  return obj;
}

}  // namespace vfg::model
