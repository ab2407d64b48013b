#pragma once
// The cameras' tag layouts against the object they sit on: `tags: auto` placed on the object's
// mesh, faces named by their normal resolved, and every layout checked to lie on the mesh
// (camera/tag_surface_check.h) when a scenario is loaded.

#include <filesystem>
#include <vector>

#include "camera/planar_regions.h"
#include "cosim/camera_setup.h"

namespace vfg::cosim {

/// The object's mesh as the camera library takes it, and its planar regions.
struct ObjectSurface {
  cam::SurfaceMesh mesh;
  std::vector<cam::PlanarRegion> regions;
};

/// The surface of the object a URDF describes (model/object_model.h), read once per file while
/// a ConfigFileCache lives.
ObjectSurface LoadObjectSurface(const std::filesystem::path& object_urdf);

/// Gives each camera its layout on the object: placed for `tags: auto` (a failure names the
/// `tags` key), faces named by their normal resolved (a failure names the layout file), then
/// checked on the mesh: a tag off it ends with "FILE: tag N: reason (by how much)" (vfg::Error).
void ResolveCameraTags(const std::filesystem::path& object_urdf, std::vector<CameraSetup>& cameras);

}  // namespace vfg::cosim
