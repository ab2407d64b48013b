#pragma once
// Where the AprilTags sit on the tracked object: planar faces in the object frame and tags placed
// on them (face, id, size, position on the face). Loaded from a YAML file in assets/.
//
// Frames. Object frame O: the object's body frame (for the prism: centroid origin, y = prism axis).
// Face frame: origin on the face plane, outward normal n, in-face axes u (given) and v = n x u.
// Tag frame T (AprilTag's convention): origin at the tag centre, x_T along the printed columns
// (left to right), y_T along the printed rows (top to bottom), z_T = -n (into the face).
// With in-plane rotation 0, x_T = u and y_T = -v.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/field_list.h"

namespace vfg::cam {

/// A vertex of a face's outline in face coordinates (u, v) [m].
struct FaceVertex {
  double u = 0.0, v = 0.0;

  template <class Self, class V>
  static void Fields(Self& s, V& f) {
    f("u", s.u, NoRule().Required());
    f("v", s.v, NoRule().Required());
  }
};

/// A planar face of the object, in the object frame.
struct ObjectFace {
  std::string name;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();   ///< a point on the face [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< outward unit normal
  Eigen::Vector3d u_axis = Eigen::Vector3d::UnitX();  ///< unit in-face axis, orthogonal to normal
  /// Extents of a rectangular face along u and v from origin [m] (or `polygon` instead).
  std::optional<Eigen::Vector2d> u_range, v_range;
  /// The outline of a face that is not a rectangle: convex, counter-clockwise in (u, v).
  std::vector<FaceVertex> polygon;
  /// The face's outline as a convex polygon in (u, v), counter-clockwise: `polygon`, or the
  /// rectangle of the ranges (derived by TagLayout::Derive).
  std::vector<Eigen::Vector2d> outline;
  /// Named by its outward normal alone (no origin, u_axis, ranges or polygon in the file): the
  /// mesh's flat region with that normal gives the rest (camera/tag_placement.h,
  /// ResolveMeshFaces), origin at the centre of its largest inscribed rectangle.
  bool from_mesh = false;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("name", s.name, NoRule().Required());
    v("origin", s.origin);
    v("normal", s.normal, NoRule().Required());
    v("u_axis", s.u_axis);
    v("u_range", s.u_range);
    v("v_range", s.v_range);
    v.List("polygon", s.polygon);
  }
  /// A unit normal.
  void Check(FieldChecker& c) const;
  /// Unit, orthogonal axes and an outline (ranges or a convex CCW polygon), or, for a face named
  /// by its normal alone, none of these (TagLayout::Check asks it, once from_mesh is known).
  void CheckGeometry(FieldChecker& c) const;

  /// True if (u, v) lies on the face (inside the outline, within `tolerance` m).
  bool Contains(const Eigen::Vector2d& uv, double tolerance = 1e-9) const;
  Eigen::Vector3d v_axis() const { return normal.cross(u_axis); }
  /// A face named by its normal whose region is not known yet.
  bool unresolved() const { return from_mesh && outline.empty(); }
};

/// One tag on a face.
struct TagPlacement {
  int id = 0;
  std::string face;
  /// Edge length of the black square (the four detected corners) [m].
  double size_m = 0.05;
  /// Tag centre in face coordinates (u, v) [m] (default: the face's origin).
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  /// In-plane rotation of x_T from u toward v [deg].
  double rotation_deg = 0.0;
  /// Tag pose in the object frame (derived from the fields above by TagLayout::Derive).
  Eigen::Isometry3d X_OT = Eigen::Isometry3d::Identity();

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("id", s.id, Between(0, 586).Required().Note("tag36h11 ids"));
    v("face", s.face, NoRule().Required());
    v("size", s.size_m, FieldRule{0, 1, true, true, "m"}.Required());
    v("position", s.position);
    v("rotation_deg", s.rotation_deg);
  }
};

/// The object's tags.
struct TagLayout {
  std::string family = "tag36h11";
  /// Gap between a tag and its face, so that the renderer draws it on top [m].
  double surface_offset_m = 0.0;
  std::vector<ObjectFace> faces;
  std::vector<TagPlacement> tags;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("family", s.family, NoRule().Required());
    v("surface_offset_m", s.surface_offset_m, FieldRule{0, 0.01, false, true, "m"});
    v.List("faces", s.faces, true);
    v.List("tags", s.tags, true);
  }
  /// Unique face names and tag ids, known faces, every tag (with its white border) on its face.
  void Check(FieldChecker& c) const;
  /// Makes the derived parts (unit axes, outlines, tag poses) from the fields; call after
  /// changing a layout in code.
  void Derive();
  /// Checks a layout built or changed in code as the loader checks a file (vfg::Error).
  void Validate() const;

  /// Tag with this id, or nullptr.
  const TagPlacement* FindTag(int id) const;
  /// Face by name, or nullptr.
  const ObjectFace* FindFace(const std::string& name) const;
};

/// The four black-border corners of a tag of edge `size_m`, in the tag frame T, in the order in
/// which the AprilTag detector reports them (p[0..3]): (-s/2, +s/2), (+s/2, +s/2), (+s/2, -s/2),
/// (-s/2, -s/2) with s = size_m, z = 0.
std::array<Eigen::Vector3d, 4> TagCornersInTag(double size_m);

/// The same corners in the object frame.
std::array<Eigen::Vector3d, 4> TagCornersInObject(const TagPlacement& tag);

/// Loads and validates a tag layout (unique ids, known faces, tags inside their faces; tags on
/// faces named by their normal alone are checked once ResolveMeshFaces has placed those).
TagLayout LoadTagLayout(const std::filesystem::path& file);

}  // namespace vfg::cam
