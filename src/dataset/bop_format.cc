#include "dataset/bop_format.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "core/error.h"

namespace vfg::dataset {

namespace {

// The object's mesh in the mesh file's frame F (p_F = X_OF^-1 p_O; the body mesh itself when
// F = O, as for the prism).
model::TriangleMesh MeshInFileFrame(const model::RigidObjectModel& object) {
  model::TriangleMesh mesh = object.mesh;
  if (object.X_OF.matrix() == Eigen::Matrix4d::Identity()) return mesh;
  const Eigen::Isometry3d X_FO = object.X_OF.inverse();
  for (Eigen::Vector3d& v : mesh.vertices) v = X_FO * v;
  return mesh;
}

}  // namespace

BopModel MakeBopModel(const model::RigidObjectModel& object) {
  const model::TriangleMesh mesh = MeshInFileFrame(object);
  if (mesh.vertices.empty() || mesh.triangles.empty())
    throw vfg::Error(fmt::format("{}: the object has no mesh", object.urdf_file.string()));
  BopModel m;
  // The model frame: the mesh file's axes at the centre of its bounding box there.
  Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  m.X_OM.translation() = centre;
  if (object.X_OF.matrix() != Eigen::Matrix4d::Identity()) m.X_OM = object.X_OF * m.X_OM;
  m.min_mm = 1e3 * (lo - centre);
  m.size_mm = 1e3 * (hi - lo);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    for (std::size_t j = i + 1; j < mesh.vertices.size(); ++j)
      m.diameter_mm = std::max(m.diameter_mm, 1e3 * (mesh.vertices[i] - mesh.vertices[j]).norm());
  // Flat shading: every triangle its own three vertices with its face normal.
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const Eigen::Vector3d n = mesh.TriangleNormal(t);
    for (int c = 0; c < 3; ++c) {
      m.vertices_mm.push_back(
          1e3 *
          (mesh.vertices[static_cast<std::size_t>(mesh.triangles[static_cast<std::size_t>(t)][c])] -
           centre));
      m.normals.push_back(n);
    }
  }
  for (int c = 0; c < 3; ++c)
    m.rgb[static_cast<std::size_t>(c)] =
        static_cast<int>(std::lround(255.0 * std::clamp(object.rgba[c], 0.0, 1.0)));
  return m;
}

void WritePly(const std::filesystem::path& file, const BopModel& model) {
  std::string text = fmt::format(
      "ply\nformat ascii 1.0\ncomment vfgrasp prism, millimetres, BOP model frame (bounding-box "
      "centre)\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\nproperty uchar red\n"
      "property uchar green\nproperty uchar blue\nelement face {}\n"
      "property list uchar int vertex_indices\nend_header\n",
      model.vertices_mm.size(), model.vertices_mm.size() / 3);
  for (std::size_t i = 0; i < model.vertices_mm.size(); ++i) {
    const Eigen::Vector3d& p = model.vertices_mm[i];
    const Eigen::Vector3d& n = model.normals[i];
    text += fmt::format("{:.6f} {:.6f} {:.6f} {:.6f} {:.6f} {:.6f} {} {} {}\n", p.x(), p.y(), p.z(),
                        n.x(), n.y(), n.z(), model.rgb[0], model.rgb[1], model.rgb[2]);
  }
  for (std::size_t t = 0; t < model.vertices_mm.size() / 3; ++t)
    text += fmt::format("3 {} {} {}\n", 3 * t, 3 * t + 1, 3 * t + 2);
  WriteTextFile(file, text);
}

void WriteModelsInfo(const std::filesystem::path& file, const BopModel& model) {
  const nlohmann::json info = {{"diameter", model.diameter_mm}, {"min_x", model.min_mm.x()},
                               {"min_y", model.min_mm.y()},     {"min_z", model.min_mm.z()},
                               {"size_x", model.size_mm.x()},   {"size_y", model.size_mm.y()},
                               {"size_z", model.size_mm.z()}};
  WriteImageMap(file, {{kPrismObjectId, info}});
}

void WriteCameraJson(const std::filesystem::path& file, const cam::Intrinsics& k,
                     double depth_scale) {
  const nlohmann::json j = {{"cx", k.cx},      {"cy", k.cy}, {"depth_scale", depth_scale},
                            {"fx", k.fx},      {"fy", k.fy}, {"height", k.height},
                            {"width", k.width}};
  WriteTextFile(file, j.dump(2) + "\n");
}

std::string PythonStyleJson(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::object: {
      std::string s = "{";
      bool first = true;
      for (const auto& [key, v] : value.items()) {
        if (!first) s += ", ";
        first = false;
        s += nlohmann::json(key).dump() + ": " + PythonStyleJson(v);
      }
      return s + "}";
    }
    case nlohmann::json::value_t::array: {
      std::string s = "[";
      for (std::size_t i = 0; i < value.size(); ++i) {
        if (i > 0) s += ", ";
        s += PythonStyleJson(value[i]);
      }
      return s + "]";
    }
    default:
      return value.dump();
  }
}

void WriteImageMap(const std::filesystem::path& file,
                   const std::map<int, nlohmann::json>& entries) {
  std::string text = "{\n";
  std::size_t i = 0;
  for (const auto& [id, value] : entries) {
    text += fmt::format("  \"{}\": {}", id, PythonStyleJson(value));
    if (++i != entries.size()) text += ",";
    text += "\n";
  }
  text += "}";
  WriteTextFile(file, text);
}

nlohmann::json RowMajor(const Eigen::Matrix3d& m) {
  nlohmann::json j = nlohmann::json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) j.push_back(m(r, c));
  return j;
}

nlohmann::json Vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

void WriteTextFile(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) throw vfg::Error(fmt::format("cannot write '{}'", file.string()));
}

}  // namespace vfg::dataset
