#include "cosim/object_tags.h"

#include <fmt/format.h>

#include <memory>

#include "camera/tag_surface_check.h"
#include "core/config_file_cache.h"
#include "core/error.h"
#include "core/field_json.h"
#include "model/object_model.h"

namespace vfg::cosim {

ObjectSurface LoadObjectSurface(const std::filesystem::path& object_urdf) {
  return vfg::ConfigFileCache::Memo<ObjectSurface>(
      object_urdf, [](const std::filesystem::path& file) {
        const model::RigidObjectModel object = model::LoadObjectUrdf(file);
        ObjectSurface s;
        s.mesh.vertices = object.mesh.vertices;
        s.mesh.triangles = object.mesh.triangles;
        s.regions = cam::FindPlanarRegions(s.mesh);
        return s;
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

// The layout of one camera on the object (placed, or its file's, resolved and checked).
cam::TagLayout LayoutOn(const std::filesystem::path& object_urdf, const ObjectSurface& surface,
                        const CameraSetup& c) {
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

}  // namespace

void ResolveCameraTags(const std::filesystem::path& object_urdf,
                       std::vector<CameraSetup>& cameras) {
  if (cameras.empty()) return;
  const ObjectSurface surface = LoadObjectSurface(object_urdf);
  for (CameraSetup& c : cameras) c.tags = LayoutOn(object_urdf, surface, c);
}

}  // namespace vfg::cosim
