#include "camera/render/render_benchmark.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <vector>

#include "core/error.h"

namespace vfg::cam {
namespace {

constexpr int kWarmupFrames = 5;

RenderRate TimeMode(Renderer* renderer, const Scene& scene, const Eigen::Isometry3d& X_WC,
                    RenderOutputs outputs, int frames,
                    const std::optional<cv::Rect>& region = std::nullopt) {
  using Clock = std::chrono::steady_clock;
  RenderedFrame frame;
  for (int i = 0; i < kWarmupFrames; ++i) renderer->Render(scene, X_WC, outputs, &frame, region);
  std::vector<double> ms(static_cast<std::size_t>(frames));
  const Clock::time_point start = Clock::now();
  for (int i = 0; i < frames; ++i) {
    const Clock::time_point t0 = Clock::now();
    renderer->Render(scene, X_WC, outputs, &frame, region);
    ms[static_cast<std::size_t>(i)] =
        std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  }
  const double total_s = std::chrono::duration<double>(Clock::now() - start).count();
  RenderRate rate;
  rate.fps = frames / total_s;
  rate.mean_ms = 1e3 * total_s / frames;
  rate.best_ms = *std::min_element(ms.begin(), ms.end());
  std::nth_element(ms.begin(), ms.begin() + frames / 2, ms.end());
  rate.median_ms = ms[static_cast<std::size_t>(frames / 2)];
  return rate;
}

}  // namespace

RenderBenchmark BenchmarkRenderer(const CameraConfig& camera, const Scene& scene,
                                  const Eigen::Isometry3d& X_WC, int frames,
                                  const std::vector<cv::Rect>& regions,
                                  const RendererOptions& options) {
  if (frames < 1)
    throw vfg::Error(fmt::format("render benchmark: frames must be >= 1, got {}", frames));
  Renderer renderer(camera, options);
  RenderBenchmark result;
  result.width = camera.intrinsics.width;
  result.height = camera.intrinsics.height;
  result.frames = frames;
  result.gl = renderer.gl_description();
  result.rgb = TimeMode(&renderer, scene, X_WC, RenderOutputs::kRgb, frames);
  result.triangles = renderer.last_triangle_count();
  result.rgb_depth_mask = TimeMode(&renderer, scene, X_WC, RenderOutputs::kRgbDepthMask, frames);
  for (const cv::Rect& region : regions)
    result.regions.emplace_back(
        region, TimeMode(&renderer, scene, X_WC, RenderOutputs::kRgb, frames, region));
  return result;
}

}  // namespace vfg::cam
