#include "sim/convex_decomposition.h"

#include <HACD/hacdHACD.h>
#include <LinearMath/btConvexHullComputer.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "model/mass_properties.h"

namespace vfg::sim {
namespace {

double BoundingDiagonal(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d lo = points.front(), hi = points.front();
  for (const Eigen::Vector3d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

// HACD's clusters of `mesh`, each as the points of its convex hull. HACD is given the mesh
// centred and scaled to a 1000-wide box (the units its concavity is measured in); its hulls come
// back in those units and are mapped back here.
std::vector<ConvexPiece> RunHacd(const model::TriangleMesh& mesh, const DecompositionParams& p) {
  Eigen::Vector3d lo = mesh.vertices.front(), hi = mesh.vertices.front();
  for (const Eigen::Vector3d& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double scale = 1000.0 / (hi - lo).maxCoeff();
  std::vector<HACD::Vec3<HACD::Real>> points;
  std::vector<HACD::Vec3<long>> triangles;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    const Eigen::Vector3d s = scale * (v - centre);
    points.emplace_back(s.x(), s.y(), s.z());
  }
  for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  HACD::HACD hacd;
  hacd.SetPoints(points.data());
  hacd.SetNPoints(points.size());
  hacd.SetTriangles(triangles.data());
  hacd.SetNTriangles(triangles.size());
  hacd.SetCompacityWeight(0.1);
  hacd.SetVolumeWeight(0.0);
  hacd.SetNClusters(static_cast<std::size_t>(p.min_pieces));
  hacd.SetNVerticesPerCH(static_cast<std::size_t>(p.max_vertices_per_hull));
  // Concavity is measured at extra points on the faces too: a CAD mesh has few vertices.
  hacd.SetAddExtraDistPoints(true);
  hacd.SetAddNeighboursDistPoints(true);
  hacd.SetAddFacesPoints(true);
  hacd.SetConcavity(p.concavity * 1000.0);
  if (!hacd.Compute() || hacd.GetNClusters() == 0)
    throw vfg::Error("HACD's convex decomposition failed");
  std::vector<ConvexPiece> pieces(hacd.GetNClusters());
  for (std::size_t c = 0; c < pieces.size(); ++c) {
    std::vector<HACD::Vec3<HACD::Real>> hull_points(hacd.GetNPointsCH(c));
    std::vector<HACD::Vec3<long>> hull_triangles(hacd.GetNTrianglesCH(c));
    hacd.GetCH(c, hull_points.data(), hull_triangles.data());
    for (const auto& q : hull_points)
      pieces[c].points.push_back(centre + Eigen::Vector3d(q.X(), q.Y(), q.Z()) / scale);
  }
  return pieces;
}

}  // namespace

bool IsConvexMesh(const model::TriangleMesh& mesh, double tolerance) {
  if (mesh.vertices.empty()) return false;
  const double tol = tolerance * BoundingDiagonal(mesh.vertices);
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const Eigen::Vector3d n = mesh.TriangleNormal(t);
    const double offset = n.dot(mesh.vertices[mesh.triangles[t][0]]);
    for (const Eigen::Vector3d& v : mesh.vertices)
      if (n.dot(v) - offset > tol) return false;
  }
  return true;
}

double ConvexHullVolume(const std::vector<Eigen::Vector3d>& points) {
  std::vector<double> coords;
  for (const Eigen::Vector3d& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  btConvexHullComputer hull;
  hull.compute(coords.data(), 3 * sizeof(double), static_cast<int>(points.size()), 0, 0);
  // Fan-triangulate each face (its edges in order) into the hull's mesh.
  // Bullet's hull vertices are rounded to its integer grid: each is replaced by the input point
  // nearest to it (the hull's vertices are input points).
  model::TriangleMesh mesh;
  for (int v = 0; v < hull.vertices.size(); ++v) {
    const Eigen::Vector3d h(hull.vertices[v].x(), hull.vertices[v].y(), hull.vertices[v].z());
    mesh.vertices.push_back(*std::min_element(
        points.begin(), points.end(), [&h](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
          return (a - h).squaredNorm() < (b - h).squaredNorm();
        }));
  }
  for (int f = 0; f < hull.faces.size(); ++f) {
    const btConvexHullComputer::Edge* first = &hull.edges[hull.faces[f]];
    const btConvexHullComputer::Edge* e = first->getNextEdgeOfFace();
    const int a = first->getSourceVertex();
    for (; e->getTargetVertex() != a; e = e->getNextEdgeOfFace())
      mesh.triangles.push_back({a, e->getSourceVertex(), e->getTargetVertex()});
  }
  if (mesh.triangles.empty()) return 0.0;
  return std::abs(model::ComputeMassProperties(mesh, model::MassSource::Density(1.0)).volume);
}

ObjectCollision ComputeObjectCollision(const model::TriangleMesh& mesh,
                                       const DecompositionParams& params) {
  ObjectCollision out;
  out.mesh_volume = model::ComputeMassProperties(mesh, model::MassSource::Density(1.0)).volume;
  out.convex = IsConvexMesh(mesh);
  if (out.convex) {
    out.pieces.push_back({mesh.vertices});
    out.hull_volume = out.mesh_volume;  // the mesh is its own hull
    return out;
  }
  out.pieces = RunHacd(mesh, params);
  for (const ConvexPiece& piece : out.pieces) out.hull_volume += ConvexHullVolume(piece.points);
  return out;
}

std::string DescribeCollision(const ObjectCollision& c) {
  return fmt::format("{}: {} piece{}, hull / mesh volume {:.3f}",
                     c.convex ? "convex" : "non-convex", c.pieces.size(),
                     c.pieces.size() == 1 ? "" : "s", c.VolumeRatio());
}

}  // namespace vfg::sim
