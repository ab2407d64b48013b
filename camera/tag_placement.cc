#include "camera/tag_placement.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "camera/inscribed_rectangle.h"
#include "core/error.h"

namespace vfg::cam {

namespace {

constexpr int kLastTag36h11Id = 586;
// A tag and its white quiet zone (1/8 of the edge on each side), per unit of edge.
constexpr double kWithQuietZone = 10.0 / 8.0;

// What a rectangle of (length, width) holds: the tag edge and how many tags.
struct Fit {
  double size_m = 0.0;
  int count = 0;
};

Fit FitTags(const AutoTagOptions& o, double length, double width) {
  const double fits = (width - 2.0 * o.margin_m) / kWithQuietZone;
  double s = o.size_m ? (fits >= *o.size_m ? *o.size_m : 0.0)
                      : std::min(fits, o.max_size_m.value_or(std::numeric_limits<double>::max()));
  if (s < o.min_size_m) return {};
  const double pitch = kWithQuietZone * s + o.margin_m;
  const int along = static_cast<int>(std::floor((length - o.margin_m) / pitch + 1e-9));
  return {s, std::min(o.per_face, std::max(1, along))};
}

// The in-face u axis of a rectangle: along its length, its largest coordinate positive.
Eigen::Vector3d UAxis(const PlanarRegion& region, const InscribedRectangle& r) {
  Eigen::Vector3d u = r.axis.x() * region.e1 + r.axis.y() * region.e2;
  Eigen::Index k = 0;
  u.cwiseAbs().maxCoeff(&k);
  return u[k] < 0 ? Eigen::Vector3d(-u) : u;
}

ObjectFace FaceOn(const PlanarRegion& region, const InscribedRectangle& r,
                  const std::string& name) {
  ObjectFace f;
  f.name = name;
  f.origin = region.ToObject(r.centre);
  f.normal = region.normal;
  f.u_axis = UAxis(region, r);
  f.u_range = Eigen::Vector2d(-0.5 * r.length, 0.5 * r.length);
  f.v_range = Eigen::Vector2d(-0.5 * r.width, 0.5 * r.width);
  return f;
}

std::optional<InscribedRectangle> RectangleFor(const PlanarRegion& region,
                                               const AutoTagOptions& o) {
  return BestInscribedRectangle(region, [&](double length, double width) {
    const Fit fit = FitTags(o, length, width);
    return std::array<double, 3>{fit.size_m, static_cast<double>(fit.count), length * width};
  });
}

}  // namespace

void AutoTagOptions::Check(FieldChecker& c) const {
  c.Require(family == "tag36h11", "family", "only 'tag36h11' is supported");
  c.Require(!(size_m && max_size_m), "size_m", "give size_m or max_size_m, not both");
  if (size_m) c.Require(*size_m >= min_size_m, "min_size_m", "must be <= size_m");
  if (max_size_m) c.Require(*max_size_m >= min_size_m, "min_size_m", "must be <= max_size_m");
}

TagLayout PlaceTags(const std::vector<PlanarRegion>& regions, const AutoTagOptions& o) {
  TagLayout layout;
  layout.family = o.family;
  layout.surface_offset_m = o.surface_offset_m;
  double largest_fit = 0.0;
  int id = o.first_id;
  // A region smaller than one tag with its quiet zone and margins cannot hold one.
  const double min_area = std::pow(kWithQuietZone * o.min_size_m + 2.0 * o.margin_m, 2);
  for (const PlanarRegion& region : regions) {
    if (region.area < min_area) continue;
    const std::optional<InscribedRectangle> r = RectangleFor(region, o);
    if (!r) continue;
    largest_fit = std::max(largest_fit, (r->width - 2.0 * o.margin_m) / kWithQuietZone);
    const Fit fit = FitTags(o, r->length, r->width);
    if (fit.count == 0) continue;
    const ObjectFace face = FaceOn(region, *r, fmt::format("face{}", layout.faces.size()));
    const double pitch = kWithQuietZone * fit.size_m + o.margin_m;
    for (int i = 0; i < fit.count; ++i, ++id) {
      if (id > kLastTag36h11Id)
        throw vfg::Error(fmt::format("tags: auto: more tags than {}'s ids from {} to {}", o.family,
                                     o.first_id, kLastTag36h11Id));
      TagPlacement t;
      t.id = id;
      t.face = face.name;
      t.size_m = fit.size_m;
      t.position = Eigen::Vector2d((i - 0.5 * (fit.count - 1)) * pitch, 0.0);
      layout.tags.push_back(t);
    }
    layout.faces.push_back(face);
  }
  if (layout.tags.empty())
    throw vfg::Error(fmt::format(
        "tags: auto: no flat region of the mesh holds a tag of {} m or more with a {} m margin "
        "({} planar regions; the largest tag any could hold: {:.4f} m); a curved object needs "
        "a flat face, smaller tags (min_size_m) or a smaller margin_m",
        o.size_m.value_or(o.min_size_m), o.margin_m, regions.size(), largest_fit));
  layout.Derive();
  return layout;
}

TagLayout PlaceTags(const SurfaceMesh& mesh, const AutoTagOptions& options) {
  return PlaceTags(FindPlanarRegions(mesh), options);
}

const PlanarRegion* RegionByNormal(const std::vector<PlanarRegion>& regions,
                                   const Eigen::Vector3d& normal) {
  const double min_cos = std::cos(M_PI / 180.0);
  for (const PlanarRegion& r : regions)  // largest first
    if (r.normal.dot(normal.normalized()) >= min_cos) return &r;
  return nullptr;
}

void ResolveMeshFaces(TagLayout& layout, const std::vector<PlanarRegion>& regions) {
  // A layout given in full is left as read: deriving it again moves its frames by an ulp.
  if (std::none_of(layout.faces.begin(), layout.faces.end(),
                   [](const ObjectFace& f) { return f.from_mesh; }))
    return;
  for (ObjectFace& face : layout.faces) {
    if (!face.from_mesh) continue;
    const PlanarRegion* region = RegionByNormal(regions, face.normal);
    if (region == nullptr)
      throw vfg::Error(fmt::format(
          "face '{}': no flat region of the mesh has the outward normal [{}, {}, {}] (within "
          "1 deg)",
          face.name, face.normal.x(), face.normal.y(), face.normal.z()));
    const std::optional<InscribedRectangle> r = BestInscribedRectangle(*region);
    if (!r) throw vfg::Error(fmt::format("face '{}': its region has no area", face.name));
    face = FaceOn(*region, *r, face.name);  // now given in full
  }
  layout.Derive();
}

}  // namespace vfg::cam
