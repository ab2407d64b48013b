#pragma once
// The cameras' tag layouts against the object they sit on: `tags: auto` placed on the object's
// mesh, faces named by their normal resolved, and every layout checked to lie on the mesh
// (camera/tag_surface_check.h) when a scenario is loaded.

#include <filesystem>
#include <string>
#include <vector>

#include "camera/planar_regions.h"
#include "cosim/camera_setup.h"
#include "model/mesh.h"

namespace vfg::cosim {

/// The object's mesh as the camera library takes it, and its planar regions.
struct ObjectSurface {
  cam::SurfaceMesh mesh;
  std::vector<cam::PlanarRegion> regions;
};

/// The surface of a mesh as loaded (in the mesh file's frame, scaled to metres): what tags are
/// placed on, by a scenario's `tags: auto` and by `vfgrasp tags`.
ObjectSurface SurfaceOf(const model::TriangleMesh& mesh);

/// The surface of the object a URDF describes (model/object_model.h), read once per file while
/// a ConfigFileCache lives.
ObjectSurface LoadObjectSurface(const std::filesystem::path& object_urdf);

/// Gives each camera its layout on the object: placed for `tags: auto` (a failure names the
/// `tags` key), faces named by their normal resolved (a failure names the layout file), then
/// checked on the mesh: a tag off it ends with "FILE: tag N: reason (by how much)" (vfg::Error).
/// Layouts (files, placed) are in the mesh file's frame; this is the one place where they become
/// the cameras' CameraSetup::tags in the object model's frame. `tags: none` gives an empty layout.
void ResolveCameraTags(const std::filesystem::path& object_urdf, std::vector<CameraSetup>& cameras);

/// Refuses an estimating camera with `tags: none` when `estimator` finds the object by its tags
/// (EstimatorEntry::needs_tags, the apriltag estimator): a ConfigError at that camera's `tags`.
void CheckTagsForEstimator(const std::vector<CameraSetup>& cameras, const std::string& estimator);

}  // namespace vfg::cosim
