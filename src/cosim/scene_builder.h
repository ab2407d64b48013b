#pragma once
// Builds the camera's plain scene description from the simulation state: the hand-arm's URDF
// visuals at their link poses, the prism (with its mesh file's materials and textures, if any)
// and its AprilTags, scripted occluders, an optional
// table. Instance ids say what each pixel of the mask shows.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camera/render/scene.h"
#include "camera/tag_layout.h"
#include "core/field_list.h"
#include "cosim/mesh_look.h"
#include "model/hand_arm_model.h"
#include "model/kinematics.h"
#include "model/object_model.h"

namespace vfg::cosim {

/// Instance ids in the rendered mask.
namespace instance {
inline constexpr std::uint16_t kBackground = 0;
inline constexpr std::uint16_t kObject = 1;
inline constexpr std::uint16_t kFingerBase = 2;  ///< thumb = 2, finger 2 = 3, finger 3 = 4
inline constexpr std::uint16_t kArm = 5;         ///< arm links and palm
inline constexpr std::uint16_t kTable = 6;
inline constexpr std::uint16_t kOccluderBase = 10;  ///< occluder k = 10 + k
}  // namespace instance

/// A box-shaped occluder at one instant.
struct OccluderPose {
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Constant(0.05);
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  Eigen::Vector3f rgb = Eigen::Vector3f(0.2f, 0.25f, 0.3f);
};

/// A flat wall of coloured tiles behind the scene: a background texture that is real geometry
/// (it has depth; its mask id is the background's, 0). Tile colours come from a palette of
/// `colors` colours drawn uniformly in [color_min, color_max], and each tile's colour from the
/// palette, both with a std::mt19937_64 seeded with `seed`.
struct Backdrop {
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();  ///< centre of the wall (world) [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   ///< unit normal toward the scene (world)
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  ///< the tile columns run along up's projection
  Eigen::Vector2d size_m = Eigen::Vector2d(4.0, 3.0);  ///< extents along rows and columns [m]
  Eigen::Vector2i tiles = Eigen::Vector2i(16, 12);     ///< tiles along the rows and the columns
  Eigen::Vector3f color_min = Eigen::Vector3f::Constant(0.1f);
  Eigen::Vector3f color_max = Eigen::Vector3f::Constant(0.9f);
  int colors = 8;  ///< palette size (one mesh, so one draw call, per palette colour)
  std::uint64_t seed = 1;

  /// The field list (core/field_list.h).
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("center", s.center_m, NoRule().Required());
    v("normal", s.normal, NoRule().Required());  // made unit after reading (Complete)
    v("up", s.up);
    v("size", s.size_m, Above(0, "m").Required());
    v("tiles", s.tiles, Between(1, 256));
    v("color_min", s.color_min, Between(0, 1));
    v("color_max", s.color_max, Between(0, 1));
    v("colors", s.colors, Between(1, 64));
    v("seed", s.seed);
  }
  void Complete(const vfg::ConfigNode& given);
  void Check(FieldChecker& c) const;
};

/// Looks of the scene that the physics does not define.
struct SceneLook {
  Eigen::Vector3f background_rgb = Eigen::Vector3f(0.55f, 0.6f, 0.65f);
  Eigen::Vector3d light_direction = Eigen::Vector3d(-0.4, 0.3, -1.0);  ///< the key light's travel
  float light_intensity = 1.0f;
  /// A fill light (world frame, the direction it travels; off at intensity 0). The default is a
  /// lab's lamp beside the default camera, travelling along its view: with the key light alone
  /// (from above) the prism's bottom face is lit by the ambient term only and its tag is missed
  /// on a third of the frames where it is fully visible (camera/README.md, "Light: a key and a
  /// fill light, shadows").
  Eigen::Vector3d fill_light_direction = Eigen::Vector3d(-0.36, 0.88, 0.55);
  float fill_light_intensity = 0.4f;
  float ambient = 1.0f;  ///< scales every material's ambient term
  bool shadows = false;  ///< the key light casts shadows
  bool table = false;
  double table_top_z_m = 0.3;  ///< height of the table top
  Eigen::Vector3f table_rgb = Eigen::Vector3f(0.45f, 0.42f, 0.38f);
  std::optional<Backdrop> backdrop;

  /// The field list; `table` is true when `table_top_z_m` is given (Complete).
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("background", s.background_rgb, Between(0, 1));
    v("light_direction", s.light_direction);
    v("light_intensity", s.light_intensity, Between(0, 4));
    v("fill_light_direction", s.fill_light_direction);
    v("fill_light_intensity", s.fill_light_intensity, Between(0, 4));
    v("ambient", s.ambient, Between(0, 4));
    v("shadows", s.shadows);
    v("table_top_z_m", s.table_top_z_m);
    v("table_color", s.table_rgb, Between(0, 1));
    v.Section("backdrop", s.backdrop);
  }
  void Complete(const vfg::ConfigNode& given);
  void Check(FieldChecker& c) const;
};

class SceneBuilder {
 public:
  const model::HandArmModel& hand() const { return hand_; }
  SceneBuilder(const model::HandArmModel& hand, const model::RigidObjectModel& object,
               const cam::TagLayout& tags, const SceneLook& look);

  /// The scene for body poses in `kin` (after ComputeKinematics), object pose X_WO and
  /// occluders. Reuses `scene`'s storage; meshes are shared, so the renderer uploads them once.
  void Build(const model::KinematicsData& kin, const Eigen::Isometry3d& X_WO,
             const std::vector<OccluderPose>& occluders, cam::Scene* scene) const;

  /// Instance id of hand-arm body b (arm or finger).
  std::uint16_t BodyInstance(int b) const { return body_instance_[b]; }
  /// Human-readable names of the instance ids used (for mask legends).
  static std::string InstanceName(std::uint16_t id);

 private:
  struct BodyShape {
    int body;
    cam::SceneShape shape;  ///< X_WS holds the pose in the body frame until Build
  };
  const model::HandArmModel& hand_;
  const cam::TagLayout& tags_;
  SceneLook look_;
  std::vector<std::uint16_t> body_instance_;
  std::vector<BodyShape> body_shapes_;
  std::vector<cam::SceneShape> object_shapes_;    ///< one per material of the object's mesh
  std::vector<cam::SceneShape> backdrop_shapes_;  ///< world-fixed, one per palette colour
};

}  // namespace vfg::cosim
