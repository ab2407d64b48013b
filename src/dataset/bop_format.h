#pragma once
// The BOP format's conventions (bop_toolkit docs/bop_datasets_format.md): the object model in
// millimetres in a model frame at the centre of its 3-D bounding box, camera.json and
// models_info.json, and JSON written the way the toolkit writes it.
//
// Frames: O is vfgrasp's object body frame (principal at the centre of mass,
// model/object_model.h), F the mesh file's own frame (X_OF; F = O for the prism); M is BOP's
// model frame: F's axes, origin at the centre of the mesh's bounding box in F (for the prism
// X_OM is a pure translation). C is the camera (OpenCV), W the world.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "camera/camera_model.h"
#include "model/object_model.h"

namespace vfg::dataset {

/// BOP's object id of the prism (the only object).
inline constexpr int kPrismObjectId = 1;

/// The object as BOP sees it.
struct BopModel {
  /// Pose of the model frame M in the body frame O (X_OF, then a translation to the
  /// bounding-box centre in F).
  Eigen::Isometry3d X_OM = Eigen::Isometry3d::Identity();
  /// Flat-shaded triangles in M [mm]: three vertices per triangle, each with the face normal.
  std::vector<Eigen::Vector3d> vertices_mm;
  std::vector<Eigen::Vector3d> normals;
  std::array<int, 3> rgb{};                           ///< vertex colour, 0-255
  Eigen::Vector3d min_mm = Eigen::Vector3d::Zero();   ///< bounding box corner in M
  Eigen::Vector3d size_mm = Eigen::Vector3d::Zero();  ///< bounding box extents
  double diameter_mm = 0.0;                           ///< largest distance between two vertices
};

/// The BOP model of `object` (its mesh, in mm, in M: the mesh file's axes, bounding-box centred).
BopModel MakeBopModel(const model::RigidObjectModel& object);

/// models/obj_000001.ply: ASCII PLY with float x y z (mm), nx ny nz, uchar red green blue, and
/// triangles as `list uchar int vertex_indices`.
void WritePly(const std::filesystem::path& file, const BopModel& model);

/// models/models_info.json: {"1": {diameter, min_x, min_y, min_z, size_x, size_y, size_z}}.
void WriteModelsInfo(const std::filesystem::path& file, const BopModel& model);

/// camera.json: {cx, cy, depth_scale, fx, fy, height, width}.
void WriteCameraJson(const std::filesystem::path& file, const cam::Intrinsics& k,
                     double depth_scale);

/// `value` as Python's json.dumps(value, sort_keys=True) writes it (", " and ": " separators;
/// numbers as nlohmann writes them: integers as integers, doubles in the shortest form that reads
/// back to the same double).
std::string PythonStyleJson(const nlohmann::json& value);

/// A file keyed by image id as the toolkit's save_json writes it: "{\n", one line
/// `  "ID": VALUE` per id in ascending order, separated by ",\n", then "\n}" (no final newline).
void WriteImageMap(const std::filesystem::path& file, const std::map<int, nlohmann::json>& entries);

/// A 3x3 matrix as nine numbers, row by row (BOP's cam_K, cam_R_m2c, cam_R_w2c).
nlohmann::json RowMajor(const Eigen::Matrix3d& m);
/// A vector as three numbers.
nlohmann::json Vector(const Eigen::Vector3d& v);

/// Writes `text` to `file` (binary, exactly these bytes); throws vfg::Error on failure.
void WriteTextFile(const std::filesystem::path& file, const std::string& text);

}  // namespace vfg::dataset
