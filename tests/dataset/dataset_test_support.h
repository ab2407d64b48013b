#pragma once
// Helpers of the dataset tests: small dataset files over fig4, readers for what a dataset
// holds (JSON, PNG, the PLY model) and an independent rasteriser of the model.

#include <fmt/format.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/paper_fixture.h"

namespace vfg::testing {

/// A dataset file in `dir` over experiments/fig4.yaml with `body` appended (YAML at top level).
inline std::filesystem::path WriteDatasetFile(const std::filesystem::path& dir,
                                              const std::string& name, const std::string& body) {
  const std::string text = fmt::format("name: {}\nbase_scenario: {}\n{}", name,
                                       (SourceRoot() / "experiments" / "fig4.yaml").string(), body);
  return WriteFile(dir / (name + ".yaml"), text);
}

/// A short randomised dataset: two episodes of `duration_s`, every 2nd frame, every block on.
inline std::string SmallRandomisedBody(double duration_s) {
  return fmt::format(R"(seed: 11
episodes: 2
duration_s: {}
save_every_k_frames: 2
set: ["output.video=false"]
randomize:
  target: {{position_offset_m: [0.03, 0.03, 0.03], rotation_deg: 10}}
  camera: {{position_offset_m: [0.03, 0.03, 0.03], rotation_deg: 2}}
  light: {{direction_deg: 30, intensity: [0.7, 1.3]}}
  background: {{color_min: [0.2, 0.2, 0.2], color_max: [0.8, 0.8, 0.8]}}
  backdrop: {{probability: 1.0, distance_m: [2.5, 3.5]}}
  occluders: {{count: [1, 1], size_min: [0.05, 0.02, 0.05], size_max: [0.1, 0.03, 0.1],
              sight_fraction: [0.6, 0.8]}}
  noise: {{sigma: [1, 3]}}
  blur: {{probability: 0.5, subframes: [2, 3], exposure_s: [0.004, 0.008]}}
)",
                     duration_s);
}

inline nlohmann::json ReadJson(const std::filesystem::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

/// All regular files under `root` by relative path, with their bytes.
inline std::map<std::string, std::string> ReadTree(const std::filesystem::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    files[std::filesystem::relative(e.path(), root).generic_string()] =
        std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return files;
}

/// A triangle mesh read from an ASCII PLY as the BOP toolkit writes them (x y z first).
struct PlyMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3d> normals;
  std::vector<std::array<int, 3>> faces;
};

inline PlyMesh ReadAsciiPly(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  int vertices = 0, faces = 0;
  std::vector<std::string> properties;
  bool in_vertex = false;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream words(line);
    std::string a, b, c;
    words >> a >> b >> c;
    if (a == "element") {
      in_vertex = b == "vertex";
      if (b == "vertex") vertices = std::stoi(c);
      if (b == "face") faces = std::stoi(c);
    } else if (a == "property" && in_vertex) {
      properties.push_back(c);
    }
  }
  PlyMesh mesh;
  for (int i = 0; i < vertices; ++i) {
    std::getline(in, line);
    std::istringstream words(line);
    std::map<std::string, double> v;
    for (const std::string& p : properties) words >> v[p];
    mesh.vertices.emplace_back(v["x"], v["y"], v["z"]);
    mesh.normals.emplace_back(v["nx"], v["ny"], v["nz"]);
  }
  for (int i = 0; i < faces; ++i) {
    int n = 0;
    std::array<int, 3> f{};
    in >> n >> f[0] >> f[1] >> f[2];
    mesh.faces.push_back(f);
  }
  return mesh;
}

/// 3x3 from nine row-major numbers.
inline Eigen::Matrix3d RowMajor3(const nlohmann::json& j) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = j.at(static_cast<std::size_t>(3 * r + c)).get<double>();
  return m;
}

inline Eigen::Vector3d Vec3(const nlohmann::json& j) {
  return Eigen::Vector3d(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>());
}

/// The mesh (mm, model frame) at R, t [mm] through K, rasterised at pixel centres (a pixel is
/// covered when its centre lies inside a projected triangle): 255 covered, 0 not.
inline cv::Mat RasteriseModel(const PlyMesh& mesh, const Eigen::Matrix3d& K,
                              const Eigen::Matrix3d& R, const Eigen::Vector3d& t, int width,
                              int height) {
  cv::Mat out(height, width, CV_8UC1, cv::Scalar(0));
  std::vector<Eigen::Vector2d> p;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    const Eigen::Vector3d c = K * (R * v + t);
    p.emplace_back(c.x() / c.z(), c.y() / c.z());
  }
  for (const auto& f : mesh.faces) {
    const Eigen::Vector2d a = p[static_cast<std::size_t>(f[0])],
                          b = p[static_cast<std::size_t>(f[1])],
                          c = p[static_cast<std::size_t>(f[2])];
    const auto edge = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v,
                         const Eigen::Vector2d& q) {
      return (v.x() - u.x()) * (q.y() - u.y()) - (v.y() - u.y()) * (q.x() - u.x());
    };
    const double area = edge(a, b, c);
    if (std::abs(area) < 1e-12) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}))));
    const int x1 =
        std::min(width - 1, static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}))));
    const int y1 =
        std::min(height - 1, static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2d q(x, y);
        const double w0 = edge(b, c, q) / area, w1 = edge(c, a, q) / area,
                     w2 = edge(a, b, q) / area;
        if (w0 >= 0 && w1 >= 0 && w2 >= 0) out.at<std::uint8_t>(y, x) = 255;
      }
  }
  return out;
}

/// |a & b| / |a | b| of two 0/255 masks (1 when both are empty).
inline double MaskIoU(const cv::Mat& a, const cv::Mat& b) {
  const int inter = cv::countNonZero(a & b), uni = cv::countNonZero(a | b);
  return uni == 0 ? 1.0 : static_cast<double>(inter) / uni;
}

}  // namespace vfg::testing
