#include "camera/tag_surface_check.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace vfg::cam {

namespace {

constexpr double kWithQuietZone = 10.0 / 8.0;

std::string Normal(const Eigen::Vector3d& n) {
  return fmt::format("[{:.3f}, {:.3f}, {:.3f}]", n.x(), n.y(), n.z());
}

// How far the tag's quiet-zone square is from lying inside `region` (0: inside) [m], and whether
// its centre is outside the region at all.
struct Overhang {
  double by_m = std::numeric_limits<double>::infinity();
  bool centre_outside = true;
};

Overhang OverhangOn(const PlanarRegion& region, const TagPlacement& tag, const Eigen::Vector3d& c) {
  const Eigen::Vector2d centre = region.ToPlane(c);
  const Eigen::Vector3d x_T = tag.X_OT.linear().col(0);
  const Eigen::Vector2d axis = Eigen::Vector2d(x_T.dot(region.e1), x_T.dot(region.e2)).normalized();
  const double outside = region.DistanceOutside(centre);
  const double depth =
      region.BoundaryDepthInSquare(centre, axis, 0.5 * kWithQuietZone * tag.size_m);
  return {std::max(outside, depth), outside > kTagOnSurfaceToleranceM};
}

// The problem with one tag, or "".
std::string TagProblem(const TagLayout& layout, const TagPlacement& tag, const SurfaceMesh& mesh,
                       const std::vector<PlanarRegion>& regions) {
  const Eigen::Vector3d n = -tag.X_OT.linear().col(2);
  const Eigen::Vector3d c = tag.X_OT.translation() - layout.surface_offset_m * n;
  const double min_cos = std::cos(kTagNormalToleranceDeg * M_PI / 180.0);
  const PlanarRegion* best = nullptr;
  Overhang best_overhang;
  double tilt_deg = 180.0;  // to the nearest region whose plane holds the centre
  for (const PlanarRegion& r : regions) {
    if (std::abs(r.normal.dot(c) - r.offset) > kTagOnSurfaceToleranceM) continue;
    const double cosine = std::clamp(r.normal.dot(n), -1.0, 1.0);
    if (cosine < min_cos) {
      if (r.DistanceOutside(r.ToPlane(c)) <= kTagOnSurfaceToleranceM)
        tilt_deg = std::min(tilt_deg, std::acos(cosine) * 180.0 / M_PI);
      continue;
    }
    const Overhang o = OverhangOn(r, tag, c);
    if (o.by_m < best_overhang.by_m) best = &r, best_overhang = o;
  }
  if (best == nullptr) {
    if (tilt_deg < 180.0)
      return fmt::format(
          "not flat on the mesh: its normal {} is {:.2f} deg from the face it "
          "sits on (at most {} deg)",
          Normal(n), tilt_deg, kTagNormalToleranceDeg);
    return fmt::format(
        "off the mesh surface: its face plane is {:.2f} mm from the mesh (at "
        "most {} mm), normal {}",
        1e3 * DistanceToSurface(mesh, c), 1e3 * kTagOnSurfaceToleranceM, Normal(n));
  }
  if (best_overhang.by_m <= kTagOnSurfaceToleranceM) return "";
  if (best_overhang.centre_outside)
    return fmt::format(
        "off its face: its centre is {:.2f} mm outside the mesh's flat region "
        "with normal {}",
        1e3 * best->DistanceOutside(best->ToPlane(c)), Normal(best->normal));
  return fmt::format(
      "over the edge of its face: its white border reaches {:.2f} mm past the "
      "mesh's flat region with normal {} (at most {} mm)",
      1e3 * best_overhang.by_m, Normal(best->normal), 1e3 * kTagOnSurfaceToleranceM);
}

}  // namespace

std::vector<std::string> TagSurfaceProblems(const TagLayout& layout, const SurfaceMesh& mesh,
                                            const std::vector<PlanarRegion>& regions) {
  std::vector<std::string> problems;
  for (const TagPlacement& tag : layout.tags)
    if (const std::string p = TagProblem(layout, tag, mesh, regions); !p.empty())
      problems.push_back(fmt::format("tag {}: {}", tag.id, p));
  return problems;
}

void CheckTagsOnSurface(const TagLayout& layout, const SurfaceMesh& mesh,
                        const std::vector<PlanarRegion>& regions, const std::string& file) {
  const std::vector<std::string> problems = TagSurfaceProblems(layout, mesh, regions);
  if (problems.empty()) return;
  const std::string more =
      problems.size() > 1 ? fmt::format(" (and {} more tags off the mesh)", problems.size() - 1)
                          : "";
  throw vfg::Error(fmt::format("{}: {}{}", file, problems.front(), more));
}

}  // namespace vfg::cam
