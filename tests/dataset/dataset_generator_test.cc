// Whole datasets, generated and then read back as a BOP user would: the PLY model reprojected
// with scene_gt and cam_K against mask and depth, the gt_info counts against the mask PNGs, one
// frame's pose and units computed by hand, byte-identical output for one seed with 1 and 2
// workers, the vfgrasp labels' consistency, and bad input through the command.

#include "dataset/dataset_generator.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <map>

#include "app/dataset_command.h"
#include "camera/tag_family.h"
#include "camera/tag_layout.h"
#include "core/error.h"
#include "cosim/scenario.h"
#include "dataset/bop_checks.h"
#include "dataset/dataset_config.h"
#include "dataset_test_support.h"

namespace vfg::dataset {
namespace {

namespace fs = std::filesystem;
using testing::bop_checks_detail::ModelView;
using testing::bop_checks_detail::ModelWithTags;
using testing::bop_checks_detail::ReadPng;
using testing::bop_checks_detail::ViewModel;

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

TEST_F(GeneratedDataset, HasTheBopLayout) { testing::ExpectBopLayout(one_); }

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
  testing::ExpectModelCoversMasksAndMatchesDepth(one_);
}

TEST_F(GeneratedDataset, GtInfoIsThePixelCountsOfTheMasks) {
  testing::ExpectGtInfoIsThePixelCountsOfTheMasks(one_);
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

// The same randomised dataset by one process, by two shards into one folder (the second shard
// first, a killed writer's half scene waiting), and by two shards into two folders merged.
TEST(ShardedDataset, ShardsInOneFolderOrMergedAreByteIdenticalAndAnotherFileIsRefused) {
  const fs::path dir = testing::FreshDir(fmt::format("dataset_sharded_{}", ::getpid()));
  const DatasetConfig config = LoadDatasetConfig(
      testing::WriteDatasetFile(dir, "randomised", testing::SmallRandomisedBody(1.0)));
  GenerateOptions options;
  options.version = "test";
  GenerateDataset(config, dir / "whole", options);
  options.shard = {1, 2};
  EXPECT_FALSE(GenerateDataset(config, dir / "shared", options).complete);
  EXPECT_TRUE(fs::exists(dir / "shared" / kPlanFile));
  EXPECT_FALSE(fs::exists(dir / "shared" / kManifestFile));
  fs::create_directories(dir / "shared" / "train" / ".000000.partial" / "rgb");
  options.shard = {0, 2};
  const GenerationSummary last = GenerateDataset(config, dir / "shared", options);
  EXPECT_TRUE(last.complete);
  EXPECT_EQ(last.episodes.size(), 1u);
  GenerateDataset(config, dir / "s0", options);
  options.shard = {1, 2};
  GenerateDataset(config, dir / "s1", options);
  EXPECT_TRUE(MergeDatasetFolders({dir / "s0", dir / "s1"}, dir / "merged").complete);

  const auto whole = testing::ReadTree(dir / "whole");
  for (const char* other : {"shared", "merged"}) {
    const auto tree = testing::ReadTree(dir / other);
    ASSERT_EQ(whole.size(), tree.size()) << other;  // the half scene and the plan are gone
    for (const auto& [path, bytes] : whole) {
      ASSERT_TRUE(tree.count(path)) << other << "/" << path;
      EXPECT_TRUE(tree.at(path) == bytes) << other << "/" << path << " differs";
    }
  }

  // A shard whose scene does not read whole (a truncated scene_gt.json) is refused with the file
  // named, and nothing is merged.
  fs::copy(dir / "s1", dir / "s1_bad", fs::copy_options::recursive);
  const fs::path gt =
      SceneDir(dir / "s1_bad", ReadDatasetPlan(dir / "s1_bad"), 1) / "scene_gt.json";
  std::ofstream(gt, std::ios::trunc) << "{";
  try {
    MergeDatasetFolders({dir / "s0", dir / "s1_bad"}, dir / "merged_bad");
    ADD_FAILURE() << "a shard with a truncated scene_gt.json was merged";
  } catch (const vfg::Error& e) {
    EXPECT_NE(std::string(e.what()).find(gt.string() + ": not valid JSON"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "merged_bad"));

  // A shard of another dataset file is refused and changes nothing.
  const DatasetConfig other = LoadDatasetConfig(testing::WriteDatasetFile(
      dir, "other", testing::SmallRandomisedBody(1.0) + "first_scene_id: 5\n"));
  options.shard = {0, 2};
  const auto before = testing::ReadTree(dir / "s0");
  try {
    GenerateDataset(other, dir / "s0", options);
    ADD_FAILURE() << "a folder of another dataset file was accepted";
  } catch (const vfg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("dataset.yaml differs"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(testing::ReadTree(dir / "s0") == before);
  fs::remove_all(dir);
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

// A rig's cameras all go into the episode's scene (images in the order they complete), each
// image labelled as a one-camera dataset's: the BOP checks hold on every image, the object's
// world pose is the same in every camera at one capture time, and the record-only overview
// camera's frames say not_estimated.
TEST(RigDataset, EveryCameraOfTheRigIsWrittenAndLabelled) {
  const fs::path dir = testing::FreshDir("dataset_rig");
  const fs::path file = testing::WriteDatasetFile(
      dir, "rig",
      "episodes: 1\nduration_s: 1.0\nsave_every_k_frames: 3\n"
      "set: [\"output.video=false\", \"cameras=../assets/rigs/two_overview.yaml\"]\n"
      "randomize:\n  light: {direction_deg: 20}\n");
  const DatasetConfig config = LoadDatasetConfig(file);
  ASSERT_EQ(config.base.cameras.size(), 3u);
  const fs::path out = dir / "out";
  GenerateOptions options;
  options.version = "test";
  GenerateDataset(config, out, options);
  testing::ExpectBopLayout(out);
  testing::ExpectModelCoversMasksAndMatchesDepth(out);
  testing::ExpectGtInfoIsThePixelCountsOfTheMasks(out);
  const fs::path scene = out / "train" / "000000";
  const nlohmann::json robot = testing::ReadJson(scene / "scene_robot.json");
  const nlohmann::json cams = testing::ReadJson(scene / "scene_camera.json");
  const nlohmann::json gt = testing::ReadJson(scene / "scene_gt.json");
  const nlohmann::json pose = testing::ReadJson(scene / "scene_pose.json");
  std::map<std::string, int> per_camera;
  std::map<double, std::vector<Eigen::Vector3d>> world_position;  // by capture time
  for (const auto& [id, r] : robot.items()) {
    const std::string camera = r.at("camera");
    ++per_camera[camera];
    const Eigen::Matrix3d R_CW = testing::RowMajor3(cams.at(id).at("cam_R_w2c"));
    const Eigen::Vector3d t_CW = testing::Vec3(cams.at(id).at("cam_t_w2c"));
    const Eigen::Vector3d t_CM = testing::Vec3(gt.at(id).at(0).at("cam_t_m2c"));
    world_position[r.at("t_capture_s").get<double>()].push_back(R_CW.transpose() * (t_CM - t_CW));
    if (camera == "overview") {
      EXPECT_EQ(pose.at(id).at("outcome"), "not_estimated") << id;
    }
  }
  ASSERT_EQ(per_camera.size(), 3u);
  EXPECT_GE(per_camera["front"], 3);
  EXPECT_EQ(per_camera["side"], per_camera["front"]);
  EXPECT_EQ(per_camera["overview"], per_camera["front"]);
  for (const auto& [t, positions] : world_position) {
    ASSERT_EQ(positions.size(), 3u) << t;
    for (const Eigen::Vector3d& p : positions) EXPECT_LT((p - positions[0]).norm(), 1e-3) << t;
  }
  EXPECT_EQ(testing::ReadJson(scene / "scene_episode.json").at("cameras"),
            (std::vector<std::string>{"front", "side", "overview"}));
  // Randomising the camera: section cannot apply to a rig.
  const fs::path moved = testing::WriteDatasetFile(
      dir, "moved",
      "episodes: 1\nset: [\"cameras=../assets/rigs/two.yaml\"]\n"
      "randomize:\n  camera: {position_offset_m: [0.01, 0.01, 0.01], rotation_deg: 1}\n");
  try {
    LoadDatasetConfig(moved);
    ADD_FAILURE() << "a rig with randomize.camera was accepted";
  } catch (const vfg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("randomize.camera"), std::string::npos) << e.what();
  }
}

// Issue 24: experiments/dataset.yaml with 4 episodes of 4 s, every frame saved, never returned
// from episode 1: at frame 105 a tag seen 89.75 deg from frontal sent llvmpipe's anisotropic
// sampler into a loop of ~2e10 texel reads (camera/render/renderer.cc, at
// kMinVanishingLineDistancePx). That episode exactly (the shipped file with those three values:
// same seed, same randomisation draw; shard 1/4 runs only it) now writes every frame.
TEST(DatasetHang, TheEpisodeThatNeverEndedWritesEveryFrame) {
  const fs::path dir = testing::FreshDir("dataset_hang");
  std::string text = testing::ReadFile(testing::SourceRoot() / "experiments" / "dataset.yaml");
  const auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << "experiments/dataset.yaml has no '" << from << "'";
    text.replace(at, from.size(), to);
  };
  replace("base_scenario: fig4.yaml",
          "base_scenario: " + (testing::SourceRoot() / "experiments" / "fig4.yaml").string());
  replace("episodes: 24", "episodes: 4");
  replace("duration_s: 8.0", "duration_s: 4.0");
  replace("save_every_k_frames: 2", "save_every_k_frames: 1");
  const DatasetConfig config = LoadDatasetConfig(testing::WriteFile(dir / "hang.yaml", text));
  GenerateOptions options;
  options.version = "test";
  options.shard = {1, 4};
  const GenerationSummary summary = GenerateDataset(config, dir / "out", options);
  ASSERT_EQ(summary.episodes.size(), 1u);
  const EpisodeResult& episode = summary.episodes[0];
  EXPECT_EQ(episode.episode, 1);
  EXPECT_GE(episode.summary.camera_frames, 120);  // 4 s at 30 fps; it stopped after frame 104
  EXPECT_EQ(episode.frames, episode.summary.camera_frames);
  EXPECT_TRUE(fs::exists(dir / "out" / "train" / "000001" / "rgb" / "000105.png"));
  if (::testing::Test::HasFailure())
    ADD_FAILURE() << "kept " << dir;
  else
    fs::remove_all(dir);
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
