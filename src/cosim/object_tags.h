#pragma once
// The cameras' tag layouts against the object they sit on: `tags: auto` placed on the object's
// mesh, faces named by their normal resolved, and every layout checked to lie on the mesh
// (camera/tag_surface_check.h) when a scenario is loaded.
//
// Frames: a tag layout (a file, or placed) gives its faces in the object's mesh file frame F (the
// frame its author sees in the mesh), and so do the cameras' CameraSetup::tags; the object model,
// the physics, the renderer, the estimators and the trace use the body frame O, principal at the
// centre of mass (model/object_model.h), and take the tags through TagsInBodyFrame. For the prism
// F = O and nothing changes.

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "camera/planar_regions.h"
#include "camera/tag_layout.h"
#include "cosim/camera_setup.h"
#include "model/mesh.h"
#include "model/object_model.h"

namespace vfg::cosim {

/// The object's mesh as the camera library takes it, and its planar regions.
struct ObjectSurface {
  cam::SurfaceMesh mesh;
  std::vector<cam::PlanarRegion> regions;
};

/// The surface of a mesh as loaded (in the mesh file's frame, scaled to metres): what tags are
/// placed on, by a scenario's `tags: auto` and by `vfgrasp tags`.
ObjectSurface SurfaceOf(const model::TriangleMesh& mesh);

/// The surface of the object a URDF describes (model/object_model.h) in its mesh file's frame F,
/// read once per file while a ConfigFileCache lives.
ObjectSurface LoadObjectSurface(const std::filesystem::path& object_urdf);

/// Gives each camera its layout on the object: placed for `tags: auto` (a failure names the
/// `tags` key), faces named by their normal resolved (a failure names the layout file), then
/// checked on the mesh: a tag off it ends with "FILE: tag N: reason (by how much)" (vfg::Error).
/// Layouts (files, placed) and the cameras' CameraSetup::tags are in the mesh file's frame F.
/// `tags: none` gives an empty layout.
void ResolveCameraTags(const std::filesystem::path& object_urdf, std::vector<CameraSetup>& cameras);

/// Refuses an estimating camera with `tags: none` when `estimator` finds the object by its tags
/// (EstimatorEntry::needs_tags, the apriltag estimator): a ConfigError at that camera's `tags`.
void CheckTagsForEstimator(const std::vector<CameraSetup>& cameras, const std::string& estimator);

/// The layout re-expressed in another object frame: faces' origins, normals and u axes moved by
/// X_new_old (p_new = X_new_old p_old), then the tag poses derived again; the identity returns
/// the layout untouched.
cam::TagLayout ChangeTagFrame(cam::TagLayout tags, const Eigen::Isometry3d& X_new_old);

/// `tags`, as the layout file gives them (frame F), in the object's body frame O (object.X_OF).
cam::TagLayout TagsInBodyFrame(const model::RigidObjectModel& object, cam::TagLayout tags);

}  // namespace vfg::cosim
