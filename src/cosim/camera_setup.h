#pragma once
// The camera side of a scenario: which camera file, which tag layout, how the scene looks, the
// scripted occluders and an optional camera look-at path (for panning out of view).
//
// YAML (under the scenario's `camera:` or `cameras:`, `scene:` and `occluders:` keys):
//   camera: {model: FILE, tags: FILE | auto | {auto: {options}} | none,
//            look_at_path: [{t, look_at: [x,y,z]}, ...],
//            timing: {...}, realism: {...}, mount: {link, pose: {...}}}
//            (timing, realism and mount replace the camera file's values)
//   cameras: [{name, role: estimate | record, frusta, <the keys of camera:>}, ...]
//            or a rig file (cameras: FILE) holding that list under its own `cameras:` key
//            (a rig; `camera:` is the rig of one camera named "camera")
//   scene: {background: [r,g,b], light_direction: [x,y,z], light_intensity, table_top_z_m,
//           table_color, backdrop: {center, normal, up, size: [w, h], tiles: [nu, nv],
//                                   color_min, color_max, colors, seed}}
//   occluders: [{name, size: [x,y,z] (full extents, m), color: [r,g,b],
//                path: [{t, position: [x,y,z]}, ...]}]

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "camera/camera_model.h"
#include "camera/tag_layout.h"
#include "camera/tag_placement.h"
#include "core/config_node.h"
#include "core/enum_names.h"
#include "core/field_list.h"
#include "cosim/keyframes.h"
#include "cosim/scene_builder.h"
#include "model/kinematics.h"

namespace vfg::cosim {

/// A box whose centre follows a keyframe path (axes aligned with the world).
struct OccluderSpec {
  std::string name;                                         ///< "occluder<i>" when not given
  Eigen::Vector3d size_m = Eigen::Vector3d::Constant(0.1);  ///< full extents [m]
  Eigen::Vector3f rgb = Eigen::Vector3f(0.2f, 0.25f, 0.3f);
  KeyframePath<kPositionKey> path;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("name", s.name);
    v("size", s.size_m, Above(0, "m").Required());
    v("color", s.rgb, Between(0, 1));
    v.List("path", s.path.keys, true);
  }
  /// A path of at least one keyframe, its times increasing.
  void Check(FieldChecker& c) const;
};

/// What a camera of a rig is for.
enum class CameraRole {
  kEstimate,  ///< its images give pose measurements (fused with the rig's other estimating ones)
  kRecord     ///< rendered for the video and datasets only: it never gives a measurement
};
inline constexpr EnumTable<CameraRole, 2> kCameraRoleNames = {
    {{CameraRole::kEstimate, "estimate"}, {CameraRole::kRecord, "record"}}};
constexpr const auto& NamesOf(CameraRole) { return kCameraRoleNames; }

struct CameraSetup {
  /// Names the camera in trace.csv's columns, summary.json and the video ("camera" for the
  /// `camera:` section; required in a `cameras:` list).
  std::string name = "camera";
  CameraRole role = CameraRole::kEstimate;
  /// The video draws the rig's estimating cameras' view frusta into this camera's images (an
  /// overview camera).
  bool frusta = false;
  std::filesystem::path model_file;
  /// The tag layout file (`tags: FILE`), or empty with `tags: auto` (then auto_tags) or
  /// `tags: none`.
  std::filesystem::path tags_file;
  /// `tags: auto` or `tags: {auto: {...}}`: tags placed on the object's mesh
  /// (camera/tag_placement.h).
  std::optional<cam::AutoTagOptions> auto_tags;
  /// `tags: none`: the object carries no fiducials (rendered bare; the layout stays empty, so
  /// only an estimator that needs no tags may use this camera: EstimatorEntry::needs_tags).
  bool no_tags = false;
  /// Where `tags` was given, for errors found once the object is known (cosim/object_tags.h).
  vfg::ConfigPlace tags_place;
  cam::CameraConfig camera;
  /// The layout: read from tags_file, or placed (and checked against the object's mesh) by
  /// ResolveCameraTags when the scenario is loaded.
  cam::TagLayout tags;
  /// When not empty, the camera keeps its position and turns to look at this moving point.
  KeyframePath<kLookAtKey> look_at_path;
  /// Where the mount link was given (the entry's mount.link, or its model whose file gives it),
  /// for the error when the hand-arm has no such link.
  vfg::ConfigPlace mount_link_place;

  /// The field list; `timing`, `realism` and `mount` are read over the camera file's (sweeps
  /// vary the timing and realism, datasets jitter the mount); `tags` is read by Complete.
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("name", s.name);
    v("role", s.role);
    v("frusta", s.frusta);
    v("model", s.model_file, NoRule().Required());
    v.Section("timing", s.camera.timing);
    v.Section("realism", s.camera.realism);
    v.Section("mount", s.camera.mount);
    v.List("look_at_path", s.look_at_path.keys);
  }
  /// Reads `tags` (a layout file, auto, {auto: {...}} or none: not a field of one type).
  void Complete(const vfg::ConfigNode& given);
  /// The camera's rules (blur needs an exposure); a look-at path needs a camera fixed in the
  /// world; a name that can name trace columns.
  void Check(FieldChecker& c) const;
};

/// Reads one camera (`camera:`, or an entry of `cameras:`; required keys model, tags).
CameraSetup ParseCameraSetup(const vfg::ConfigNode& node);
/// Reads the scenario's cameras: `camera:` (one) or `cameras:` (a list, or a rig file holding
/// one). Names must be unique, every camera must see the same tag layout, and a rig needs at
/// least one estimating camera. An override of `cameras` (a sweep's rig axis, --set) replaces
/// the file's `camera:`. Empty when the scenario has neither key.
std::vector<CameraSetup> ParseCameras(const vfg::ConfigNode& root);
/// Reads `occluders:` (at most 50; an occluder without a name is "occluder<i>").
std::vector<OccluderSpec> ReadOccluders(const vfg::ConfigNode& root);

/// Occluder poses at time t.
std::vector<OccluderPose> OccludersAt(const std::vector<OccluderSpec>& specs, double t_s);

/// The camera pose X_WC at time t: the mount (world, or a hand-arm body via `kin`), turned to
/// the look-at path if there is one. `mount_body` is the body index for a link mount (-1: world).
Eigen::Isometry3d CameraPoseAt(const CameraSetup& setup, int mount_body,
                               const model::KinematicsData& kin, double t_s);

}  // namespace vfg::cosim
