#pragma once
// What a BOP user checks in a dataset, as functions over its folder (gtest expectations): the
// layout and counts, the PLY model reprojected with scene_gt and cam_K against mask and depth,
// and the gt_info counts against the mask PNGs. Used on the datasets the tests generate, however
// they were generated (one process, shards, a Slurm array).

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "camera/tag_family.h"
#include "camera/tag_layout.h"
#include "cosim/scenario.h"
#include "dataset/dataset_test_support.h"

namespace vfg::testing {

namespace bop_checks_detail {
namespace fs = std::filesystem;

struct ModelView {
  cv::Mat depth_mm;  ///< CV_32FC1, the model's nearest surface along each pixel's ray, 0 = none
  cv::Mat mask;      ///< CV_8UC1, 255 where depth_mm > 0
};

// The PLY model (mm) at R, t through K: a pixel is covered when its centre falls in a projected
// triangle; its depth is where its ray meets that triangle's plane (the nearest one).
ModelView ViewModel(const PlyMesh& mesh, const Eigen::Matrix3d& K, const Eigen::Matrix3d& R,
                    const Eigen::Vector3d& t, int width, int height) {
  ModelView v;
  v.depth_mm = cv::Mat(height, width, CV_32FC1, cv::Scalar(0));
  const Eigen::Matrix3d K_inv = K.inverse();
  for (const auto& f : mesh.faces) {
    std::array<Eigen::Vector3d, 3> c;
    for (int i = 0; i < 3; ++i)
      c[static_cast<std::size_t>(i)] = R * mesh.vertices[static_cast<std::size_t>(f[i])] + t;
    const Eigen::Vector3d n = (c[1] - c[0]).cross(c[2] - c[0]);
    if (n.norm() < 1e-9) continue;
    const cv::Mat one = RasteriseModel(PlyMesh{{mesh.vertices[static_cast<std::size_t>(f[0])],
                                                mesh.vertices[static_cast<std::size_t>(f[1])],
                                                mesh.vertices[static_cast<std::size_t>(f[2])]},
                                               {},
                                               {{0, 1, 2}}},
                                       K, R, t, width, height);
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        if (!one.at<std::uint8_t>(y, x)) continue;
        const Eigen::Vector3d ray = K_inv * Eigen::Vector3d(x, y, 1.0);  // z = 1
        const double z = n.dot(c[0]) / n.dot(ray);
        float& d = v.depth_mm.at<float>(y, x);
        if (d == 0.0f || z < d) d = static_cast<float>(z);
      }
  }
  v.mask = v.depth_mm > 0.0f;
  return v;
}

// The model with the tags' printed squares (white border included) on it: the tags stand
// `surface_offset_m` off their faces, which moves the depth along an oblique ray by a few mm.
PlyMesh ModelWithTags(const PlyMesh& model) {
  const cosim::Scenario fig4 = cosim::LoadScenario(SourceRoot() / "experiments" / "fig4.yaml");
  const model::RigidObjectModel prism = PaperPrism();
  Eigen::Vector3d lo = prism.mesh.vertices.front(), hi = lo;
  for (const Eigen::Vector3d& v : prism.mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Eigen::Vector3d b = 0.5 * (lo + hi);  // the model frame's origin in the body frame
  PlyMesh out = model;
  const double scale = static_cast<double>(cam::TagTotalWidthCells()) / cam::TagBlackWidthCells();
  for (const cam::TagPlacement& tag : fig4.cameras.front().tags.tags) {
    const int first = static_cast<int>(out.vertices.size());
    for (const Eigen::Vector3d& c : cam::TagCornersInTag(tag.size_m * scale))
      out.vertices.push_back(1e3 * (tag.X_OT * c - b));
    out.faces.push_back({first, first + 1, first + 2});
    out.faces.push_back({first, first + 2, first + 3});
  }
  return out;
}

cv::Mat ReadPng(const fs::path& file) {
  cv::Mat m = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  EXPECT_FALSE(m.empty()) << file;
  return m;
}

}  // namespace bop_checks_detail

/// The scene folder names of the dataset in `root`, from its manifest.
inline std::vector<std::string> SceneNames(const std::filesystem::path& root) {
  std::vector<std::string> names;
  const nlohmann::json manifest = ReadJson(root / "vfgrasp_dataset.json");
  for (const auto& e : manifest.at("episodes"))
    names.push_back(fmt::format("{:06d}", e.at("scene_id").get<int>()));
  return names;
}

/// The BOP files, one scene per episode, every image of every scene in every label file.
inline void ExpectBopLayout(const std::filesystem::path& root) {
  namespace fs = std::filesystem;
  for (const char* f : {"camera.json", "models/obj_000001.ply", "models/models_info.json",
                        "vfgrasp_dataset.json", "dataset.yaml"})
    EXPECT_TRUE(fs::is_regular_file(root / f)) << f;
  const nlohmann::json manifest = ReadJson(root / "vfgrasp_dataset.json");
  ASSERT_FALSE(manifest.at("episodes").empty());
  std::int64_t images = 0;
  for (const auto& e : manifest.at("episodes")) {
    EXPECT_EQ(e.at("status"), "ok");
    const fs::path scene = root / "train" / fmt::format("{:06d}", e.at("scene_id").get<int>());
    const int n = e.at("images").get<int>();
    EXPECT_GT(n, 0);
    images += n;
    for (const char* f :
         {"scene_camera.json", "scene_gt.json", "scene_gt_info.json", "scene_tags.json",
          "scene_pose.json", "scene_robot.json", "scene_episode.json"})
      EXPECT_TRUE(fs::is_regular_file(scene / f)) << scene / f;
    for (const char* key : {"scene_camera.json", "scene_gt.json", "scene_gt_info.json",
                            "scene_tags.json", "scene_pose.json", "scene_robot.json"})
      EXPECT_EQ(ReadJson(scene / key).size(), static_cast<std::size_t>(n)) << key;
    for (int i = 0; i < n; ++i) {
      EXPECT_TRUE(fs::is_regular_file(scene / "rgb" / fmt::format("{:06d}.png", i)));
      EXPECT_TRUE(fs::is_regular_file(scene / "depth" / fmt::format("{:06d}.png", i)));
      EXPECT_TRUE(fs::is_regular_file(scene / "mask" / fmt::format("{:06d}_000000.png", i)));
      EXPECT_TRUE(fs::is_regular_file(scene / "mask_visib" / fmt::format("{:06d}_000000.png", i)));
    }
  }
  EXPECT_EQ(manifest.at("images").get<std::int64_t>(), images);
}

/// The model reprojected with scene_gt and cam_K covers each mask, and matches the depth PNG
/// where the object is seen.
inline void ExpectModelCoversMasksAndMatchesDepth(const std::filesystem::path& root) {
  namespace fs = std::filesystem;
  using namespace bop_checks_detail;
  const PlyMesh mesh = ReadAsciiPly(root / "models" / "obj_000001.ply");
  const PlyMesh tagged = ModelWithTags(mesh);
  const nlohmann::json camera = ReadJson(root / "camera.json");
  const int width = camera.at("width"), height = camera.at("height");
  int frames = 0;
  double worst_iou = 1.0;
  for (const std::string& scene_name : SceneNames(root)) {
    const fs::path scene = root / "train" / scene_name;
    const nlohmann::json cams = ReadJson(scene / "scene_camera.json");
    const nlohmann::json gts = ReadJson(scene / "scene_gt.json");
    for (const auto& [id, gt_list] : gts.items()) {
      const nlohmann::json& gt = gt_list.at(0);
      EXPECT_EQ(gt.at("obj_id"), 1);
      const nlohmann::json& cam = cams.at(id);
      const Eigen::Matrix3d K = RowMajor3(cam.at("cam_K"));
      const Eigen::Matrix3d R = RowMajor3(gt.at("cam_R_m2c"));
      const Eigen::Vector3d t = Vec3(gt.at("cam_t_m2c"));
      const ModelView model = ViewModel(mesh, K, R, t, width, height);
      const ModelView surface = ViewModel(tagged, K, R, t, width, height);
      const int im = std::stoi(id);
      const cv::Mat mask = ReadPng(scene / "mask" / fmt::format("{:06d}_000000.png", im));
      const cv::Mat visib = ReadPng(scene / "mask_visib" / fmt::format("{:06d}_000000.png", im));
      const cv::Mat depth = ReadPng(scene / "depth" / fmt::format("{:06d}.png", im));
      ASSERT_EQ(depth.type(), CV_16UC1);
      // mask is the object's silhouette whatever hides it: the model covers it.
      const double iou = MaskIoU(model.mask, mask);
      EXPECT_GE(iou, 0.98) << scene_name << " image " << id;
      worst_iou = std::min(worst_iou, iou);
      // Where the object is seen, the depth PNG (units of depth_scale mm) is the model's depth.
      const double scale = cam.at("depth_scale");
      int seen = 0, off = 0;
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
          if (!visib.at<std::uint8_t>(y, x)) continue;
          ++seen;
          const double z = surface.depth_mm.at<float>(y, x);
          if (z == 0.0 || std::abs(depth.at<std::uint16_t>(y, x) * scale - z) > 1.0) ++off;
        }
      EXPECT_LE(off, std::max(10, seen / 50)) << scene_name << " image " << id << ": " << off
                                              << " of " << seen << " visible pixels off by > 1 mm";
      ++frames;
    }
  }
  EXPECT_GE(frames, 20);
  ::testing::Test::RecordProperty("worst_iou", std::to_string(worst_iou));
}

