#include "cosim/object_tags.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <memory>
#include <utility>

#include "camera/tag_surface_check.h"
#include "core/config_file_cache.h"
#include "core/error.h"
#include "core/field_json.h"
#include "cosim/estimator.h"
#include "model/object_model.h"

namespace vfg::cosim {

ObjectSurface SurfaceOf(const model::TriangleMesh& mesh) {
  ObjectSurface s;
  s.mesh.vertices = mesh.vertices;
  s.mesh.triangles = mesh.triangles;
  s.regions = cam::FindPlanarRegions(s.mesh);
  return s;
}

ObjectSurface LoadObjectSurface(const std::filesystem::path& object_urdf) {
  return vfg::ConfigFileCache::Memo<ObjectSurface>(
      object_urdf, [](const std::filesystem::path& file) {
        const model::RigidObjectModel object = model::LoadObjectUrdf(file);
        model::TriangleMesh mesh_F = object.mesh;  // the model's is in the body frame O
        if (object.X_OF.matrix() != Eigen::Matrix4d::Identity())
          for (Eigen::Vector3d& v : mesh_F.vertices) v = object.X_OF.inverse() * v;
        return SurfaceOf(mesh_F);
      });
}

namespace {

// Tags placed on the object, once per object and options while a ConfigFileCache lives.
cam::TagLayout PlacedTags(const std::filesystem::path& object_urdf, const ObjectSurface& surface,
                          const CameraSetup& c) {
  vfg::ConfigFileCache* cache = vfg::ConfigFileCache::Active();
  const std::string key =
      fmt::format("auto tags\n{}\n{}", object_urdf.string(), FieldsToJson(*c.auto_tags).dump());
  if (cache != nullptr)
    if (const auto known = cache->FindResult(key))
      return *std::static_pointer_cast<const cam::TagLayout>(known);
  cam::TagLayout layout;
  try {
    layout = cam::PlaceTags(surface.regions, *c.auto_tags);
  } catch (const vfg::Error& e) {
    throw c.tags_place.Error(e.what());
  }
  if (cache != nullptr) cache->RememberResult(key, std::make_shared<const cam::TagLayout>(layout));
  return layout;
}

// The layout of one camera on the object (placed, or its file's, resolved and checked; none
// for `tags: none`), in the mesh file's frame.
cam::TagLayout LayoutOn(const std::filesystem::path& object_urdf, const ObjectSurface& surface,
                        const CameraSetup& c) {
  if (c.no_tags) return cam::TagLayout{};
  if (c.auto_tags) return PlacedTags(object_urdf, surface, c);
  cam::TagLayout layout = c.tags;
  try {
    cam::ResolveMeshFaces(layout, surface.regions);
    layout.Validate();
  } catch (const vfg::Error& e) {
    throw vfg::Error(fmt::format("{}: {}", c.tags_file.string(), e.what()));
  }
  cam::CheckTagsOnSurface(layout, surface.mesh, surface.regions, c.tags_file.string());
  return layout;
}

// The registered estimators that need no tags.
std::vector<std::string> EstimatorsWithoutTags() {
  std::vector<std::string> names;
  for (const std::string& name : EstimatorNames())
    if (!EstimatorNamed(name).needs_tags) names.push_back(name);
  return names;
}

}  // namespace

void ResolveCameraTags(const std::filesystem::path& object_urdf,
                       std::vector<CameraSetup>& cameras) {
  if (cameras.empty()) return;
  const ObjectSurface surface = LoadObjectSurface(object_urdf);
  // Layouts and CameraSetup::tags are in the mesh file's frame (TagsInBodyFrame moves them).
  for (CameraSetup& c : cameras) c.tags = LayoutOn(object_urdf, surface, c);
}

void CheckTagsForEstimator(const std::vector<CameraSetup>& cameras, const std::string& estimator) {
  const EstimatorEntry* entry = FindEstimator(estimator);
  if (entry == nullptr || !entry->needs_tags) return;  // an unknown name is reported by its key
  for (const CameraSetup& c : cameras)
    if (c.no_tags && c.role == CameraRole::kEstimate)
      throw c.tags_place.Error(fmt::format(
          "none: the object carries no tags, and estimation.estimator '{}' finds it by its "
          "tags; use estimation.estimator: oracle (or an estimator that needs no tags: {}), or "
          "give tags: auto or a layout file",
          estimator, fmt::join(EstimatorsWithoutTags(), " | ")));
}

cam::TagLayout ChangeTagFrame(cam::TagLayout tags, const Eigen::Isometry3d& X_new_old) {
  if (X_new_old.matrix() == Eigen::Matrix4d::Identity()) return tags;
  for (cam::ObjectFace& face : tags.faces) {
    face.origin = X_new_old * face.origin;
    face.normal = X_new_old.linear() * face.normal;
    face.u_axis = X_new_old.linear() * face.u_axis;
  }
  tags.Derive();
  return tags;
}

cam::TagLayout TagsInBodyFrame(const model::RigidObjectModel& object, cam::TagLayout tags) {
  return ChangeTagFrame(std::move(tags), object.X_OF);
}

}  // namespace vfg::cosim
