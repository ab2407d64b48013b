#include "camera/planar_regions.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace vfg::cam {

namespace {

constexpr double kWeldM = 1e-9;

double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double TriangleDistance2d(const Eigen::Vector2d& p, const Triangle2d& t) {
  const double d0 = Cross2(t[1] - t[0], p - t[0]), d1 = Cross2(t[2] - t[1], p - t[1]),
               d2 = Cross2(t[0] - t[2], p - t[2]);
  const bool has_neg = d0 < 0 || d1 < 0 || d2<0, has_pos = d0> 0 || d1 > 0 || d2 > 0;
  if (!(has_neg && has_pos)) return 0.0;
  return std::min({SegmentDistance(p, t[0], t[1]), SegmentDistance(p, t[1], t[2]),
                   SegmentDistance(p, t[2], t[0])});
}

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d ClosestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Vertex ids after merging vertices closer than kWeldM (on a grid of that pitch).
std::vector<int> WeldVertices(const std::vector<Eigen::Vector3d>& vertices) {
  std::map<std::array<long long, 3>, int> ids;
  std::vector<int> weld(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    std::array<long long, 3> key{};
    for (int k = 0; k < 3; ++k) key[k] = std::llround(vertices[i][k] / kWeldM);
    weld[i] = ids.emplace(key, static_cast<int>(i)).first->second;
  }
  return weld;
}

using Edge = std::pair<int, int>;
Edge MakeEdge(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

// The mesh's triangles with their welded vertex ids, unit normals and areas.
struct Triangles {
  std::vector<std::array<int, 3>> welded;
  std::vector<Eigen::Vector3d> normal;
  std::vector<double> area;
  std::map<Edge, std::vector<int>> by_edge;
};

Triangles Analyse(const SurfaceMesh& mesh) {
  Triangles t;
  const std::vector<int> weld = WeldVertices(mesh.vertices);
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& tri = mesh.triangles[i];
    const Eigen::Vector3d& a = mesh.vertices[tri[0]];
    const Eigen::Vector3d n = (mesh.vertices[tri[1]] - a).cross(mesh.vertices[tri[2]] - a);
    t.welded.push_back({weld[tri[0]], weld[tri[1]], weld[tri[2]]});
    t.area.push_back(0.5 * n.norm());
    t.normal.push_back(n.norm() > 0.0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero());
    for (int k = 0; k < 3; ++k)
      t.by_edge[MakeEdge(t.welded[i][k], t.welded[i][(k + 1) % 3])].push_back(static_cast<int>(i));
  }
  return t;
}

// The triangles reached from `seed` across shared edges that lie in the seed's plane.
std::vector<int> Grow(const SurfaceMesh& mesh, const Triangles& t, int seed,
                      const PlaneTolerance& tol, std::vector<bool>& taken) {
  const Eigen::Vector3d n = t.normal[seed];
  const double offset = n.dot(mesh.vertices[mesh.triangles[seed][0]]);
  const double min_cos = std::cos(tol.angle_deg * M_PI / 180.0);
  const auto fits = [&](int j) {
    if (taken[j] || t.area[j] <= 0.0 || t.normal[j].dot(n) < min_cos) return false;
    for (int v : mesh.triangles[j])
      if (std::abs(n.dot(mesh.vertices[v]) - offset) > tol.distance_m) return false;
    return true;
  };
  std::vector<int> region = {seed};
  taken[seed] = true;
  for (std::size_t next = 0; next < region.size(); ++next) {
    const auto& w = t.welded[region[next]];
    for (int k = 0; k < 3; ++k)
      for (int j : t.by_edge.at(MakeEdge(w[k], w[(k + 1) % 3])))
        if (fits(j)) taken[j] = true, region.push_back(j);
  }
  return region;
}

// The region's plane, 2D frame, shape and boundary from its triangles.
PlanarRegion Describe(const SurfaceMesh& mesh, const Triangles& t, std::vector<int> members) {
  PlanarRegion r;
  std::sort(members.begin(), members.end());
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  double offset = 0.0;
  for (int i : members) {
    n += t.area[i] * t.normal[i];
    r.area += t.area[i];
  }
  r.normal = n.normalized();
  for (int i : members) {
    const auto& tri = mesh.triangles[i];
    const Eigen::Vector3d centroid =
        (mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]) / 3.0;
    offset += t.area[i] * r.normal.dot(centroid);
  }
  r.offset = offset / r.area;
  // e1: the body axis least aligned with the normal, projected into the plane.
  Eigen::Index axis = 0;
  r.normal.cwiseAbs().minCoeff(&axis);
  const Eigen::Vector3d x = Eigen::Vector3d::Unit(axis);
  r.e1 = (x - x.dot(r.normal) * r.normal).normalized();
  r.e2 = r.normal.cross(r.e1);
  std::map<Edge, int> uses;
  for (int i : members) {
    const auto& tri = mesh.triangles[i];
    r.shape.push_back({r.ToPlane(mesh.vertices[tri[0]]), r.ToPlane(mesh.vertices[tri[1]]),
                       r.ToPlane(mesh.vertices[tri[2]])});
    for (int k = 0; k < 3; ++k) ++uses[MakeEdge(t.welded[i][k], t.welded[i][(k + 1) % 3])];
  }
  for (const auto& [edge, count] : uses)
    if (count == 1)
      r.boundary.push_back(
          {r.ToPlane(mesh.vertices[edge.first]), r.ToPlane(mesh.vertices[edge.second])});
  r.triangles = std::move(members);
  return r;
}

}  // namespace

