#include "camera/render/scene.h"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "camera/tag_family.h"
#include "core/error.h"

namespace vfg::cam {
namespace {

bool InUnit(float v) { return std::isfinite(v) && v >= 0.0f && v <= 1.0f; }

bool IsRigid(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.linear();
  return X.matrix().allFinite() &&
         (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0.0;
}

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

void Material::Validate() const {
  if (!InUnit(rgb.x()) || !InUnit(rgb.y()) || !InUnit(rgb.z()))
    throw vfg::Error("material rgb must be in [0, 1]");
  if (!InUnit(ambient) || !InUnit(diffuse) || !InUnit(specular))
    throw vfg::Error("material ambient, diffuse and specular must be in [0, 1]");
  if (!std::isfinite(shininess) || shininess < 1.0f || shininess > 1000.0f)
    throw vfg::Error("material shininess must be in [1, 1000]");
}

SceneShape SceneShape::Box(const Eigen::Vector3d& half_extents_m, const Eigen::Isometry3d& X_WS,
                           const Material& material, std::uint16_t instance_id) {
  SceneShape s;
  s.kind = ShapeKind::kBox;
  s.half_extents_m = half_extents_m;
  s.X_WS = X_WS;
  s.material = material;
  s.instance_id = instance_id;
  return s;
}

SceneShape SceneShape::Sphere(double radius_m, const Eigen::Isometry3d& X_WS,
                              const Material& material, std::uint16_t instance_id) {
  SceneShape s;
  s.kind = ShapeKind::kSphere;
  s.radius_m = radius_m;
  s.X_WS = X_WS;
  s.material = material;
  s.instance_id = instance_id;
  return s;
}

SceneShape SceneShape::Cylinder(double radius_m, double length_m, const Eigen::Isometry3d& X_WS,
                                const Material& material, std::uint16_t instance_id) {
  SceneShape s;
  s.kind = ShapeKind::kCylinder;
  s.radius_m = radius_m;
  s.length_m = length_m;
  s.X_WS = X_WS;
  s.material = material;
  s.instance_id = instance_id;
  return s;
}

SceneShape SceneShape::MeshShape(std::shared_ptr<const Mesh> mesh, const Eigen::Isometry3d& X_WS,
                                 const Material& material, std::uint16_t instance_id) {
  SceneShape s;
  s.kind = ShapeKind::kMesh;
  s.mesh = std::move(mesh);
  s.X_WS = X_WS;
  s.material = material;
  s.instance_id = instance_id;
  return s;
}

Eigen::Vector3d SceneShape::Scale() const {
  switch (kind) {
    case ShapeKind::kBox:
      return half_extents_m;
    case ShapeKind::kSphere:
      return Eigen::Vector3d::Constant(radius_m);
    case ShapeKind::kCylinder:
      return Eigen::Vector3d(radius_m, radius_m, length_m);
    case ShapeKind::kMesh:
      return mesh_scale;
  }
  return Eigen::Vector3d::Ones();
}

void Scene::Validate() const {
  // Shapes: sizes, meshes, poses, materials. Messages are only formatted on failure, so that a
  // valid scene is checked without allocating.
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const SceneShape& s = shapes[i];
    const auto fail = [&](const std::string& why) {
      throw vfg::Error(fmt::format("scene shape {} (instance {}): {}", i, s.instance_id, why));
    };
    const Eigen::Vector3d scale = s.Scale();
    if (!Positive(scale.x()) || !Positive(scale.y()) || !Positive(scale.z()))
      fail(fmt::format("sizes must be finite and > 0, got {} {} {}", scale.x(), scale.y(),
                       scale.z()));
    if (s.kind == ShapeKind::kMesh && (s.mesh == nullptr || s.mesh->indices.empty()))
      fail("a mesh shape needs a non-empty mesh");
    if (!IsRigid(s.X_WS)) fail("X_WS must be a finite rigid transform");
    if (s.diffuse_map && (s.kind != ShapeKind::kMesh || s.mesh->uvs.empty()))
      fail("a diffuse map needs a mesh with texture coordinates");
    try {
      s.material.Validate();
    } catch (const vfg::Error& e) {
      fail(e.what());
    }
  }
  // Tags: ids, sizes, poses, materials.
  for (std::size_t i = 0; i < tags.size(); ++i) {
    const SceneTag& t = tags[i];
    const auto fail = [&](const std::string& why) {
      throw vfg::Error(fmt::format("scene tag {} (id {}): {}", i, t.tag_id, why));
    };
    if (t.tag_id < 0 || t.tag_id >= TagFamily36h11Size())
      fail(fmt::format("id is not in tag36h11 (0..{})", TagFamily36h11Size() - 1));
    if (!Positive(t.size_m)) fail("size_m must be > 0");
    if (!IsRigid(t.X_WT)) fail("X_WT must be a finite rigid transform");
    if (!InUnit(t.ink)) fail("ink must be in [0, 1]");
    try {
      t.material.Validate();
    } catch (const vfg::Error& e) {
      fail(e.what());
    }
  }
  // Background and light.
  if (!InUnit(background_rgb.x()) || !InUnit(background_rgb.y()) || !InUnit(background_rgb.z()))
    throw vfg::Error("scene background_rgb must be in [0, 1]");
  for (const auto& [l, name] : {std::pair{&light, "light"}, std::pair{&fill, "fill light"}}) {
    if (!l->direction.allFinite() || l->direction.norm() < 1e-9)
      throw vfg::Error(fmt::format("scene {} direction must be a finite non-zero vector", name));
    if (!std::isfinite(l->intensity) || l->intensity < 0.0f)
      throw vfg::Error(fmt::format("scene {} intensity must be >= 0", name));
  }
  if (!std::isfinite(ambient_scale) || ambient_scale < 0.0f)
    throw vfg::Error("scene ambient_scale must be >= 0");
}

}  // namespace vfg::cam
