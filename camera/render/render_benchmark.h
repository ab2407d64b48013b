#pragma once
// Rendering throughput of one scene through one camera, for `vfgrasp bench render`.

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "camera/camera_model.h"
#include "camera/render/renderer.h"
#include "camera/render/scene.h"

namespace vfg::cam {

/// Frames per second of one output mode.
struct RenderRate {
  double fps = 0.0;
  double mean_ms = 0.0;    ///< wall-clock time per frame
  double median_ms = 0.0;  ///< per-frame median (robust to other load on the machine)
  double best_ms = 0.0;    ///< fastest frame (close to the cost on an otherwise idle machine)
};

/// Result of BenchmarkRenderer.
struct RenderBenchmark {
  int width = 0;
  int height = 0;
  int frames = 0;             ///< frames timed per mode
  int triangles = 0;          ///< triangles drawn per frame (after culling and level of detail)
  RenderRate rgb;             ///< RenderOutputs::kRgb
  RenderRate rgb_depth_mask;  ///< RenderOutputs::kRgbDepthMask
  /// RenderOutputs::kRgb of each region asked for (regions of interest), in the order asked.
  std::vector<std::pair<cv::Rect, RenderRate>> regions;
  std::string gl;  ///< GL version / renderer strings
};

/// Renders `scene` from X_WC `frames` times in each mode (after a few untimed warm-up frames)
/// with a renderer made from `camera` and `options`, including readback and, if the camera has
/// distortion, the remap; then RGB in each of `regions`. Noise and motion blur are not included.
/// Throws vfg::Error for frames < 1 and whatever the renderer throws.
RenderBenchmark BenchmarkRenderer(const CameraConfig& camera, const Scene& scene,
                                  const Eigen::Isometry3d& X_WC, int frames,
                                  const std::vector<cv::Rect>& regions = {},
                                  const RendererOptions& options = {});

}  // namespace vfg::cam
