#include "model/object_urdf.h"

#include <fmt/format.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/mesh_import.h"
#include "model/urdf_util.h"

namespace vfg::model {

namespace {

// How far a computed COM and products of inertia may be from zero for the mesh frame to count
// as principal at the COM (relative to the bounding radius and to the largest moment).
constexpr double kPrincipalTolerance = 1e-6;

}  // namespace

ObjectUrdf ReadObjectUrdf(const std::filesystem::path& urdf_file) {
  const std::string file = urdf_file.string();
  const auto fail = [&](const std::string& why) {
    throw vfg::Error(fmt::format("{}: {}", file, why));
  };
  const urdf::ModelInterfaceSharedPtr urdf = ParseUrdfFile(urdf_file);
  if (urdf->links_.size() != 1) fail("the object URDF must have exactly one link");
  const urdf::LinkConstSharedPtr link = urdf->getRoot();
  ObjectUrdf u;
  u.name = link->name;
  u.urdf_file = std::filesystem::absolute(urdf_file);
  if (link->inertial) {
    if (link->inertial->mass <= 0.0) fail("the object link needs a positive mass");
    u.inertial = ReadDiagonalInertial(*link, file);
  }
  if (link->collision_array.size() != 1 ||
      link->collision_array[0]->geometry->type != urdf::Geometry::MESH)
    fail("the object link needs exactly one mesh collision");
  if (ToIsometry(link->collision_array[0]->origin).matrix() != Eigen::Matrix4d::Identity())
    fail("the collision mesh must sit at the link origin");
  const auto& mesh = static_cast<const urdf::Mesh&>(*link->collision_array[0]->geometry);
  u.mesh_file = urdf_file.parent_path() / mesh.filename;
  u.mesh_scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
  if (!std::filesystem::exists(u.mesh_file))
    fail(fmt::format("mesh '{}' does not exist", u.mesh_file.string()));
  for (const urdf::VisualSharedPtr& v : link->visual_array)
    if (v->material)
      u.rgba = Eigen::Vector4d(v->material->color.r, v->material->color.g, v->material->color.b,
                               v->material->color.a);
  return u;
}

TriangleMesh LoadScaledMesh(const std::filesystem::path& file, const Eigen::Vector3d& scale) {
  MeshGeometry mesh = ImportMesh(file, MeshImportOptions{scale});
  return TriangleMesh{std::move(mesh.vertices), std::move(mesh.triangles)};
}

MassSource ObjectMassSource(const ObjectUrdf& u) {
  return u.inertial ? MassSource::Mass(u.inertial->mass) : MassSource::Density(kDefaultDensity);
}

bool PrincipalAtOrigin(const MeshMassProperties& p, double radius) {
  const Eigen::Matrix3d& I = p.inertia_com;
  const double products = std::max({std::abs(I(0, 1)), std::abs(I(0, 2)), std::abs(I(1, 2))});
  return p.com.norm() <= kPrincipalTolerance * radius &&
         products <= kPrincipalTolerance * I.diagonal().maxCoeff();
}

std::vector<PlanarFace> MergePlanarFaces(const TriangleMesh& mesh) {
  std::vector<PlanarFace> faces;
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d& a = mesh.vertices[tri[0]];
    const Eigen::Vector3d n = mesh.TriangleNormal(t);
    const double offset = n.dot(a);
    const double area = 0.5 * (mesh.vertices[tri[1]] - a).cross(mesh.vertices[tri[2]] - a).norm();
    auto f = std::find_if(faces.begin(), faces.end(), [&](const PlanarFace& f) {
      return f.normal.dot(n) > 1.0 - 1e-9 && std::abs(f.offset - offset) < 1e-9;
    });
    if (f == faces.end()) f = faces.insert(faces.end(), PlanarFace{n, offset, 0.0, 0});
    f->area += area;
    ++f->triangles;
  }
  return faces;
}

}  // namespace vfg::model
