#include "cosim/scene_builder.h"

#include <fmt/format.h>

#include <map>
#include <random>

#include "core/error.h"
#include "cosim/mesh_look.h"

namespace vfg::cosim {
namespace {

cam::Material MaterialFrom(const Eigen::Vector4d& rgba) {
  cam::Material m;
  m.rgb = rgba.head<3>().cast<float>();
  return m;
}

// The backdrop's tiles as one world-fixed mesh per palette colour (tiles face `normal`).
std::vector<cam::SceneShape> BackdropShapes(const Backdrop& b) {
  std::mt19937_64 rng(b.seed);
  const auto uniform = [&rng]() { return static_cast<float>((rng() >> 11) * 0x1.0p-53); };
  std::vector<Eigen::Vector3f> palette;
  for (int c = 0; c < b.colors; ++c) {
    Eigen::Vector3f rgb;
    for (int i = 0; i < 3; ++i)
      rgb[i] = b.color_min[i] + (b.color_max[i] - b.color_min[i]) * uniform();
    palette.push_back(rgb);
  }
  // Columns along up projected on the wall, rows along v x n: CCW seen from the scene.
  const Eigen::Vector3d v = (b.up - b.up.dot(b.normal) * b.normal).normalized();
  const Eigen::Vector3d u = v.cross(b.normal);
  std::vector<std::vector<Eigen::Vector3d>> positions(palette.size());
  std::vector<std::vector<std::array<int, 3>>> triangles(palette.size());
  const double du = b.size_m.x() / b.tiles.x(), dv = b.size_m.y() / b.tiles.y();
  for (int j = 0; j < b.tiles.y(); ++j) {
    for (int i = 0; i < b.tiles.x(); ++i) {
      const std::size_t c = static_cast<std::size_t>(rng() % palette.size());
      const Eigen::Vector3d corner =
          b.center_m + (i * du - 0.5 * b.size_m.x()) * u + (j * dv - 0.5 * b.size_m.y()) * v;
      auto& p = positions[c];
      const auto first = static_cast<int>(p.size());
      for (const auto& [a, e] :
           {std::pair{0, 0}, std::pair{1, 0}, std::pair{1, 1}, std::pair{0, 1}})
        p.push_back(corner + a * du * u + e * dv * v);
      triangles[c].push_back({first, first + 1, first + 2});
      triangles[c].push_back({first, first + 2, first + 3});
    }
  }
  std::vector<cam::SceneShape> shapes;
  for (std::size_t c = 0; c < palette.size(); ++c) {
    if (triangles[c].empty()) continue;
    cam::Material m;
    m.rgb = palette[c];
    m.specular = 0.0f;
    shapes.push_back(cam::SceneShape::MeshShape(
        std::make_shared<const cam::Mesh>(cam::FlatShadedMesh(positions[c], triangles[c])),
        Eigen::Isometry3d::Identity(), m, instance::kBackground));
  }
  return shapes;
}

}  // namespace

SceneBuilder::SceneBuilder(const model::HandArmModel& hand, const model::RigidObjectModel& object,
                           const cam::TagLayout& tags, const SceneLook& look)
    : hand_(hand), tags_(tags), look_(look) {
  // A body belongs to finger f if only f's chain contains it; bodies shared by all are the arm.
  body_instance_.assign(hand.num_dofs(), instance::kArm);
  for (int b = 0; b < hand.num_dofs(); ++b) {
    int owner = -1, count = 0;
    for (std::size_t f = 0; f < hand.fingertips.size(); ++f) {
      const auto& chain = hand.fingertips[f].chain;
      if (std::find(chain.begin(), chain.end(), b) != chain.end())
        owner = static_cast<int>(f), ++count;
    }
    if (count == 1) body_instance_[b] = static_cast<std::uint16_t>(instance::kFingerBase + owner);
  }
  // Mesh visuals: each file read once, drawn with its materials (cosim/mesh_look.h).
  std::map<std::string, std::vector<MeshPart>> meshes;
  TextureCache textures;
  for (int b = 0; b < hand.num_dofs(); ++b) {
    for (const model::VisualGeometry& v : hand.bodies[b].visuals) {
      const cam::Material material = MaterialFrom(v.rgba);
      const std::uint16_t id = body_instance_[b];
      cam::SceneShape s;
      switch (v.kind) {
        case model::VisualGeometry::Kind::kBox:
          s = cam::SceneShape::Box(v.size / 2, v.X_BG, material, id);
          break;
        case model::VisualGeometry::Kind::kSphere:
          s = cam::SceneShape::Sphere(v.size.x(), v.X_BG, material, id);
          break;
        case model::VisualGeometry::Kind::kCylinder:
          s = cam::SceneShape::Cylinder(v.size.x(), v.size.y(), v.X_BG, material, id);
          break;
        case model::VisualGeometry::Kind::kMesh: {
          auto [it, fresh] = meshes.try_emplace(v.mesh_file.string());
          if (fresh) it->second = MeshParts(model::LoadObj(v.mesh_file), &textures);
          for (cam::SceneShape part : PartShapes(it->second, material, id)) {
            part.X_WS = v.X_BG;
            part.mesh_scale = v.mesh_scale;
            body_shapes_.push_back({b, part});
          }
          continue;
        }
      }
      body_shapes_.push_back({b, s});
    }
  }
  object_shapes_ =
      PartShapes(MeshParts(object.mesh, &textures), MaterialFrom(object.rgba), instance::kObject);
  if (look.backdrop) backdrop_shapes_ = BackdropShapes(*look.backdrop);
}

std::string SceneBuilder::InstanceName(std::uint16_t id) {
  switch (id) {
    case instance::kBackground:
      return "background";
    case instance::kObject:
      return "object";
    case instance::kFingerBase:
      return "thumb";
    case instance::kFingerBase + 1:
      return "finger2";
    case instance::kFingerBase + 2:
      return "finger3";
    case instance::kArm:
      return "arm";
    case instance::kTable:
      return "table";
    default:
      return id >= instance::kOccluderBase ? fmt::format("occluder{}", id - instance::kOccluderBase)
                                           : fmt::format("instance{}", id);
  }
}

void SceneBuilder::Build(const model::KinematicsData& kin, const Eigen::Isometry3d& X_WO,
                         const std::vector<OccluderPose>& occluders, cam::Scene* scene) const {
  scene->shapes.clear();
  scene->tags.clear();
  scene->background_rgb = look_.background_rgb;
  scene->light.frame = cam::DirectionalLight::Frame::kWorld;
  scene->light.direction = look_.light_direction;
  scene->light.intensity = look_.light_intensity;
  scene->fill.frame = cam::DirectionalLight::Frame::kWorld;
  scene->fill.direction = look_.fill_light_direction;
  scene->fill.intensity = look_.fill_light_intensity;
  scene->ambient_scale = look_.ambient;
  scene->shadows = look_.shadows;
  for (const BodyShape& bs : body_shapes_) {
    cam::SceneShape s = bs.shape;
    s.X_WS = kin.X_WB[bs.body] * bs.shape.X_WS;
    scene->shapes.push_back(std::move(s));
  }
  for (const cam::SceneShape& part : object_shapes_) {
    cam::SceneShape object = part;
    object.X_WS = X_WO;
    scene->shapes.push_back(std::move(object));
  }
  for (const cam::TagPlacement& t : tags_.tags) {
    cam::SceneTag tag;
    tag.tag_id = t.id;
    tag.size_m = t.size_m;
    tag.X_WT = X_WO * t.X_OT;
    tag.instance_id = instance::kObject;
    scene->tags.push_back(tag);
  }
  for (std::size_t k = 0; k < occluders.size(); ++k) {
    cam::Material m;
    m.rgb = occluders[k].rgb;
    scene->shapes.push_back(
        cam::SceneShape::Box(occluders[k].half_extents_m, occluders[k].X_WS, m,
                             static_cast<std::uint16_t>(instance::kOccluderBase + k)));
  }
  if (look_.table) {
    cam::Material m;
    m.rgb = look_.table_rgb;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(0.2, 0.5, look_.table_top_z_m - 0.02);
    scene->shapes.push_back(
        cam::SceneShape::Box(Eigen::Vector3d(1.0, 1.0, 0.02), X, m, instance::kTable));
  }
  for (const cam::SceneShape& s : backdrop_shapes_) scene->shapes.push_back(s);
}

}  // namespace vfg::cosim
