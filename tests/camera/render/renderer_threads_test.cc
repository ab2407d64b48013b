// The renderer's threading contract (camera/render/renderer.h, "Threads"): renderers created,
// used and destroyed on several threads of one process, concurrently and handed from thread to
// thread, many rounds, every frame equal to the one rendered on the main thread.

#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "camera/render/renderer.h"
#include "render_test_support.h"

namespace vfg::cam {
namespace {

using test::Flat;
using test::Pose;
using test::TestCamera;

constexpr int kRounds = 20;

// A small scene with every kind of draw: box, ray-cast sphere, tessellated cylinder, a tag and
// a mesh (the unit box as a mesh), with distinct instance ids.
Scene StressScene() {
  Scene scene;
  scene.shapes.push_back(
      SceneShape::Box({0.1, 0.05, 0.05}, Pose({0.0, 0.0, 0.0}), Flat({0.8f, 0.2f, 0.2f}), 1));
  scene.shapes.push_back(SceneShape::Sphere(0.06, Pose({0.2, 0.1, 0.05}), Material{}, 2));
  scene.shapes.push_back(SceneShape::Cylinder(0.03, 0.2, Pose({-0.2, 0.1, 0.0}), Material{}, 3));
  scene.shapes.push_back(SceneShape::MeshShape(std::make_shared<const Mesh>(UnitBoxMesh()),
                                               Pose({0.0, -0.15, 0.0}), Material{}, 4));
  // Eight tags (each renderer makes its textures on first use, mipmaps included).
  for (int id = 0; id < 8; ++id) {
    SceneTag tag;
    tag.tag_id = id;
    tag.size_m = 0.04;
    tag.X_WT = Pose({-0.21 + 0.06 * id, 0.0, -0.051}, Eigen::Matrix3d::Identity());
    tag.instance_id = 1;
    scene.tags.push_back(tag);
  }
  return scene;
}

CameraConfig StressCamera() { return TestCamera(320, 240, 300.0, 300.0, 159.5, 119.5); }

Eigen::Isometry3d StressView() { return LookAt({0.3, 0.2, -0.9}, {0.0, 0.0, 0.0}, {0, -1, 0}); }

bool SameImage(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

// The three images of a frame equal the reference's.
bool SameFrame(const RenderedFrame& a, const RenderedFrame& b) {
  return SameImage(a.rgb, b.rgb) && SameImage(a.depth, b.depth) && SameImage(a.mask, b.mask);
}

class RendererThreads : public ::testing::Test {
 protected:
  void SetUp() override {
    Renderer renderer(StressCamera());
    reference_ = renderer.Render(scene_, StressView(), RenderOutputs::kRgbDepthMask);
    ASSERT_GT(cv::countNonZero(reference_.mask), 500);
  }

  // Renders the scene twice with `r`, and once as a three-sub-frame exposure, and counts frames
  // that differ from the reference.
  void RenderAndCompare(Renderer* r) {
    for (int i = 0; i < 2; ++i) {
      RenderedFrame frame;
      r->Render(scene_, StressView(), RenderOutputs::kRgbDepthMask, &frame);
      if (!SameFrame(frame, reference_)) ++mismatches_;
    }
    const std::vector<Scene> scenes(3, scene_);
    const std::vector<Eigen::Isometry3d> views(3, StressView());
    RenderedFrame frame;
    r->RenderExposure(scenes, views, RenderOutputs::kRgbDepthMask, &frame);
    if (!SameFrame(frame, reference_)) ++mismatches_;
  }

  Scene scene_ = StressScene();
  RenderedFrame reference_;
  std::atomic<int> mismatches_{0};
};

TEST_F(RendererThreads, ConcurrentRenderersOnSeveralThreadsForManyRounds) {
  // A renderer of the main thread stays alive (and current there) throughout.
  Renderer main_renderer(StressCamera());
  for (int round = 0; round < kRounds; ++round) {
    std::vector<std::thread> threads;
    for (int t = 0; t < 2; ++t)
      threads.emplace_back([&] {
        Renderer a(StressCamera());
        Renderer b(StressCamera());  // two contexts on one thread, used in turn
        RenderAndCompare(&a);
        RenderAndCompare(&b);
      });
    RenderAndCompare(&main_renderer);
    for (std::thread& t : threads) t.join();
  }
  EXPECT_EQ(mismatches_.load(), 0);
}

TEST_F(RendererThreads, RendererHandedFromThreadToThread) {
  // Created on one thread, used on a second, destroyed on a third (and on the main thread).
  for (int round = 0; round < kRounds; ++round) {
    std::optional<Renderer> r;
    std::thread([&] { r.emplace(StressCamera()); }).join();
    std::thread([&] { RenderAndCompare(&*r); }).join();
    RenderAndCompare(&*r);
    if (round % 2 == 0)
      std::thread([&] { r.reset(); }).join();
    else
      r.reset();
    // A new renderer on the main thread after the old one died elsewhere.
    Renderer fresh(StressCamera());
    RenderAndCompare(&fresh);
  }
  EXPECT_EQ(mismatches_.load(), 0);
}

TEST_F(RendererThreads, ThreadsCreateAndDestroyInSequenceWhileOthersRender) {
  // One long-lived renderer per worker renders while short-lived ones come and go beside it.
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&] {
      Renderer lasting(StressCamera());
      for (int round = 0; round < kRounds; ++round) {
        {
          Renderer brief(StressCamera());
          RenderAndCompare(&brief);
        }
        RenderAndCompare(&lasting);
      }
    });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(mismatches_.load(), 0);
}

}  // namespace
}  // namespace vfg::cam
