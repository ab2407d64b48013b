#include "model/mesh_checks.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "core/error.h"

namespace vfg::model {

namespace {

[[noreturn]] void Fail(const std::string& file, const std::string& why) {
  throw vfg::Error(fmt::format("{}: {}", file, why));
}

std::string Point(const Eigen::Vector3d& p) {
  return fmt::format("({:.6g}, {:.6g}, {:.6g})", p.x(), p.y(), p.z());
}

}  // namespace

void CheckClosedMesh(const TriangleMesh& mesh, const std::string& file) {
  // Directed edge (a, b) -> how many triangles use it in that direction.
  std::map<std::pair<int, int>, int> uses;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++uses[{t[k], t[(k + 1) % 3]}];
  for (const auto& [edge, count] : uses) {
    const auto [a, b] = edge;
    const auto back = uses.find({b, a});
    const int reverse = back == uses.end() ? 0 : back->second;
    if (count == 1 && reverse == 1) continue;
    const std::string where = fmt::format("the edge between vertices {} {} and {} {}", a + 1,
                                          Point(mesh.vertices[a]), b + 1, Point(mesh.vertices[b]));
    if (count + reverse == 1)
      Fail(file, fmt::format("the mesh is open ({} belongs to one triangle only): a volume needs "
                             "a closed surface; close the hole",
                             where));
    if (count + reverse > 2)
      Fail(file, fmt::format("the mesh is not manifold ({} is shared by {} triangles, a closed "
                             "surface shares each edge between two)",
                             where, count + reverse));
    Fail(file, fmt::format("the mesh's triangles wind inconsistently ({} runs the same way in "
                           "both its triangles): make the faces' vertex order agree",
                           where));
  }
}

double BoundingRadius(const TriangleMesh& mesh, const Eigen::Vector3d& point) {
  double r = 0.0;
  for (const Eigen::Vector3d& v : mesh.vertices) r = std::max(r, (v - point).norm());
  return r;
}

MeshMassProperties CheckSolidMesh(const TriangleMesh& mesh, const MassSource& source,
                                  const std::string& file) {
  CheckClosedMesh(mesh, file);
  Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
  for (const Eigen::Vector3d& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double box = (hi - lo).prod();
  const MeshMassProperties p = ComputeMassProperties(mesh, source);
  if (!(std::abs(p.volume) > 1e-9 * box))
    Fail(file, fmt::format("the mesh encloses no volume ({:.3g} m^3 in a {:.3g} m^3 bounding box): "
                           "a flat or degenerate surface cannot be a solid",
                           p.volume, box));
  if (p.volume < 0)
    Fail(file, fmt::format("the mesh's normals point inward (volume {:.6g} m^3): its triangles "
                           "wind clockwise seen from outside; reverse every face's vertex order "
                           "(e.g. Blender: Mesh > Normals > Flip)",
                           p.volume));
  const double radius = BoundingRadius(mesh, p.com);
  if (p.com.norm() > kMaxComOffsetInBoundingRadii * radius)
    Fail(file, fmt::format("the mesh lies far from its own origin: its centre of mass {} m is "
                           "{:.3g} m away, more than {} times its bounding radius {:.3g} m; move "
                           "it near the origin (or check its units)",
                           Point(p.com), p.com.norm(), kMaxComOffsetInBoundingRadii, radius));
  return p;
}

}  // namespace vfg::model
