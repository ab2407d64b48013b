// Tags on the object's mesh at scenario load: `tags: auto` on the paper's prism against the
// hand-written layout, a layout off the mesh refused, auto tags found by the detector, and
// `tags: none` (a bare object, the loop on the oracle; the apriltag estimator refused).

#include "cosim/object_tags.h"

#include <gtest/gtest.h>

#include <set>

#include "camera/tag_surface_check.h"
#include "camera/vision/tag_detector.h"
#include "cosim/camera_view.h"
#include "cosim/episode.h"
#include "cosim/scenario.h"
#include "support/paper_fixture.h"

namespace vfg::cosim {
namespace {

namespace fs = std::filesystem;

const fs::path kFig4 = testing::SourceRoot() / "experiments" / "fig4.yaml";

TEST(ObjectTags, AutoTagsOnThePrismLieOnTheHandWrittenLayoutsFaces) {
  const ObjectSurface prism = LoadObjectSurface(testing::Asset("prism.urdf"));
  ASSERT_EQ(prism.regions.size(), 5u);  // three sides, two end caps
  const cam::TagLayout hand = cam::LoadTagLayout(testing::Asset("prism_tags.yaml"));
  EXPECT_TRUE(cam::TagSurfaceProblems(hand, prism.mesh, prism.regions).empty());
  cam::AutoTagOptions o;
  o.max_size_m = 0.1;
  o.per_face = 2;
  const cam::TagLayout placed = cam::PlaceTags(prism.regions, o);
  ASSERT_EQ(placed.faces.size(), 5u);
  EXPECT_EQ(placed.tags.size(), 8u);  // as the hand-written layout: 2 per side, 1 per cap
  for (const cam::TagPlacement& tag : placed.tags) {
    const cam::ObjectFace& face = *placed.FindFace(tag.face);
    const cam::ObjectFace* same = nullptr;
    for (const cam::ObjectFace& f : hand.faces)
      if (f.normal.dot(face.normal) > 1 - 1e-9) same = &f;
    ASSERT_NE(same, nullptr) << tag.face;
    EXPECT_NEAR((face.origin - same->origin).dot(same->normal), 0.0, 1e-8) << tag.face;
    // The tag with its quiet zone lies inside the hand-written face's outline.
    const double h = 0.5 * tag.size_m * 1.25;
    for (const Eigen::Vector3d& c : {Eigen::Vector3d(-h, -h, 0), Eigen::Vector3d(h, -h, 0),
                                     Eigen::Vector3d(h, h, 0), Eigen::Vector3d(-h, h, 0)}) {
      const Eigen::Vector3d d = tag.X_OT * c - same->origin;
      EXPECT_TRUE(same->Contains({d.dot(same->u_axis), d.dot(same->v_axis())}, 1e-6)) << tag.id;
    }
    // At least as large as the hand-written tags of that face (0.1 on the sides, 0.07 on caps).
    const cam::TagPlacement* hand_tag = nullptr;
    for (const cam::TagPlacement& t : hand.tags)
      if (t.face == same->name) hand_tag = &t;
    ASSERT_NE(hand_tag, nullptr);
    EXPECT_GE(tag.size_m, hand_tag->size_m - 1e-12) << tag.id;
  }
}

// fig4 with its tag layout replaced by `layout` (a file in `dir`).
std::string LoadError(const fs::path& dir, const std::string& layout) {
  const fs::path file = testing::WriteFile(dir / "tags.yaml", layout);
  try {
    LoadScenario(kFig4, std::vector<std::string>{"camera.tags=" + file.string()});
  } catch (const vfg::Error& e) {
    return e.what();
  }
  return "";
}

TEST(ObjectTags, ALayoutOffTheMeshIsRefusedAtLoad) {
  const fs::path dir = testing::FreshDir("object_tags_off");
  std::string text = testing::ReadFile(testing::Asset("prism_tags.yaml"));
  EXPECT_EQ(LoadError(dir, text), "");  // the shipped layout lies on the prism
  // Every face 10 cm along -z: the tags float beside the prism.
  const fs::path shifted_file = dir / "tags.yaml";
  for (std::size_t at = 0; (at = text.find("origin: [", at)) != std::string::npos;) {
    const std::size_t end = text.find(']', at);
    std::string inside = text.substr(at + 9, end - at - 9);
    const std::size_t last = inside.rfind(',');
    const double z = std::stod(inside.substr(last + 1)) - 0.1;
    text.replace(at + 9, end - at - 9, inside.substr(0, last + 1) + " " + std::to_string(z));
    at = text.find(']', at);
  }
  const std::string error = LoadError(dir, text);
  EXPECT_EQ(error.rfind(shifted_file.string() + ": tag 0: off the mesh surface", 0), 0u) << error;
  EXPECT_NE(error.find("mm from the mesh"), std::string::npos) << error;
  fs::remove_all(dir);
}

TEST(ObjectTags, AutoTagsOfThePrismAreFoundByTheDetectorInTheRenderedImage) {
  const Scenario s = LoadScenario(
      kFig4, std::vector<std::string>{"camera.tags={auto: {max_size_m: 0.1, per_face: 2}}"});
  ASSERT_TRUE(s.main_camera().auto_tags);
  const cam::TagLayout& layout = s.main_camera().tags;
  EXPECT_EQ(layout.tags.size(), 8u);
  Episode episode(s);
  episode.Reset();
  cam::Renderer renderer(s.main_camera().camera);
  const RenderedView view = RenderEpisodeView(episode, renderer);
  cam::TagDetector detector(cam::DetectorConfig{});
  std::vector<cam::TagDetection> found;
  ASSERT_TRUE(detector.Detect(view.frame.rgb, &found).ok);
  std::set<int> seen, expected;
  for (const cam::TagVisibility& v : view.tags)
    if (v.faces_camera && v.visible_fraction > 0.99 && v.area_px > 400) expected.insert(v.id);
  for (const cam::TagDetection& d : found) {
    EXPECT_NE(layout.FindTag(d.id), nullptr) << d.id;
    seen.insert(d.id);
  }
  EXPECT_GE(expected.size(), 1u);  // with main's renderer, one auto tag is in clear view at t = 0
  for (int id : expected) EXPECT_TRUE(seen.count(id)) << "tag " << id << " is in clear view";
}

TEST(ObjectTags, AutoOptionsAreCheckedAndANoFitIsNamedAtItsKey) {
  const auto error = [](const std::string& tags) {
    try {
      LoadScenario(kFig4, std::vector<std::string>{"camera.tags=" + tags});
    } catch (const vfg::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("auto"), "");
  EXPECT_NE(error("{auto: {size_m: 0.05, max_size_m: 0.1}}").find("not both"), std::string::npos);
  EXPECT_NE(error("{auto: {margin: 0.1}}").find("margin"), std::string::npos);
  const std::string none = error("{auto: {size_m: 0.5}}");
  EXPECT_NE(none.find("camera.tags"), std::string::npos) << none;
  EXPECT_NE(none.find("no flat region of the mesh holds a tag of 0.5 m"), std::string::npos)
      << none;
}

// The detector's tags in the first image of fig4 with `overrides`.
std::size_t TagsFoundAtStart(const std::vector<std::string>& overrides) {
  const Scenario s = LoadScenario(kFig4, overrides);
  Episode episode(s);
  episode.Reset();
  cam::Renderer renderer(s.main_camera().camera);
  const RenderedView view = RenderEpisodeView(episode, renderer);
  cam::TagDetector detector(cam::DetectorConfig{});
  std::vector<cam::TagDetection> found;
  EXPECT_TRUE(detector.Detect(view.frame.rgb, &found).ok);
  EXPECT_EQ(view.tags.size(), s.main_camera().tags.tags.size());
  return found.size();
}

TEST(ObjectTags, TagsNoneRendersTheObjectBareAndTheLoopRunsOnTheOracle) {
  const std::vector<std::string> bare = {"camera.tags=none", "estimation.estimator=oracle"};
  const Scenario s = LoadScenario(kFig4, bare);
  EXPECT_TRUE(s.main_camera().no_tags);
  EXPECT_TRUE(s.main_camera().tags.tags.empty());
  EXPECT_EQ(TagsFoundAtStart(bare), 0u);
  EXPECT_GE(TagsFoundAtStart({"estimation.estimator=oracle"}), 2u);  // the same view, tagged
  Scenario shortened = s;
  shortened.duration_s = 1.0;
  Episode episode(shortened);
  const EpisodeSummary summary = episode.Run();
  ASSERT_EQ(summary.status, RunStatus::kOk) << summary.status_detail;
  EXPECT_GT(summary.camera_frames, 20);
  EXPECT_GT(summary.valid_frames, 0.9 * summary.camera_frames);  // the oracle needs no tags
}

TEST(ObjectTags, TagsNoneWithTheAprilTagEstimatorIsRefusedAtLoadNamingTheKey) {
  std::string error;
  try {
    LoadScenario(kFig4, std::vector<std::string>{"camera.tags=none"});
  } catch (const vfg::Error& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("key 'camera.tags'"), std::string::npos) << error;
  EXPECT_NE(error.find("estimation.estimator 'apriltag'"), std::string::npos) << error;
  EXPECT_NE(error.find("oracle"), std::string::npos) << error;
  EXPECT_NO_THROW(LoadScenario(
      kFig4, std::vector<std::string>{"camera.tags=none", "estimation.estimator=oracle"}));
}

}  // namespace
}  // namespace vfg::cosim