Eigen::Vector2d PlanarRegion::ToPlane(const Eigen::Vector3d& p_O) const {
  return {e1.dot(p_O), e2.dot(p_O)};
}

Eigen::Vector3d PlanarRegion::ToObject(const Eigen::Vector2d& ab) const {
  return offset * normal + ab.x() * e1 + ab.y() * e2;
}

double PlanarRegion::DistanceOutside(const Eigen::Vector2d& ab) const {
  double d = std::numeric_limits<double>::infinity();
  for (const Triangle2d& t : shape) d = std::min(d, TriangleDistance2d(ab, t));
  return d;
}

double PlanarRegion::BoundaryDepthInSquare(const Eigen::Vector2d& centre,
                                           const Eigen::Vector2d& axis, double half) const {
  const Eigen::Vector2d perp(-axis.y(), axis.x());
  double depth = 0.0;
  for (const Segment2d& s : boundary) {
    const Eigen::Vector2d a((s[0] - centre).dot(axis), (s[0] - centre).dot(perp));
    const Eigen::Vector2d d =
        Eigen::Vector2d((s[1] - centre).dot(axis), (s[1] - centre).dot(perp)) - a;
    // Clip a + t d, t in [0, 1], to the square (Liang-Barsky).
    double t0 = 0.0, t1 = 1.0;
    bool inside = true;
    for (int k = 0; k < 2 && inside; ++k) {
      for (const double sign : {-1.0, 1.0}) {
        const double p = sign * d[k], q = half - sign * a[k];  // p t <= q
        if (p == 0.0) {
          inside = inside && q >= 0.0;
        } else if (p > 0.0) {
          t1 = std::min(t1, q / p);
        } else {
          t0 = std::max(t0, q / p);
        }
      }
    }
    if (!inside || t0 > t1) continue;
    // The depth min(half - |x|, half - |y|) is concave along the segment: its largest value is
    // at an end or where x = 0, y = 0 or |x| = |y|.
    std::vector<double> ts = {t0, t1};
    for (const auto& [num, den] :
         {std::pair{-a.x(), d.x()}, std::pair{-a.y(), d.y()},
          std::pair{a.y() - a.x(), d.x() - d.y()}, std::pair{-a.x() - a.y(), d.x() + d.y()}})
      if (den != 0.0 && num / den > t0 && num / den < t1) ts.push_back(num / den);
    for (double t : ts) {
      const Eigen::Vector2d p = a + t * d;
      depth = std::max(depth, std::min(half - std::abs(p.x()), half - std::abs(p.y())));
    }
  }
  return depth;
}

std::vector<PlanarRegion> FindPlanarRegions(const SurfaceMesh& mesh,
                                            const PlaneTolerance& tolerance) {
  const Triangles t = Analyse(mesh);
  std::vector<bool> taken(mesh.triangles.size(), false);
  std::vector<PlanarRegion> regions;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
    if (!taken[i] && t.area[i] > 0.0)
      regions.push_back(Describe(mesh, t, Grow(mesh, t, static_cast<int>(i), tolerance, taken)));
  std::stable_sort(regions.begin(), regions.end(),
                   [](const PlanarRegion& a, const PlanarRegion& b) { return a.area > b.area; });
  return regions;
}

double DistanceToSurface(const SurfaceMesh& mesh, const Eigen::Vector3d& p_O) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& tri : mesh.triangles)
    d = std::min(d, (ClosestOnTriangle(p_O, mesh.vertices[tri[0]], mesh.vertices[tri[1]],
                                       mesh.vertices[tri[2]]) -
                     p_O)
                        .norm());
  return d;
}

}  // namespace vfg::cam
