#pragma once
// The best rectangle inside a planar region (camera/planar_regions.h), for placing tags on it.
//
// Method: for each of a set of orientations (every boundary edge's direction modulo 90 deg, the
// 32 longest first, and every 5 deg), the region is rasterised in that orientation on a grid of
// `cells` cells along its longer extent; a cell is free when its centre lies in one of the
// region's triangles and no boundary edge touches it, so every free cell lies inside the region
// (non-convex outlines and holes included). The largest-empty-rectangle search over the free
// cells (a histogram per row, with a stack) scores every maximal rectangle; each orientation's
// best is then grown exactly against the boundary edges, side by side until no side moves, and
// the best grown rectangle wins. A rectangle face is found exactly; any other within about one
// cell of the best rectangle of the orientations searched.

#include <Eigen/Core>
#include <array>
#include <functional>
#include <optional>

#include "camera/planar_regions.h"

namespace vfg::cam {

/// A rectangle in a region's 2D frame.
struct InscribedRectangle {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();  ///< unit, along the longer side
  double length = 0.0;                              ///< along axis [m]
  double width = 0.0;                               ///< across it, <= length [m]
};

/// A rectangle's worth from its (length, width), compared lexicographically; it must not fall
/// when either grows. The default is the area.
using RectangleScore = std::function<std::array<double, 3>(double length, double width)>;

/// The best-scoring rectangle inside `region` (nullopt for a region without area).
std::optional<InscribedRectangle> BestInscribedRectangle(const PlanarRegion& region,
                                                         const RectangleScore& score = {},
                                                         int cells = 128);

}  // namespace vfg::cam
