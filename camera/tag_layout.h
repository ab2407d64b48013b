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
#include <string>
#include <vector>

namespace vfg::cam {

/// A planar face of the object, in the object frame.
struct ObjectFace {
  std::string name;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();   ///< a point on the face [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< outward unit normal
  Eigen::Vector3d u_axis = Eigen::Vector3d::UnitX();  ///< unit in-face axis, orthogonal to normal
  Eigen::Vector2d u_range = {-1, 1};  ///< extent of the face along u from origin [m]
  Eigen::Vector2d v_range = {-1, 1};  ///< extent of the face along v from origin [m]
  /// The face's outline as a convex polygon in (u, v), counter-clockwise; built from the ranges
  /// when the file gives `u_range`/`v_range`, or given directly as `polygon` (e.g. a triangle).
  std::vector<Eigen::Vector2d> outline;

  /// True if (u, v) lies on the face (inside the outline, within `tolerance` m).
  bool Contains(const Eigen::Vector2d& uv, double tolerance = 1e-9) const;

  Eigen::Vector3d v_axis() const { return normal.cross(u_axis); }
};

/// One tag on a face.
struct TagPlacement {
  int id = 0;
  std::string face;
  /// Edge length of the black square (the four detected corners) [m].
  double size_m = 0.05;
  /// Tag centre in face coordinates (u, v) [m].
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  /// In-plane rotation of x_T from u toward v [rad].
  double rotation_rad = 0.0;
  /// Tag pose in the object frame (derived from the fields above).
  Eigen::Isometry3d X_OT = Eigen::Isometry3d::Identity();
};

/// The object's tags.
struct TagLayout {
  std::string family = "tag36h11";
  /// Gap between a tag and its face, so that the renderer draws it on top [m].
  double surface_offset_m = 0.0;
  std::vector<ObjectFace> faces;
  std::vector<TagPlacement> tags;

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

/// Loads and validates a tag layout (unique ids, known faces, tags inside their faces).
TagLayout LoadTagLayout(const std::filesystem::path& file);

}  // namespace vfg::cam
