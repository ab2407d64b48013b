#pragma once
// Tags placed for you (`tags: auto`): square tags on the best rectangle inscribed in each of
// the mesh's planar regions (camera/planar_regions.h, camera/inscribed_rectangle.h), giving the
// TagLayout a hand-written file gives; and faces of a hand-written layout named by their
// outward normal alone, resolved against the mesh.
//
// Per region, largest first: the rectangle inside it that holds the largest tag (then the most
// tags, then the largest area); the tag's edge s = (rectangle width - 2 margin) / 1.25 (a tag
// with its white quiet zone, 1/8 of s on each side, spans 1.25 s), capped at max_size_m, or the
// fixed size_m where it fits; up to per_face tags side by side along the rectangle's length,
// margin_m apart, centred; none where s < min_size_m. Each region with tags becomes a face
// `faceK` (K counting from 0): origin at the rectangle's centre, u_axis along its length (its
// largest coordinate positive), u_range and v_range the rectangle. Ids run from first_id in
// that order.

#include <optional>
#include <string>
#include <vector>

#include "camera/planar_regions.h"
#include "camera/tag_layout.h"
#include "core/field_list.h"

namespace vfg::cam {

/// The options of `tags: {auto: {...}}` (`tags: auto`: all defaults).
struct AutoTagOptions {
  std::string family = "tag36h11";
  /// Every tag this size (black square edge) [m]; faces too small for it get none.
  std::optional<double> size_m;
  /// Otherwise each face's tag as large as fits, at most this [m] (none: no cap).
  std::optional<double> max_size_m;
  /// No tag smaller than this [m] (a cylinder's thin facets get none).
  double min_size_m = 0.01;
  /// Gap between a tag's white quiet zone and its face's edge, and between tags [m].
  double margin_m = 0.002;
  int first_id = 0;
  /// Most tags on one face.
  int per_face = 1;
  /// Gap between a tag and its face, so that the renderer draws it on top [m].
  double surface_offset_m = 0.0005;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("family", s.family);
    v("size_m", s.size_m, FieldRule{0, 1, true, true, "m"});
    v("max_size_m", s.max_size_m, FieldRule{0, 1, true, true, "m"});
    v("min_size_m", s.min_size_m, FieldRule{0, 1, true, true, "m"});
    v("margin_m", s.margin_m, FieldRule{0, 0.1, false, true, "m"});
    v("first_id", s.first_id, Between(0, 586).Note("tag36h11 ids"));
    v("per_face", s.per_face, Between(1, 100));
    v("surface_offset_m", s.surface_offset_m, FieldRule{0, 0.01, false, true, "m"});
  }
  /// A known family; size_m or max_size_m, not both; min_size_m below either.
  void Check(FieldChecker& c) const;
  bool operator==(const AutoTagOptions&) const = default;
};

/// Places tags on `regions` (FindPlanarRegions' order). Throws vfg::Error (no file named: the
/// caller adds it) when no region holds a tag, saying how large the largest one could be, or
/// when the ids run past the family's.
TagLayout PlaceTags(const std::vector<PlanarRegion>& regions, const AutoTagOptions& options);

/// The same from a mesh.
TagLayout PlaceTags(const SurfaceMesh& mesh, const AutoTagOptions& options);

/// The planar region a face named by its outward normal alone means: the largest region whose
/// normal is within 1 deg of `normal`, or nullptr.
const PlanarRegion* RegionByNormal(const std::vector<PlanarRegion>& regions,
                                   const Eigen::Vector3d& normal);

/// Gives each face of `layout` that names only its normal (ObjectFace::from_mesh) its region's
/// plane and best inscribed rectangle (origin at its centre, u_axis and ranges as PlaceTags
/// gives them; from_mesh is then false), then derives the layout again. Throws vfg::Error naming
/// the face when no region has that normal.
void ResolveMeshFaces(TagLayout& layout, const std::vector<PlanarRegion>& regions);

}  // namespace vfg::cam
