// Whole datasets, generated and then read back as a BOP user would: the PLY model reprojected
// with scene_gt and cam_K against mask and depth, the gt_info counts against the mask PNGs, one
// frame's pose and units computed by hand, byte-identical output for one seed with 1 and 2
// workers, the vfgrasp labels' consistency, and bad input through the command.

#include "dataset/dataset_generator.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>

#include "app/dataset_command.h"
#include "camera/tag_family.h"
#include "camera/tag_layout.h"
#include "core/error.h"
#include "cosim/scenario.h"
#include "dataset/dataset_config.h"
#include "dataset_test_support.h"

namespace vfg::dataset {
namespace {

namespace fs = std::filesystem;

struct ModelView {
  cv::Mat depth_mm;  ///< CV_32FC1, the model's nearest surface along each pixel's ray, 0 = none
  cv::Mat mask;      ///< CV_8UC1, 255 where depth_mm > 0
};

// The PLY model (mm) at R, t through K: a pixel is covered when its centre falls in a projected
// triangle; its depth is where its ray meets that triangle's plane (the nearest one).
ModelView ViewModel(const testing::PlyMesh& mesh, const Eigen::Matrix3d& K,
                    const Eigen::Matrix3d& R, const Eigen::Vector3d& t, int width, int height) {
  ModelView v;
  v.depth_mm = cv::Mat(height, width, CV_32FC1, cv::Scalar(0));
  const Eigen::Matrix3d K_inv = K.inverse();
  for (const auto& f : mesh.faces) {
    std::array<Eigen::Vector3d, 3> c;
    for (int i = 0; i < 3; ++i)
      c[static_cast<std::size_t>(i)] = R * mesh.vertices[static_cast<std::size_t>(f[i])] + t;
    const Eigen::Vector3d n = (c[1] - c[0]).cross(c[2] - c[0]);
    if (n.norm() < 1e-9) continue;
    const cv::Mat one =
        testing::RasteriseModel(testing::PlyMesh{{mesh.vertices[static_cast<std::size_t>(f[0])],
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
testing::PlyMesh ModelWithTags(const testing::PlyMesh& model) {
  const cosim::Scenario fig4 =
      cosim::LoadScenario(testing::SourceRoot() / "experiments" / "fig4.yaml");
  const model::RigidObjectModel prism = testing::PaperPrism();
  Eigen::Vector3d lo = prism.mesh.vertices.front(), hi = lo;
  for (const Eigen::Vector3d& v : prism.mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Eigen::Vector3d b = 0.5 * (lo + hi);  // the model frame's origin in the body frame
  testing::PlyMesh out = model;
  const double scale = static_cast<double>(cam::TagTotalWidthCells()) / cam::TagBlackWidthCells();
  for (const cam::TagPlacement& tag : fig4.camera->tags.tags) {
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

// A randomised dataset generated once with 1 worker and once with 2.
class GeneratedDataset : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs each test case in a process of its own, two at a time: one folder per process.
    dir_ = testing::FreshDir(fmt::format("dataset_generated_{}", ::getpid()));
    const fs::path& dir = dir_;
    config_file_ = testing::WriteDatasetFile(dir, "randomised", testing::SmallRandomisedBody(1.0));
    const DatasetConfig config = LoadDatasetConfig(config_file_);
    one_ = dir / "one_worker";
    two_ = dir / "two_workers";
    GenerateOptions options;
    options.version = "test";
    GenerateDataset(config, one_, options);
    options.workers = 2;
    GenerateDataset(config, two_, options);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_, config_file_, one_, two_;
};
fs::path GeneratedDataset::dir_, GeneratedDataset::config_file_, GeneratedDataset::one_,
    GeneratedDataset::two_;

TEST_F(GeneratedDataset, HasTheBopLayout) {
  for (const char* f : {"camera.json", "models/obj_000001.ply", "models/models_info.json",
                        "vfgrasp_dataset.json", "dataset.yaml"})
    EXPECT_TRUE(fs::is_regular_file(one_ / f)) << f;
  const nlohmann::json manifest = testing::ReadJson(one_ / "vfgrasp_dataset.json");
  ASSERT_EQ(manifest.at("episodes").size(), 2u);
  std::int64_t images = 0;
  for (const auto& e : manifest.at("episodes")) {
    EXPECT_EQ(e.at("status"), "ok");
    const fs::path scene = one_ / "train" / fmt::format("{:06d}", e.at("scene_id").get<int>());
    const int n = e.at("images").get<int>();
    EXPECT_GE(n, 10);  // 1 s at 30 fps, every 2nd frame
    images += n;
    for (const char* f :
         {"scene_camera.json", "scene_gt.json", "scene_gt_info.json", "scene_tags.json",
          "scene_pose.json", "scene_robot.json", "scene_episode.json"})
      EXPECT_TRUE(fs::is_regular_file(scene / f)) << scene / f;
    for (const char* key : {"scene_camera.json", "scene_gt.json", "scene_gt_info.json",
                            "scene_tags.json", "scene_pose.json", "scene_robot.json"})
      EXPECT_EQ(testing::ReadJson(scene / key).size(), static_cast<std::size_t>(n)) << key;
    for (int i = 0; i < n; ++i) {
      EXPECT_TRUE(fs::is_regular_file(scene / "rgb" / fmt::format("{:06d}.png", i)));
      EXPECT_TRUE(fs::is_regular_file(scene / "depth" / fmt::format("{:06d}.png", i)));
      EXPECT_TRUE(fs::is_regular_file(scene / "mask" / fmt::format("{:06d}_000000.png", i)));
      EXPECT_TRUE(fs::is_regular_file(scene / "mask_visib" / fmt::format("{:06d}_000000.png", i)));
    }
  }
  EXPECT_EQ(manifest.at("images").get<std::int64_t>(), images);
}

TEST_F(GeneratedDataset, SameSeedIsByteIdenticalWithOneAndTwoWorkers) {
  const auto a = testing::ReadTree(one_), b = testing::ReadTree(two_);
  ASSERT_GT(a.size(), 100u);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [path, bytes] : a) {
    ASSERT_TRUE(b.count(path)) << path;
    EXPECT_TRUE(b.at(path) == bytes) << path << " differs";
  }
}

TEST_F(GeneratedDataset, ModelReprojectedWithSceneGtCoversMaskAndMatchesDepth) {
  const testing::PlyMesh mesh = testing::ReadAsciiPly(one_ / "models" / "obj_000001.ply");
  const testing::PlyMesh tagged = ModelWithTags(mesh);
  const nlohmann::json camera = testing::ReadJson(one_ / "camera.json");
  const int width = camera.at("width"), height = camera.at("height");
  int frames = 0;
  double worst_iou = 1.0;
  for (const char* scene_name : {"000000", "000001"}) {
    const fs::path scene = one_ / "train" / scene_name;
    const nlohmann::json cams = testing::ReadJson(scene / "scene_camera.json");
    const nlohmann::json gts = testing::ReadJson(scene / "scene_gt.json");
    for (const auto& [id, gt_list] : gts.items()) {
      const nlohmann::json& gt = gt_list.at(0);
      EXPECT_EQ(gt.at("obj_id"), 1);
      const nlohmann::json& cam = cams.at(id);
      const Eigen::Matrix3d K = testing::RowMajor3(cam.at("cam_K"));
      const Eigen::Matrix3d R = testing::RowMajor3(gt.at("cam_R_m2c"));
      const Eigen::Vector3d t = testing::Vec3(gt.at("cam_t_m2c"));
      const ModelView model = ViewModel(mesh, K, R, t, width, height);
      const ModelView surface = ViewModel(tagged, K, R, t, width, height);
      const int im = std::stoi(id);
      const cv::Mat mask = ReadPng(scene / "mask" / fmt::format("{:06d}_000000.png", im));
      const cv::Mat visib = ReadPng(scene / "mask_visib" / fmt::format("{:06d}_000000.png", im));
      const cv::Mat depth = ReadPng(scene / "depth" / fmt::format("{:06d}.png", im));
      ASSERT_EQ(depth.type(), CV_16UC1);
      // mask is the object's silhouette whatever hides it: the model covers it.
      const double iou = testing::MaskIoU(model.mask, mask);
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
  RecordProperty("worst_iou", std::to_string(worst_iou));
}

TEST_F(GeneratedDataset, GtInfoIsThePixelCountsOfTheMasks) {
  int occluded = 0;
  for (const char* scene_name : {"000000", "000001"}) {
    const fs::path scene = one_ / "train" / scene_name;
    const nlohmann::json infos = testing::ReadJson(scene / "scene_gt_info.json");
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

TEST_F(GeneratedDataset, DetectorOutcomeLabelsAreConsistent) {
  const nlohmann::json manifest = testing::ReadJson(one_ / "vfgrasp_dataset.json");
  const double max_t = manifest.at("outcome_thresholds").at("pose_max_translation_error_mm");
  int correct_poses = 0;
  for (const char* scene_name : {"000000", "000001"}) {
    const fs::path scene = one_ / "train" / scene_name;
    const nlohmann::json tags = testing::ReadJson(scene / "scene_tags.json");
    const nlohmann::json poses = testing::ReadJson(scene / "scene_pose.json");
    const nlohmann::json robot = testing::ReadJson(scene / "scene_robot.json");
    for (const auto& [id, pose] : poses.items()) {
      if (pose.at("outcome") == "correct") {
        ++correct_poses;
        EXPECT_LE(pose.at("translation_error_mm").get<double>(), max_t);
        EXPECT_TRUE(pose.at("available").get<bool>());
      }
      if (!pose.at("available").get<bool>()) {
        EXPECT_FALSE(pose.at("reason").is_null());
      }
      const nlohmann::json& frame = tags.at(id);
      EXPECT_EQ(frame.at("tags").size(), 8u);  // the prism's eight tags, every frame
      for (const auto& t : frame.at("tags")) {
        const int d = t.at("detection");
        if (d >= 0) {
          EXPECT_EQ(frame.at("detections").at(d).at("tag_id"), t.at("tag_id"));
        }
        if (!t.at("faces_camera").get<bool>()) {
          EXPECT_EQ(t.at("outcome"), "not_visible");
        }
      }
      const nlohmann::json& r = robot.at(id);
      EXPECT_EQ(r.at("fingertips").size(), 3u);
      EXPECT_FALSE(r.at("mode").get<std::string>().empty());
    }
  }
  EXPECT_GT(correct_poses, 0);
}

// One frame computed by hand: a camera 1 m in front of the prism's start position on the world's
// +x axis, looking back along -x with z up; image 0 is taken at t = 0, where the prism is at its
// Table 3 pose (R = I).
TEST(HandComputedFrame, PoseUnitsAndRowMajorLayout) {
  const fs::path dir = testing::FreshDir("dataset_hand");
  const cosim::Scenario fig4 =
      cosim::LoadScenario(testing::SourceRoot() / "experiments" / "fig4.yaml");
  const Eigen::Vector3d x0 = fig4.initial.object_position;
  const Eigen::Vector3d c = x0 + Eigen::Vector3d(1.0, 0.0, 0.0);
  const std::string body = fmt::format(
      "episodes: 1\nduration_s: 0.1\nset: [\"output.video=false\", \"occluders=[]\", "
      "\"camera.mount={{link: '', pose: {{position: [{}, {}, {}], look_at: [{}, {}, {}], "
      "up: [0, 0, 1]}}}}\"]\n",
      c.x(), c.y(), c.z(), x0.x(), x0.y(), x0.z());
  const fs::path file = testing::WriteDatasetFile(dir, "hand", body);
  app::DatasetOptions options;
  options.config = file;
  options.out = dir / "out";
  options.quiet = true;
  ASSERT_EQ(app::DatasetCommand(options), 0);
  const fs::path scene = dir / "out" / "train" / "000000";
  const nlohmann::json cam = testing::ReadJson(scene / "scene_camera.json").at("0");
  const nlohmann::json gt = testing::ReadJson(scene / "scene_gt.json").at("0").at(0);

  // Camera axes in the world: x = forward x up = +y, y = z x x = -z, z = forward = -x. The rows
  // of R_w2c are these axes.
  const std::vector<double> R_w2c = {0, 1, 0, 0, 0, -1, -1, 0, 0};
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(cam.at("cam_R_w2c").at(i).get<double>(), R_w2c[static_cast<std::size_t>(i)], 1e-12)
        << i;
    EXPECT_NEAR(gt.at("cam_R_m2c").at(i).get<double>(), R_w2c[static_cast<std::size_t>(i)], 1e-9)
        << i;  // R_m2c = R_w2c R_WO, R_WO = I
  }
  // t_w2c = -R_w2c c, in mm.
  const Eigen::Vector3d t_w2c(-1e3 * c.y(), 1e3 * c.z(), 1e3 * c.x());
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(cam.at("cam_t_w2c").at(i).get<double>(), t_w2c[i], 1e-9) << i;
  // The model frame's origin is the centre of the mesh's bounding box, b in the body frame:
  // t_m2c = R_w2c (x0 + b - c) = (b_y, -b_z, 1 - b_x), in mm.
  const model::RigidObjectModel prism = testing::PaperPrism();
  Eigen::Vector3d lo = prism.mesh.vertices.front(), hi = lo;
  for (const Eigen::Vector3d& v : prism.mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Eigen::Vector3d b = 0.5 * (lo + hi);
  const Eigen::Vector3d t_m2c(1e3 * b.y(), -1e3 * b.z(), 1e3 * (1.0 - b.x()));
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(gt.at("cam_t_m2c").at(i).get<double>(), t_m2c[i], 1e-6) << i;
  EXPECT_EQ(cam.at("cam_K"), nlohmann::json({700.0, 0.0, 319.5, 0.0, 700.0, 239.5, 0.0, 0.0, 1.0}));

  // The model in mm: its extents are the prism's in metres times 1000.
  const nlohmann::json info =
      testing::ReadJson(dir / "out" / "models" / "models_info.json").at("1");
  EXPECT_NEAR(info.at("size_x").get<double>(), 1e3 * (hi - lo).x(), 1e-3);
  EXPECT_NEAR(info.at("size_y").get<double>(), 1e3 * (hi - lo).y(), 1e-3);
  EXPECT_NEAR(info.at("size_z").get<double>(), 1e3 * (hi - lo).z(), 1e-3);
  // The depth PNG at the image centre: the ray along -x meets the prism's +x face. Read it
  // against the hand-computed distance from the mesh (the face plane through the vertices).
  const cv::Mat depth = ReadPng(scene / "depth" / "000000.png");
  const cv::Mat visib = ReadPng(scene / "mask_visib" / "000000_000000.png");
  const double scale = cam.at("depth_scale");
  const testing::PlyMesh mesh =
      ModelWithTags(testing::ReadAsciiPly(dir / "out" / "models" / "obj_000001.ply"));
  const ModelView model =
      ViewModel(mesh, testing::RowMajor3(cam.at("cam_K")), testing::RowMajor3(gt.at("cam_R_m2c")),
                testing::Vec3(gt.at("cam_t_m2c")), 640, 480);
  int compared = 0;
  for (int y = 200; y < 280; ++y)
    for (int x = 280; x < 360; ++x) {
      if (!visib.at<std::uint8_t>(y, x)) continue;
      EXPECT_NEAR(depth.at<std::uint16_t>(y, x) * scale, model.depth_mm.at<float>(y, x), 0.5);
      ++compared;
    }
  EXPECT_GT(compared, 100);
}

TEST(DatasetCommand, BadConfigIsRejectedAndWritesNothing) {
  const fs::path dir = testing::FreshDir("dataset_bad");
  const fs::path file = testing::WriteDatasetFile(dir, "bad", "episodes: 2\nrandomise: {}\n");
  app::DatasetOptions options;
  options.config = file;
  options.out = dir / "out";
  options.quiet = true;
  try {
    app::DatasetCommand(options);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "randomise");
    EXPECT_EQ(e.file(), file.string());
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().extension(), ".yaml") << entry.path() << " left behind";
  // An episode count of workers beyond what the command allows.
  const fs::path good = testing::WriteDatasetFile(dir, "good", "episodes: 1\nduration_s: 0.1\n");
  options.config = good;
  options.workers = 0;
  EXPECT_THROW(app::DatasetCommand(options), vfg::Error);
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace vfg::dataset
