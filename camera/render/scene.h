#pragma once
// The plain scene description the renderer draws: shapes with poses, materials and instance ids,
// AprilTags printed on them, a background colour, a key and a fill light (directional) and the
// ambient level. The caller (the
// co-simulation) rebuilds it from the physics state for every frame; the renderer keeps the GPU
// geometry between frames, so rebuilding a scene with the same meshes only updates poses.
//
// Frames: W is the world, S a shape's own frame, T a tag's frame (AprilTag's convention).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "camera/render/mesh.h"
#include "camera/render/texture.h"

namespace vfg::cam {

/// Instance id of pixels that show no shape.
inline constexpr std::uint16_t kBackgroundInstanceId = 0;

/// Surface appearance (Blinn-Phong). Colours are linear values in [0, 1], in R, G, B order.
struct Material {
  Eigen::Vector3f rgb = Eigen::Vector3f(0.7f, 0.7f, 0.7f);  ///< albedo (R, G, B)
  float ambient = 0.35f;    ///< fraction of the albedo seen without direct light
  float diffuse = 0.65f;    ///< Lambert weight of the directional light
  float specular = 0.1f;    ///< weight of the white highlight
  float shininess = 32.0f;  ///< Blinn-Phong exponent
  /// Throws vfg::Error for values outside [0, 1] (shininess: [1, 1000]) or non-finite ones.
  void Validate() const;
};

/// What a shape is. Box, sphere and cylinder are scaled unit primitives the renderer tessellates
/// once; a mesh is the caller's.
enum class ShapeKind { kBox, kSphere, kCylinder, kMesh };

/// One rigid shape of the scene.
struct SceneShape {
  ShapeKind kind = ShapeKind::kBox;
  /// kBox: half-extents along the shape frame's x, y, z [m].
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Constant(0.05);
  /// kSphere, kCylinder: radius [m].
  double radius_m = 0.05;
  /// kCylinder: full length along the shape frame's z, centred on its origin [m].
  double length_m = 0.1;
  /// kMesh: geometry in the shape frame [m]. The renderer recognises a mesh by this pointer's
  /// identity and uploads it once; do not modify a mesh after sharing it.
  std::shared_ptr<const Mesh> mesh;
  /// kMesh: per-axis scale applied to the mesh in the shape frame.
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
  /// Pose of the shape frame in the world.
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  Material material;
  /// kMesh with texture coordinates: a diffuse map, the albedo being material.rgb times the texel
  /// (sampled as the tags are: mipmapped, anisotropic unless a triangle is seen nearly edge-on).
  /// Null: none.
  std::shared_ptr<const Texture> diffuse_map;
  /// Id written to the instance mask. 0 means background (a table or backdrop may use it); the
  /// caller chooses the others.
  std::uint16_t instance_id = 1;

  static SceneShape Box(const Eigen::Vector3d& half_extents_m, const Eigen::Isometry3d& X_WS,
                        const Material& material, std::uint16_t instance_id);
  static SceneShape Sphere(double radius_m, const Eigen::Isometry3d& X_WS, const Material& material,
                           std::uint16_t instance_id);
  static SceneShape Cylinder(double radius_m, double length_m, const Eigen::Isometry3d& X_WS,
                             const Material& material, std::uint16_t instance_id);
  static SceneShape MeshShape(std::shared_ptr<const Mesh> mesh, const Eigen::Isometry3d& X_WS,
                              const Material& material, std::uint16_t instance_id);

  /// Per-axis scale that maps the unit primitive (or the mesh) onto this shape.
  Eigen::Vector3d Scale() const;
};

/// A tag36h11 marker printed on a surface: a square of edge size_m * 10 / 8 (black square plus
/// the white quiet zone) centred on the tag frame's origin in its z = 0 plane. The printed side
/// faces -z_T (z_T points into the surface it is printed on), x_T runs along the printed columns
/// and y_T along the printed rows, as in AprilTag and camera/tag_layout.h.
struct SceneTag {
  int tag_id = 0;
  /// Edge of the black square (the detected corners) [m].
  double size_m = 0.05;
  /// Pose of the tag frame in the world.
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  /// Instance id of the object the tag is printed on.
  std::uint16_t instance_id = 1;
  /// Paper: `rgb` is the white; the printed black is `ink` times it.
  Material material{Eigen::Vector3f(0.95f, 0.95f, 0.95f), 0.4f, 0.6f, 0.03f, 16.0f};
  float ink = 0.06f;
};

/// A directional light (the materials' ambient term, scaled by Scene::ambient_scale, is apart).
struct DirectionalLight {
  /// Frame `direction` is given in: the world, or the camera (a light that moves with it).
  enum class Frame { kWorld, kCamera };
  Frame frame = Frame::kWorld;
  /// Direction the light travels (from the light into the scene), not necessarily unit.
  Eigen::Vector3d direction = Eigen::Vector3d(0.3, 0.2, -1.0);
  /// Scales the diffuse and specular terms.
  float intensity = 1.0f;
};

/// Everything one frame shows.
struct Scene {
  std::vector<SceneShape> shapes;
  std::vector<SceneTag> tags;
  /// Colour of pixels without a surface (R, G, B in [0, 1]).
  Eigen::Vector3f background_rgb = Eigen::Vector3f(0.12f, 0.12f, 0.14f);
  /// The key light.
  DirectionalLight light;
  /// A second light, off (intensity 0) unless set: lights the faces the key light leaves in its
  /// shadow side, as a lab's fill light does.
  DirectionalLight fill{DirectionalLight::Frame::kWorld, Eigen::Vector3d(0.0, 0.0, 1.0), 0.0f};
  /// Scales every material's ambient term (1: the materials' own).
  float ambient_scale = 1.0f;
  /// The key light casts shadows (shapes on shapes and on tags; a shadow map along the light,
  /// RendererOptions::shadow_map_px square, fitted to the shapes' bounding spheres).
  bool shadows = false;

  /// Throws vfg::Error naming the first bad shape or tag (non-positive size, missing mesh,
  /// non-finite pose, tag id outside tag36h11, bad material or light).
  void Validate() const;
};

}  // namespace vfg::cam