/// scene_gt_info's counts and boxes are those of the mask PNGs.
inline void ExpectGtInfoIsThePixelCountsOfTheMasks(const std::filesystem::path& root) {
  namespace fs = std::filesystem;
  using namespace bop_checks_detail;
  int occluded = 0;
  for (const std::string& scene_name : SceneNames(root)) {
    const fs::path scene = root / "train" / scene_name;
    const nlohmann::json infos = ReadJson(scene / "scene_gt_info.json");
    for (const auto& [id, list] : infos.items()) {
      const nlohmann::json& info = list.at(0);
      const int im = std::stoi(id);
      const cv::Mat mask = ReadPng(scene / "mask" / fmt::format("{:06d}_000000.png", im));
      const cv::Mat visib = ReadPng(scene / "mask_visib" / fmt::format("{:06d}_000000.png", im));
      const int n_mask = cv::countNonZero(mask), n_visib = cv::countNonZero(visib);
      EXPECT_EQ(cv::countNonZero(visib & ~mask), 0) << "mask_visib outside mask, image " << id;
      const std::int64_t all = info.at("px_count_all");
      EXPECT_EQ(info.at("px_count_visib").get<int>(), n_visib);
      // px_count_all adds the silhouette's part outside the image (truncated frames).
      EXPECT_GE(all, n_mask);
      if (all > 0) {
        EXPECT_NEAR(info.at("visib_fract").get<double>(), static_cast<double>(n_visib) / all,
                    1e-12);
      }
      if (all == n_mask && n_mask > 0) {
        EXPECT_NEAR(info.at("visib_fract").get<double>(), static_cast<double>(n_visib) / n_mask,
                    1e-12);
      }
      if (n_visib > 0) {
        const cv::Rect box = cv::boundingRect(visib);
        const std::vector<int> bop = info.at("bbox_visib");
        EXPECT_EQ(bop, (std::vector<int>{box.x, box.y, box.width - 1, box.height - 1})) << id;
      }
      occluded += n_visib < n_mask;
    }
  }
  EXPECT_GT(occluded, 0) << "the fingers and the occluders hide part of the object somewhere";
}

}  // namespace vfg::testing
