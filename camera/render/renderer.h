#pragma once
// Headless off-screen renderer of a Scene through a camera (OSMesa / llvmpipe, no X display):
// colour image, depth along the optical axis and instance mask, with the camera's lens
// distortion applied so that images follow OpenCV's model exactly, and motion blur by averaging
// sub-frames over the exposure.
//
// Conventions:
// - X_WC is the pose in the world of the camera frame C, which is OpenCV's (x right, y down,
//   z forward); the one place it meets OpenGL's conventions is camera/render/projection.h.
// - rgb is CV_8UC3 in B, G, R channel order (what cv::imwrite and cv::VideoWriter expect), row 0
//   at the top of the image, pixel (u, v) centred at integer coordinates as in OpenCV.
// - depth is CV_32FC1: the camera-frame z [m] of the surface seen at the pixel centre (not the
//   distance along the ray); 0 where no surface is seen. With lens distortion it is still the z
//   of the surface seen through that (distorted) pixel.
// - mask is CV_16UC1: the instance id of the surface seen at the pixel centre, 0 for background.
//   Tags carry the id of the object they are printed on.
// - Sampling: no multisampling; each pixel shows what the ray through its centre hits, so
//   geometry edges are aliased (tag textures are filtered). With lens distortion, colour is
//   resampled bilinearly and depth and mask nearest-neighbour, so depth/mask edges may sit up to
//   half a pixel from where they would be without the resampling.
// - Threads: a renderer owns an OSMesa context that is current on the calling thread only while
//   one of its calls runs (and on none between calls). So any thread may create a renderer, use
//   it and destroy it, and a renderer may pass from thread to thread (created on one, used on a
//   second, destroyed on a third), as long as one renderer is used by one thread at a time (a
//   second thread entering a call meanwhile gets a vfg::Error). Renderers on different threads
//   may be called at the same time; their OpenGL work runs one at a time under a process-wide
//   lock (Mesa 22.3's llvmpipe is not safe with contexts drawing on several threads at once, and
//   rasterises every context on one shared rasteriser anyway), the rest of a caller's work
//   (physics, detection, image writing) runs in parallel. A renderer leaves no OSMesa context
//   current on the calling thread when a call returns, so a caller's own OSMesa context must be
//   made current again after it. (Why: camera/render/gl_resources.h; tested by
//   tests/camera/render/renderer_threads_test.cc.)

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "camera/camera_model.h"
#include "camera/render/scene.h"

namespace vfg::cam {

/// Which images a render produces.
enum class RenderOutputs {
  kRgb,           ///< colour only (fastest)
  kRgbDepthMask,  ///< colour, depth and instance mask, from the same rasterisation
};

/// One rendered frame. Render() writes into these buffers in place, reallocating only when the
/// size or type changes, so clone() an image that must outlive the next render.
struct RenderedFrame {
  cv::Mat rgb;    ///< CV_8UC3, B G R
  cv::Mat depth;  ///< CV_32FC1, camera-frame z [m], 0 = no surface (empty for kRgb)
  cv::Mat mask;   ///< CV_16UC1, instance ids, 0 = background (empty for kRgb)
  /// The part of the camera's image the images hold, in its pixel coordinates: the whole image
  /// (0, 0, width, height), or the region a render was asked for (the images are then that
  /// region's size, and pixel (u, v) of the camera's image is (u - region.x, v - region.y)).
  cv::Rect region;

