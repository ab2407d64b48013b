#pragma once
// Does a tag layout sit on the object's mesh? Each tag (with its white quiet zone) must lie flat
// on one of the mesh's planar regions, within kTagOnSurfaceToleranceM of its plane (after the
// layout's surface_offset_m) and of its outline, its normal within kTagNormalToleranceDeg of
// the region's. A layout 10 cm off the mesh would float in the air and still be "seen".

#include <string>
#include <vector>

#include "camera/planar_regions.h"
#include "camera/tag_layout.h"

namespace vfg::cam {

/// How far a tag's face plane may be from the mesh's, and its quiet zone over its face's edge [m].
inline constexpr double kTagOnSurfaceToleranceM = 1e-4;
/// How far a tag's normal may turn from its face's [deg].
inline constexpr double kTagNormalToleranceDeg = 0.5;

/// Why the tags of `layout` are not on the mesh, one "tag N: reason (by how much)" each, in the
/// layout's order (empty: every tag is on it). `regions` are FindPlanarRegions(mesh).
std::vector<std::string> TagSurfaceProblems(const TagLayout& layout, const SurfaceMesh& mesh,
                                            const std::vector<PlanarRegion>& regions);

/// Throws vfg::Error "FILE: tag N: reason" for the first problem (and how many more there are).
void CheckTagsOnSurface(const TagLayout& layout, const SurfaceMesh& mesh,
                        const std::vector<PlanarRegion>& regions, const std::string& file);

}  // namespace vfg::cam
