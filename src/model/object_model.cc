#include "model/object_model.h"

#include <fmt/format.h>
#include <urdf_parser/urdf_parser.h>

#include "core/error.h"
#include "model/urdf_util.h"

namespace vfg::model {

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
  const std::string file = urdf_file.string();
  const auto fail = [&](const std::string& why) {
    throw vfg::Error(fmt::format("{}: {}", file, why));
  };
  const urdf::ModelInterfaceSharedPtr urdf = ParseUrdfFile(urdf_file);
  if (urdf->links_.size() != 1) fail("the object URDF must have exactly one link");
  const urdf::LinkConstSharedPtr link = urdf->getRoot();

  RigidObjectModel obj;
  obj.name = link->name;
  obj.urdf_file = std::filesystem::absolute(urdf_file);
  if (!link->inertial || link->inertial->mass <= 0.0) fail("the object link needs a positive mass");
  const MassProperties mp = ReadDiagonalInertial(*link, file);
  if (mp.com.norm() > 1e-12)
    fail("the inertial origin must be the link origin (body frame at the centre of mass)");
  obj.mass = mp.mass;
  obj.inertia_diag = mp.inertia_diag;

  if (link->collision_array.size() != 1 ||
      link->collision_array[0]->geometry->type != urdf::Geometry::MESH)
    fail("the object link needs exactly one mesh collision");
  if (ToIsometry(link->collision_array[0]->origin).matrix() != Eigen::Matrix4d::Identity())
    fail("the collision mesh must sit at the link origin");
  const auto& mesh = static_cast<const urdf::Mesh&>(*link->collision_array[0]->geometry);
  obj.mesh_file = urdf_file.parent_path() / mesh.filename;
  if (!std::filesystem::exists(obj.mesh_file))
    fail(fmt::format("mesh '{}' does not exist", obj.mesh_file.string()));
  obj.mesh = LoadObj(obj.mesh_file);
  for (const urdf::VisualSharedPtr& v : link->visual_array)
    if (v->material)
      obj.rgba = Eigen::Vector4d(v->material->color.r, v->material->color.g, v->material->color.b,
                                 v->material->color.a);

  // Merge coplanar triangles into faces.
  for (int t = 0; t < static_cast<int>(obj.mesh.triangles.size()); ++t) {
    const Eigen::Vector3d n = obj.mesh.TriangleNormal(t);
    const double offset = n.dot(obj.mesh.vertices[obj.mesh.triangles[t][0]]);
    bool merged = false;
    for (const ObjectFace& f : obj.faces)
      merged = merged || (f.normal.dot(n) > 1.0 - 1e-9 && std::abs(f.offset - offset) < 1e-9);
    if (!merged) obj.faces.push_back({n, offset});
  }
  return obj;
}

}  // namespace vfg::model