  /// True if the images are the whole camera image of `k`.
  bool IsWhole(const Intrinsics& k) const { return region == cv::Rect(0, 0, k.width, k.height); }
};

/// Renderer settings that are not part of the camera model.
struct RendererOptions {
  /// llvmpipe rasteriser threads (LP_NUM_THREADS). Mesa reads it once per process, when the
  /// first context is created, so every renderer of a process must agree (a different value
  /// later throws). >= 0 sets it with setenv (0 renders on the calling thread), overriding the
  /// environment; -1 leaves the environment (or llvmpipe's one-per-CPU default) alone. Create
  /// the first renderer before starting threads that read the environment. Default 2: one per
  /// core of the project's 2-core machines, where 1 thread was 1.5x slower and 3-4 no better;
  /// the camera renders while physics waits for it, so it may use every core.
  int lp_num_threads = 2;
  /// Spheres are ray-cast per pixel on a camera-facing quad (exact silhouette, normal and depth,
  /// two triangles each) unless this is false or the sphere is too near the camera for its quad.
  bool ray_cast_spheres = true;
  /// Cylinders (and spheres that are not ray-cast) are drawn from unit tessellations built once
  /// per renderer at several levels of detail; each shape uses the coarsest whose facets stay
  /// within both tolerances of the true surface (inward error, at the shape's nearest distance
  /// from the camera). Shapes outside the view are not drawn.
  double max_facet_error_px = 0.25;  ///< [pixels]
  double max_facet_error_m = 0.001;  ///< [m]
  /// Texels per tag cell of the tag textures (upsampled from the 10 x 10 pattern, mipmapped), so
  /// that edges stay crisp when a tag is large on screen and filtered when it is small.
  int tag_texels_per_cell = 32;
  /// Anisotropic filtering of tag textures for oblique tags (1 = off).
  float tag_max_anisotropy = 8.0f;
  /// Side of the key light's shadow map [texels] when a scene asks for shadows (Scene::shadows):
  /// the map spans the shapes' bounding spheres across the light, so a shadow's edge is placed to
  /// within that span / shadow_map_px.
  int shadow_map_px = 1024;
  /// OpenGL core-profile version requested from OSMesa (the shaders need 3.3).
  int gl_major = 3;
  int gl_minor = 3;

  /// Throws vfg::Error for values outside their ranges.
  void Validate() const;
};

/// Renders scenes through one camera. Not copyable; movable (a moved-from renderer throws).
class Renderer {
 public:
  /// Sets up an off-screen context for `camera` (intrinsics, distortion, near/far clip; mount,
  /// timing and realism belong to the caller). Throws vfg::Error if OSMesa cannot give a context,
  /// or if the camera is invalid or larger than this OpenGL can render.
  explicit Renderer(const CameraConfig& camera, const RendererOptions& options = {});
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders `scene` seen by a camera at X_WC into `frame`. Throws vfg::Error for an invalid
  /// scene or pose. Meshes are uploaded the first time they are seen and reused while the scene
  /// still holds them; primitive shapes cost only their pose.
  ///
  /// `region` (a rectangle of the camera's image, inside it) renders only that part: the images
  /// come out that size and their pixels are exactly the whole render's pixels there (same
  /// projection, rasterisation limited to the region by the scissor test, shapes whose bounds
  /// lie outside the region's view not drawn, only the region read back). Only for cameras
  /// without lens distortion (the remap mixes pixels across the region's border); throws
  /// vfg::Error otherwise or for a region that is empty or not inside the image.
  void Render(const Scene& scene, const Eigen::Isometry3d& X_WC, RenderOutputs outputs,
              RenderedFrame* frame, const std::optional<cv::Rect>& region = std::nullopt);
  /// Convenience form that returns a new frame.
  RenderedFrame Render(const Scene& scene, const Eigen::Isometry3d& X_WC,
                       RenderOutputs outputs = RenderOutputs::kRgb);

  /// Motion blur: renders scenes[i] from X_WC[i] (the physics states at sub-times inside the
  /// exposure, see ExposureSubframeTimes) and averages their colour images, then applies lens
  /// distortion once. Depth and mask, when asked for, come from the middle sub-frame (index
  /// n / 2). One scene gives the same frame as Render. Throws vfg::Error if the spans are empty
  /// or differ in length. `region` as for Render.
  void RenderExposure(std::span<const Scene> scenes, std::span<const Eigen::Isometry3d> X_WC,
                      RenderOutputs outputs, RenderedFrame* frame,
                      const std::optional<cv::Rect>& region = std::nullopt);

  /// Intrinsics of the output images (the camera's).
  const Intrinsics& intrinsics() const;
  /// Intrinsics of the pinhole image actually rasterised: the camera's without distortion, a
  /// larger covering image with it.
  const Intrinsics& render_intrinsics() const;
  /// OpenGL version and renderer strings of the context.
  const std::string& gl_description() const;
  /// Number of meshes whose geometry is currently uploaded (primitives not counted).
  int cached_mesh_count() const;
  /// Triangles submitted for the last scene drawn (after view culling and level of detail).
  int last_triangle_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Impl& impl() const;
};

/// Sub-frame times for motion blur over an exposure that starts at the capture time:
/// t_capture + round((k + 0.5) * exposure / n) for k = 0 .. n-1 [us] (n = 1: the mid-exposure
/// time). The caller renders the physics state nearest each time.
std::vector<TimeUs> ExposureSubframeTimes(TimeUs t_capture_us, TimeUs exposure_us, int subframes);

}  // namespace vfg::cam
