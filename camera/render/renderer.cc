#include "camera/render/renderer.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "camera/render/gl_resources.h"
#include "camera/render/lens_distortion.h"
#include "camera/render/mesh.h"
#include "camera/render/projection.h"
#include "camera/render/shaders.h"
#include "camera/tag_family.h"
#include "core/error.h"

namespace vfg::cam {
namespace {

// Vertex attribute locations shared with shaders.cc.
constexpr GLuint kPositionAttribute = 0;
constexpr GLuint kNormalAttribute = 1;
constexpr GLuint kUvAttribute = 2;

// Framebuffer colour attachments: colour, camera-frame z, instance id.
constexpr std::array<GLenum, 3> kDrawBuffers = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1,
                                                GL_COLOR_ATTACHMENT2};

// A mesh in GPU memory: one vertex buffer (positions, normals, optional uvs, one after another),
// one index buffer, and the vertex array that binds them.
struct GpuGeometry {
  gl::Object vertex_array;
  gl::Object vertices;
  gl::Object indices;
  GLsizei index_count = 0;
};

GpuGeometry Upload(const Mesh& mesh, const std::vector<Eigen::Vector2f>* uvs) {
  mesh.Validate();
  const std::size_t n = mesh.positions.size();
  const std::size_t position_bytes = n * sizeof(Eigen::Vector3f);
  const std::size_t uv_bytes = uvs ? n * sizeof(Eigen::Vector2f) : 0;
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float) &&
                sizeof(Eigen::Vector2f) == 2 * sizeof(float));

  GpuGeometry g;
  g.vertex_array = gl::Object::NewVertexArray();
  g.vertices = gl::Object::NewBuffer();
  g.indices = gl::Object::NewBuffer();
  glBindVertexArray(g.vertex_array.get());
  // Vertex data: positions, then normals, then uvs.
  glBindBuffer(GL_ARRAY_BUFFER, g.vertices.get());
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(2 * position_bytes + uv_bytes), nullptr,
               GL_STATIC_DRAW);
  glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(position_bytes),
                  mesh.positions.data());
  glBufferSubData(GL_ARRAY_BUFFER, static_cast<GLintptr>(position_bytes),
                  static_cast<GLsizeiptr>(position_bytes), mesh.normals.data());
  glVertexAttribPointer(kPositionAttribute, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(kPositionAttribute);
  glVertexAttribPointer(kNormalAttribute, 3, GL_FLOAT, GL_FALSE, 0,
                        reinterpret_cast<const void*>(position_bytes));
  glEnableVertexAttribArray(kNormalAttribute);
  if (uvs) {
    glBufferSubData(GL_ARRAY_BUFFER, static_cast<GLintptr>(2 * position_bytes),
                    static_cast<GLsizeiptr>(uv_bytes), uvs->data());
    glVertexAttribPointer(kUvAttribute, 2, GL_FLOAT, GL_FALSE, 0,
                          reinterpret_cast<const void*>(2 * position_bytes));
    glEnableVertexAttribArray(kUvAttribute);
  }
  // Triangle indices (recorded in the vertex array).
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.indices.get());
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
               mesh.indices.data(), GL_STATIC_DRAW);
  g.index_count = static_cast<GLsizei>(mesh.indices.size());
  glBindVertexArray(0);
  gl::CheckGlError("uploading a mesh");
  return g;
}

// The tag square: edge 1 in z = 0, facing -z, with uv = (x + 1/2, y + 1/2) so that texture
// column s follows x_T (printed columns) and row t follows y_T (printed rows, top first).
GpuGeometry UploadTagQuad() {
  Mesh quad;
  quad.positions = {
      {-0.5f, -0.5f, 0.0f}, {-0.5f, 0.5f, 0.0f}, {0.5f, 0.5f, 0.0f}, {0.5f, -0.5f, 0.0f}};
  quad.normals.assign(4, Eigen::Vector3f(0.0f, 0.0f, -1.0f));
  quad.indices = {0, 1, 2, 0, 2, 3};  // counter-clockwise seen from -z
  std::vector<Eigen::Vector2f> uvs;
  for (const Eigen::Vector3f& p : quad.positions) uvs.emplace_back(p.x() + 0.5f, p.y() + 0.5f);
  return Upload(quad, &uvs);
}

// One level of detail of a unit primitive: its geometry and the largest inward error of its
// facets relative to the radius.
struct DetailLevel {
  GpuGeometry geometry;
  double relative_error = 0.0;
  int triangles = 0;
};

// Slices of the levels of detail, coarse to fine (spheres use slices / 2 stacks).
constexpr std::array<int, 9> kSphereSlices = {8, 12, 16, 24, 32, 48, 64, 96, 128};
constexpr std::array<int, 11> kCylinderSlices = {8, 12, 16, 24, 32, 48, 64, 96, 128, 192, 256};

// The coarsest level whose error, scaled by `radius`, is within `tolerance` (else the finest).
const DetailLevel& ChooseLevel(const std::vector<DetailLevel>& levels, double radius,
                               double tolerance) {
  for (const DetailLevel& level : levels)
    if (level.relative_error * radius <= tolerance) return level;
  return levels.back();
}

bool IsRigid(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.linear();
  return X.matrix().allFinite() &&
         (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0.0;
}

// The rules of the camera's field lists (camera_model.h) on what the renderer uses.
void ValidateCamera(const CameraConfig& c) {
  const std::string path = fmt::format("camera '{}'", c.name);
  ValidateFields(c.intrinsics, path + ".intrinsics");
  ValidateFields(c.distortion, path + ".distortion");
  ValidateFields(c.clip, path + ".clip");
}

// Makes `image` a continuous matrix of `size` and `type`, reusing its buffer when it can.
void Prepare(cv::Size size, int type, cv::Mat* image) {
  if (!image->isContinuous()) image->release();
  image->create(size, type);
}

// Unit inward normals (camera frame) of the four side planes of the view through the outer
// edges of the border pixels of `region` of an image with intrinsics `k`.
std::array<Eigen::Vector3d, 4> SidePlanes(const Intrinsics& k, const cv::Rect& region) {
  const double left = (region.x - 0.5 - k.cx) / k.fx;
  const double right = (region.x + region.width - 0.5 - k.cx) / k.fx;
  const double top = (region.y - 0.5 - k.cy) / k.fy;
  const double bottom = (region.y + region.height - 0.5 - k.cy) / k.fy;
  return {Eigen::Vector3d(1.0, 0.0, -left).normalized(),
          Eigen::Vector3d(-1.0, 0.0, right).normalized(),
          Eigen::Vector3d(0.0, 1.0, -top).normalized(),
          Eigen::Vector3d(0.0, -1.0, bottom).normalized()};
}

// Why edge-on tags are sampled without anisotropic filtering (the dataset hang of issue 24).
//
// Evidence: `vfgrasp dataset` of experiments/dataset.yaml with episodes 4, duration_s 4.0 and
// save_every_k_frames 1 never returned from episode 1's frame 105. The calling thread waited in
// glDrawElements under DrawTags (the draw queue was full) while the llvmpipe rasteriser thread ran
// one loop of JIT code for ever: gdb showed a loop counter at texel 87 718 of a bound of 98 533 and
// an outer one from -107 527 to 114 419, at mip level 8 (1x1 texels), its weight sum stuck at
// 2^24 (float: adding 1 no longer changes it). That loop is Mesa 22.3's anisotropic sampler
// (lp_build_sample_aniso in gallivm/lp_bld_sample_soa.c, an elliptical filter after Heckbert): it
// visits every texel of the bounding box of the pixel's footprint ellipse, whose half-width is
// sqrt(|d(s,t)/d(x,y)|^2 + 1) texels of the chosen level, with no upper bound. The tag drawn then
// (id 2, 0.1 m, 0.93 m away) was seen 89.75 deg from frontal: its plane passed 4 mm from the
// camera centre and its image, a sliver 38 px long and 0.3 px wide, lay 2.9 px from the
// vanishing line of its plane. llvmpipe shades whole 4x4 pixel blocks, covered or not, so the
// sampler also ran on pixels up to 3 px (4.2 px diagonally) beside the sliver; one of them was
// 0.0004 px from the vanishing line, where its ray met the tag plane 7430 m behind the camera:
// the texture coordinate's 2x2 derivative there was 6.1e4 texture widths per pixel, a box of
// about 1.5e5 x 1.5e5 texels, 2e10 texel reads for one pixel quad. Rendering that tag alone
// hangs the same way with tag_max_anisotropy 2 and takes milliseconds with 1 (trilinear
// filtering has no loop). Over 4000 random near-edge-on tags (exact ray casting, every 2x2 quad
// of every 4x4 block holding a covered pixel) the largest derivative was 8e5 texture widths per
// pixel with the image closer than 4.2 px to the vanishing line, at most 150 from 4.5 px on and
// 24 from 6 px on. So a tag whose image comes within kMinVanishingLineDistancePx of its plane's
// vanishing line is drawn with trilinear filtering (a sliver: its image spans at most
// 8 (z_farthest / z_nearest - 1) px across, about a pixel for a 0.1 m tag 1 m away); every other
// tag keeps the anisotropic filter,
// whose footprint then stays within a few dozen texels. Coverage, depth and ids are unchanged.
// (tests/camera/render/renderer_test.cc: Renderer.EdgeOnTagsRenderWithoutTheAnisotropicLoop;
// tests/dataset/dataset_generator_test.cc: the episode that hung.)
constexpr double kMinVanishingLineDistancePx = 8.0;

// The smallest distance [px] between the image of the square of side `edge` at X_CT (the tag
// quad, in z_T = 0) and the vanishing line of its plane. On a plane n.p = c (camera frame), 1/z
// is affine in the pixel coordinates and zero on the vanishing line, so a point of the plane at
// depth z images |c| / (z |(n_x / fx, n_y / fy)|) px from that line: nearest at the farthest
// corner (near-plane clipping only removes nearer points). Infinite for a plane parallel to the
// image (its vanishing line is at infinity).
double VanishingLineDistancePx(const Intrinsics& k, const Eigen::Isometry3d& X_CT, double edge) {
  const Eigen::Vector3d n = X_CT.linear().col(2);
  const double slope = std::hypot(n.x() / k.fx, n.y() / k.fy);
  if (slope == 0.0) return std::numeric_limits<double>::infinity();
  double z_max = 0.0;
  for (double x : {-0.5, 0.5})
    for (double y : {-0.5, 0.5})
      z_max = std::max(z_max, (X_CT * Eigen::Vector3d(x * edge, y * edge, 0.0)).z());
  return std::abs(n.dot(X_CT.translation())) / (z_max * slope);
}

// True if a front-facing triangle of `mesh` (scaled by `scale`, at X_CS) images closer than
// kMinVanishingLineDistancePx to the vanishing line of its plane: the same test as the tags',
// per triangle (a triangle's corners bound its depth), so that a textured mesh seen with a face
// edge-on is drawn with trilinear filtering. Back faces are culled before they are shaded.
bool HasEdgeOnTriangle(const Intrinsics& k, const Mesh& mesh, const Eigen::Isometry3d& X_CS,
                       const Eigen::Vector3d& scale) {
  const Eigen::Matrix3d A = X_CS.linear() * scale.asDiagonal();
  const Eigen::Vector3d& t = X_CS.translation();
  for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
    std::array<Eigen::Vector3d, 3> p;
    for (std::size_t c = 0; c < 3; ++c)
      p[c] = A * mesh.positions[mesh.indices[i + c]].cast<double>() + t;
    const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
    const double offset = n.dot(p[0]);  // < 0: facing the camera
    const double z_max = std::max({p[0].z(), p[1].z(), p[2].z()});
    const double slope = std::hypot(n.x() / k.fx, n.y() / k.fy);
    if (offset >= 0.0 || z_max <= 0.0 || slope == 0.0) continue;
    if (-offset / (z_max * slope) < kMinVanishingLineDistancePx) return true;
  }
  return false;
}

}  // namespace

void RendererOptions::Validate() const {
  const auto check = [](bool ok, const std::string& what) {
    if (!ok) throw vfg::Error("renderer options: " + what);
  };
  check(lp_num_threads >= -1 && lp_num_threads <= 32, "lp_num_threads must be in [-1, 32]");
  check(std::isfinite(max_facet_error_px) && max_facet_error_px > 0.0,
        "max_facet_error_px must be > 0");
  check(std::isfinite(max_facet_error_m) && max_facet_error_m > 0.0,
        "max_facet_error_m must be > 0");
  check(tag_texels_per_cell >= 1 && tag_texels_per_cell <= 64,
        "tag_texels_per_cell must be in [1, 64]");
  check(shadow_map_px >= 64 && shadow_map_px <= 8192, "shadow_map_px must be in [64, 8192]");
  check(std::isfinite(tag_max_anisotropy) && tag_max_anisotropy >= 1.0f &&
            tag_max_anisotropy <= 16.0f,
        "tag_max_anisotropy must be in [1, 16]");
  check(gl_major > 3 || (gl_major == 3 && gl_minor >= 3),
        "gl_major.gl_minor must be at least 3.3 (the shaders are GLSL 330)");
}

struct Renderer::Impl {
  Impl(const CameraConfig& camera_config, const RendererOptions& renderer_options);
  ~Impl();

  void Render(const Scene& scene, const Eigen::Isometry3d& X_WC, RenderOutputs outputs,
              const std::optional<cv::Rect>& region, RenderedFrame* frame);
  void RenderExposure(std::span<const Scene> scenes, std::span<const Eigen::Isometry3d> X_WC,
                      RenderOutputs outputs, const std::optional<cv::Rect>& region,
                      RenderedFrame* frame);
  // Makes `region` (or the whole image) the part that Draw and the readbacks cover.
  void SetRegion(const std::optional<cv::Rect>& region);

  // Rasterises one scene into the framebuffer (colour, plus z and ids if `full`).
  void Draw(const Scene& scene, const Eigen::Isometry3d& X_WC, bool full);
  void DrawShapes(const Scene& scene, const Eigen::Isometry3d& X_CW, bool full);
  void DrawSpheres(const Scene& scene, const Eigen::Isometry3d& X_CW, bool full);
  // Shapes with a diffuse map (DrawShapes leaves them out).
  void DrawTextured(const Scene& scene, const Eigen::Isometry3d& X_CW, bool full);
  // True if `shape` is a sphere drawn by ray casting on a camera-facing quad.
  bool RayCastable(const SceneShape& shape, const Eigen::Vector3d& centre_C) const;
  void DrawTags(const Scene& scene, const Eigen::Isometry3d& X_CW, bool full);
  void SetLight(const gl::ShadedProgram& p, const Scene& scene, const Eigen::Isometry3d& X_CW);
  // Draws the key light's shadow map of `scene` and sets shadow_from_world; false (and no map)
  // unless the scene asks for shadows and the key light is on.
  bool RenderShadowMap(const Scene& scene, const Eigen::Isometry3d& X_WC);
  // `shape`'s geometry regardless of the view (for the shadow map), and its bounding radius.
  const GpuGeometry& ShadowGeometryOf(const SceneShape& shape, double* radius);
  static void SetMaterial(const gl::ShadedProgram& p, const Material& m, float ambient_scale);
  static void SetPose(const gl::ShadedProgram& p, const Eigen::Isometry3d& X_CS,
                      const Eigen::Vector3d& scale);
  // Geometry to draw for `shape` at X_CS and its triangle count; nullptr if it is out of view.
  const GpuGeometry* GeometryOf(const SceneShape& shape, const Eigen::Isometry3d& X_CS,
                                int* triangles);
  // True unless a shape whose extent from `centre_C` along a unit direction n is at most
  // support(n) lies wholly outside the view (beyond a side plane of the region, nearer than the
  // near plane or farther than the far plane).
  template <typename SupportFunction>
  bool InView(const Eigen::Vector3d& centre_C, const SupportFunction& support) const;
  bool InView(const Eigen::Vector3d& centre_C, double radius) const {
    return InView(centre_C, [radius](const Eigen::Vector3d&) { return radius; });
  }
  GLuint TagTexture(int tag_id);
  // `texture` in GPU memory (uploaded on first use, mipmapped, repeating).
  GLuint DiffuseTexture(const std::shared_ptr<const Texture>& texture);
  // The bound texture's mipmaps and its sampling, the same for tags and diffuse maps (trilinear,
  // anisotropic where the driver has it); `wrap` at its edges.
  void SampleMipmapped(GLint wrap) const;
  void ForgetUnusedMeshes();
  void CheckInputs(const Scene& scene, const Eigen::Isometry3d& X_WC) const;

  // Readback of the framebuffer's attachments (the region) into images of the region's size.
  void ReadColor(cv::Mat* rgb);
  void ReadDepthAndMask(cv::Mat* depth, cv::Mat* mask) const;
  // Final images from the pinhole ones: a remap with distortion, else they already are.
  void Finish(bool full, RenderedFrame* frame);

  RendererOptions options;
  CameraConfig camera;
  // The process's GL lock, held while the context is created and set up and while it is
  // destroyed (calls take it through gl::CurrentScope). Declared first: released last.
  std::unique_lock<std::mutex> gl_lock{gl::ProcessGlMutex()};
  gl::OsMesaContext context;  // before every GL object, so that it is destroyed after them
  gl::ReleaseBeforeDestruction release_context{context};
  // Set while a call of the public API runs: one renderer must not be used by two threads at once.
  std::atomic<bool> in_call{false};
  std::optional<LensDistortionRemap> distortion;
  Intrinsics render_k;
  bool anisotropy_supported = false;

  gl::Object framebuffer, color_buffer, depth_value_buffer, instance_buffer, z_buffer;
  // programs[Surface][full_outputs][Lighting::Index()], each built on first use.
  std::array<std::array<std::array<gl::ShadedProgram, gl::kLightingVariants>, 2>, gl::kSurfaces>
      programs;
  Eigen::Matrix4f clip_from_camera;
  // The variant drawing `surface` for `scene`'s lights (built and set up on first use).
  const gl::ShadedProgram& Program(gl::Surface surface, bool full, const Scene& scene);
  GpuGeometry box, tag_quad;
  std::vector<DetailLevel> sphere_levels, cylinder_levels;
  struct CachedMesh {
    std::shared_ptr<const Mesh> mesh;  // keeps the key's address from being reused
    GpuGeometry geometry;
    double bounding_radius = 0.0;  // of the unscaled mesh about the shape origin [m]
  };
  std::unordered_map<const Mesh*, CachedMesh> meshes;
  // `shape`'s mesh in the cache (uploaded on first use).
  CachedMesh& MeshEntry(const SceneShape& shape);
  std::vector<gl::Object> tag_textures;  // by tag id, created on first use
  // The tag textures' filtering without anisotropy, for tags seen edge-on (see
  // kMinVanishingLineDistancePx).
  gl::Object edge_on_tag_sampler;
  // Diffuse maps by identity (a map only this cache holds is forgotten, as meshes are), and
  // their filtering without anisotropy for meshes with a triangle seen edge-on.
  struct CachedTexture {
    std::shared_ptr<const Texture> texture;  // keeps the key's address from being reused
    gl::Object object;
  };
  std::unordered_map<const Texture*, CachedTexture> diffuse_textures;
  gl::Object edge_on_diffuse_sampler;
  // The key light's shadow map (created on first use) and the map of the frame being drawn.
  gl::DepthProgram depth_program;
  gl::Object shadow_framebuffer, shadow_texture;
  Eigen::Matrix4d shadow_from_world = Eigen::Matrix4d::Identity();
  double shadow_texel_m = 0.0;  // a shadow-map texel's side in the world
  bool shadows_on = false;

  // The part of the render drawn and read back (whole unless a call asks for a region), and its
  // view frustum as unit inward normals of the four side planes (camera frame).
  cv::Rect region;
  std::array<Eigen::Vector3d, 4> side_planes;
  int last_triangles = 0;

  // Scratch, reused between frames.
  std::vector<std::pair<double, std::size_t>> draw_order;
  std::vector<std::size_t> ray_cast_spheres;
  std::vector<std::pair<double, std::size_t>> textured_order;
  RenderedFrame pinhole;  // pinhole images when the output is distorted
  cv::Mat readback_rgba, subframe_rgb, accumulator;
};

Renderer::Impl::Impl(const CameraConfig& camera_config, const RendererOptions& renderer_options)
    : options((renderer_options.Validate(), renderer_options)),
      camera((ValidateCamera(camera_config), camera_config)),
      context(options.gl_major, options.gl_minor, options.lp_num_threads) {
  // Limits of this OpenGL.
  GLint max_renderbuffer = 0;
  std::array<GLint, 2> max_viewport{};
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_renderbuffer);
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, max_viewport.data());
  const int max_side = std::min({max_renderbuffer, max_viewport[0], max_viewport[1]});

  // Pinhole render size: the camera's, or a covering image for the distortion remap.
  const Intrinsics& k = camera.intrinsics;
  if (k.width > max_side || k.height > max_side)
    throw vfg::Error(fmt::format(
        "camera '{}': image {}x{} exceeds this OpenGL's largest framebuffer side {} ({})",
        camera.name, k.width, k.height, max_side, context.description()));
  render_k = k;
  if (!camera.distortion.IsZero()) {
    distortion.emplace(k, camera.distortion, std::min(max_side, 2 * std::max(k.width, k.height)));
    render_k = distortion->render_intrinsics();
  }

  // Framebuffer: RGBA8 colour, R32F camera z, R16UI instance id, 24-bit depth buffer.
  framebuffer = gl::Object::NewFramebuffer();
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer.get());
  const auto attach = [&](gl::Object* buffer, GLenum format, GLenum attachment) {
    *buffer = gl::Object::NewRenderbuffer();
    glBindRenderbuffer(GL_RENDERBUFFER, buffer->get());
    glRenderbufferStorage(GL_RENDERBUFFER, format, render_k.width, render_k.height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, buffer->get());
  };
  attach(&color_buffer, GL_RGBA8, GL_COLOR_ATTACHMENT0);
  attach(&depth_value_buffer, GL_R32F, GL_COLOR_ATTACHMENT1);
  attach(&instance_buffer, GL_R16UI, GL_COLOR_ATTACHMENT2);
  attach(&z_buffer, GL_DEPTH_COMPONENT24, GL_DEPTH_ATTACHMENT);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw vfg::Error(fmt::format("camera '{}': off-screen framebuffer {}x{} is incomplete (0x{:x})",
                                 camera.name, render_k.width, render_k.height, status));
  gl::CheckGlError("creating the framebuffer");

  // The projection every program uses (they are built on first use, Program()); the variants
  // without fill light and shadows now, so that shader errors show at construction.
  clip_from_camera =
      GlClipFromCamera(render_k, camera.clip.near_m, camera.clip.far_m).cast<float>();
  for (gl::Surface surface : {gl::Surface::kPlain, gl::Surface::kTagTextured, gl::Surface::kSphere})
    for (bool full : {false, true}) Program(surface, full, Scene());

  // Unit primitives, tessellated once.
  box = Upload(UnitBoxMesh(), nullptr);
  for (int slices : kSphereSlices) {
    const Mesh mesh = UnitSphereMesh(slices, slices / 2);
    sphere_levels.push_back(
        {Upload(mesh, nullptr), UnitSphereFacetError(slices, slices / 2), mesh.TriangleCount()});
  }
  for (int slices : kCylinderSlices) {
    const Mesh mesh = UnitCylinderMesh(slices);
    cylinder_levels.push_back(
        {Upload(mesh, nullptr), UnitCylinderFacetError(slices), mesh.TriangleCount()});
  }
  tag_quad = UploadTagQuad();
  depth_program = gl::BuildDepthProgram();
  edge_on_tag_sampler = gl::Object::NewSampler();
  const GLuint sampler = edge_on_tag_sampler.get();
  glSamplerParameteri(sampler, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glSamplerParameteri(sampler, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glSamplerParameteri(sampler, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glSamplerParameteri(sampler, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  edge_on_diffuse_sampler = gl::Object::NewSampler();
  const GLuint diffuse_sampler = edge_on_diffuse_sampler.get();
  glSamplerParameteri(diffuse_sampler, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glSamplerParameteri(diffuse_sampler, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glSamplerParameteri(diffuse_sampler, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glSamplerParameteri(diffuse_sampler, GL_TEXTURE_WRAP_T, GL_REPEAT);

  SetRegion(std::nullopt);
  tag_textures.resize(static_cast<std::size_t>(TagFamily36h11Size()));

  // Fixed state: depth test, back faces culled (clockwise on screen, see projection.h), exact
  // colours (no dithering or blending), tightly packed pixel transfers.
  GLint extensions = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &extensions);
  for (GLint i = 0; i < extensions; ++i) {
    const auto* name =
        reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i)));
    if (name && (std::string_view(name) == "GL_ARB_texture_filter_anisotropic" ||
                 std::string_view(name) == "GL_EXT_texture_filter_anisotropic"))
      anisotropy_supported = true;
  }
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(kFrontFacesAreClockwise ? GL_CW : GL_CCW);
  glDisable(GL_DITHER);
  glDisable(GL_BLEND);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl::CheckGlError("setting up the renderer");
  context.Release();
  gl_lock.unlock();
}

Renderer::Impl::~Impl() {
  // GL objects are deleted by their members' destructors, which need this context current (and
  // the GL lock, which gl_lock releases after the context is destroyed); release_context unbinds
  // the context after them.
  gl_lock.lock();
  try {
    context.MakeCurrent();
  } catch (const vfg::Error&) {
    // Nothing better to do while destroying: the context and its objects are destroyed next.
  }
}

const gl::ShadedProgram& Renderer::Impl::Program(gl::Surface surface, bool full,
                                                 const Scene& scene) {
  const gl::Lighting lighting{scene.fill.intensity > 0.0f, shadows_on};
  gl::ShadedProgram& p = programs[static_cast<int>(surface)][full ? 1 : 0][lighting.Index()];
  if (p.program.get() != 0) return p;
  p = gl::BuildShadedProgram(surface, full, lighting);
  glUseProgram(p.program.get());
  glUniformMatrix4fv(p.clip_from_camera, 1, GL_FALSE, clip_from_camera.data());
  glUniform1i(p.tag_texture, 0);
  glUniform1i(p.shadow_map, gl::kShadowMapUnit);
  glUniform2f(p.ndc_depth, clip_from_camera(2, 2), clip_from_camera(2, 3));
  return p;
}

void Renderer::Impl::CheckInputs(const Scene& scene, const Eigen::Isometry3d& X_WC) const {
  scene.Validate();
  if (!IsRigid(X_WC)) throw vfg::Error("render: X_WC must be a finite rigid transform");
}

void Renderer::Impl::SetRegion(const std::optional<cv::Rect>& requested) {
  const cv::Rect whole(0, 0, render_k.width, render_k.height);
  if (requested) {
    if (distortion)
      throw vfg::Error(fmt::format(
          "render: camera '{}' has lens distortion; a region can only be rendered without it",
          camera.name));
    if (requested->empty() || (*requested & whole) != *requested)
      throw vfg::Error(
          fmt::format("render: region {}x{} at ({}, {}) is empty or not inside the {}x{} image",
                      requested->width, requested->height, requested->x, requested->y, whole.width,
                      whole.height));
  }
  const cv::Rect wanted = requested.value_or(whole);
  if (wanted == region) return;
  region = wanted;
  side_planes = SidePlanes(render_k, region);
}

void Renderer::Impl::ForgetUnusedMeshes() {
  // A mesh (or a diffuse map) only this cache still holds can no longer appear in a scene.
  for (auto it = meshes.begin(); it != meshes.end();) {
    if (it->second.mesh.use_count() == 1)
      it = meshes.erase(it);
    else
      ++it;
  }
  for (auto it = diffuse_textures.begin(); it != diffuse_textures.end();) {
    if (it->second.texture.use_count() == 1)
      it = diffuse_textures.erase(it);
    else
      ++it;
  }
}

template <typename SupportFunction>
bool Renderer::Impl::InView(const Eigen::Vector3d& centre_C, const SupportFunction& support) const {
  const double depth_extent = support(Eigen::Vector3d::UnitZ());
  if (centre_C.z() + depth_extent < camera.clip.near_m ||
      centre_C.z() - depth_extent > camera.clip.far_m)
    return false;
  for (const Eigen::Vector3d& n : side_planes)
    if (n.dot(centre_C) < -support(n)) return false;
  return true;
}

bool Renderer::Impl::RayCastable(const SceneShape& shape, const Eigen::Vector3d& centre_C) const {
  // The quad around the sphere must lie wholly beyond the near plane.
  return options.ray_cast_spheres && shape.kind == ShapeKind::kSphere &&
         centre_C.z() - 2.0 * shape.radius_m > camera.clip.near_m;
}

const GpuGeometry* Renderer::Impl::GeometryOf(const SceneShape& shape,
                                              const Eigen::Isometry3d& X_CS, int* triangles) {
  const Eigen::Vector3d& centre_C = X_CS.translation();
  // Boxes and meshes: one tessellation.
  if (shape.kind == ShapeKind::kBox || shape.kind == ShapeKind::kMesh) {
    const GpuGeometry* geometry = &box;
    double radius = shape.half_extents_m.norm();
    if (shape.kind == ShapeKind::kMesh) {
      const CachedMesh& entry = MeshEntry(shape);
      geometry = &entry.geometry;
      radius = entry.bounding_radius * shape.mesh_scale.maxCoeff();
      if (!InView(centre_C, radius)) return nullptr;
    } else {
      // A box's extent along n: the sum of its half-extents projected on n.
      const Eigen::Matrix3d& R = X_CS.linear();
      const auto box_support = [&](const Eigen::Vector3d& n) {
        return (R.transpose() * n).cwiseAbs().dot(shape.half_extents_m);
      };
      if (!InView(centre_C, box_support)) return nullptr;
    }
    *triangles = geometry->index_count / 3;
    return geometry;
  }
  // Spheres and cylinders: the coarsest level within the facet tolerances, judged at the
  // nearest point of the shape's bounding sphere.
  const bool is_sphere = shape.kind == ShapeKind::kSphere;
  const double radius =
      is_sphere ? shape.radius_m : std::hypot(shape.radius_m, 0.5 * shape.length_m);
  if (is_sphere) {
    if (!InView(centre_C, radius)) return nullptr;
  } else {
    // A cylinder's extent along n: its half-length along the axis a plus its radius across it.
    const Eigen::Vector3d axis = X_CS.linear().col(2);
    const auto cylinder_support = [&](const Eigen::Vector3d& n) {
      const double along = std::abs(n.dot(axis));
      return 0.5 * shape.length_m * along +
             shape.radius_m * std::sqrt(std::max(0.0, 1.0 - along * along));
    };
    if (!InView(centre_C, cylinder_support)) return nullptr;
  }
  const double nearest_z = std::max(centre_C.z() - radius, camera.clip.near_m);
  const double focal = std::max(render_k.fx, render_k.fy);
  const double tolerance =
      std::min(options.max_facet_error_m, options.max_facet_error_px * nearest_z / focal);
  const DetailLevel& level =
      ChooseLevel(is_sphere ? sphere_levels : cylinder_levels, shape.radius_m, tolerance);
  *triangles = level.triangles;
  return &level.geometry;
}

Renderer::Impl::CachedMesh& Renderer::Impl::MeshEntry(const SceneShape& shape) {
  auto it = meshes.find(shape.mesh.get());
  if (it == meshes.end()) {
    const Mesh& mesh = *shape.mesh;
    CachedMesh entry{shape.mesh, Upload(mesh, mesh.uvs.empty() ? nullptr : &mesh.uvs), 0.0};
    for (const Eigen::Vector3f& p : shape.mesh->positions)
      entry.bounding_radius = std::max(entry.bounding_radius, static_cast<double>(p.norm()));
    it = meshes.emplace(shape.mesh.get(), std::move(entry)).first;
  }
  return it->second;
}

const GpuGeometry& Renderer::Impl::ShadowGeometryOf(const SceneShape& shape, double* radius) {
  switch (shape.kind) {
    case ShapeKind::kBox:
      *radius = shape.half_extents_m.norm();
      return box;
    case ShapeKind::kMesh: {
      const CachedMesh& entry = MeshEntry(shape);
      *radius = entry.bounding_radius * shape.mesh_scale.maxCoeff();
      return entry.geometry;
    }
    case ShapeKind::kSphere:
      *radius = shape.radius_m;
      return ChooseLevel(sphere_levels, shape.radius_m, options.max_facet_error_m).geometry;
    case ShapeKind::kCylinder:
      *radius = std::hypot(shape.radius_m, 0.5 * shape.length_m);
      return ChooseLevel(cylinder_levels, shape.radius_m, options.max_facet_error_m).geometry;
  }
  return box;
}

bool Renderer::Impl::RenderShadowMap(const Scene& scene, const Eigen::Isometry3d& X_WC) {
  shadows_on = scene.shadows && scene.light.intensity > 0.0f && !scene.shapes.empty();
  if (!shadows_on) return false;
  const int side = options.shadow_map_px;
  if (shadow_texture.get() == 0) {
    shadow_texture = gl::Object::NewTexture();
    glActiveTexture(GL_TEXTURE0 + gl::kShadowMapUnit);
    glBindTexture(GL_TEXTURE_2D, shadow_texture.get());
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT32F, side, side, 0, GL_DEPTH_COMPONENT,
                 GL_FLOAT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_BORDER);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_BORDER);
    const std::array<float, 4> lit = {1.0f, 1.0f, 1.0f, 1.0f};  // outside the map: no shadow
    glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, lit.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    shadow_framebuffer = gl::Object::NewFramebuffer();
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_framebuffer.get());
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_texture.get(),
                           0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw vfg::Error(
          fmt::format("camera '{}': the {}x{} shadow map is incomplete", camera.name, side, side));
    gl::CheckGlError("creating the shadow map");
  }

  // The light's frame L: z along the direction it travels; an orthographic box around every
  // shape's bounding sphere.
  const Eigen::Vector3d travel_W = (scene.light.frame == DirectionalLight::Frame::kWorld
                                        ? scene.light.direction
                                        : Eigen::Vector3d(X_WC.linear() * scene.light.direction))
                                       .normalized();
  const Eigen::Vector3d e1 = travel_W.unitOrthogonal(), e2 = travel_W.cross(e1);
  Eigen::Matrix4d L_from_W = Eigen::Matrix4d::Identity();
  L_from_W.block<1, 3>(0, 0) = e1.transpose();
  L_from_W.block<1, 3>(1, 0) = e2.transpose();
  L_from_W.block<1, 3>(2, 0) = travel_W.transpose();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const SceneShape& shape : scene.shapes) {
    double radius = 0.0;
    ShadowGeometryOf(shape, &radius);
    const Eigen::Vector3d c = (L_from_W * shape.X_WS.translation().homogeneous()).head<3>();
    lo = lo.cwiseMin(c - Eigen::Vector3d::Constant(radius));
    hi = hi.cwiseMax(c + Eigen::Vector3d::Constant(radius));
  }
  const Eigen::Vector3d span = (hi - lo).cwiseMax(1e-6);
  // [lo, hi] -> [-1, 1] (clip space), and then [0, 1] for the lookup.
  Eigen::Matrix4d clip_from_L = Eigen::Matrix4d::Identity();
  clip_from_L.diagonal().head<3>() = 2.0 * span.cwiseInverse();
  clip_from_L.block<3, 1>(0, 3) = -(hi + lo).cwiseQuotient(span);
  Eigen::Matrix4d lookup_from_clip = 0.5 * Eigen::Matrix4d::Identity();
  lookup_from_clip.block<3, 1>(0, 3) = Eigen::Vector3d::Constant(0.5);
  lookup_from_clip(3, 3) = 1.0;
  const Eigen::Matrix4d clip_from_W = clip_from_L * L_from_W;
  shadow_from_world = lookup_from_clip * clip_from_W;
  shadow_texel_m = std::max(span.x(), span.y()) / side;

  glBindFramebuffer(GL_FRAMEBUFFER, shadow_framebuffer.get());
  glViewport(0, 0, side, side);
  glDisable(GL_SCISSOR_TEST);
  const float far_depth = 1.0f;
  glClearBufferfv(GL_DEPTH, 0, &far_depth);
  glUseProgram(depth_program.program.get());
  glDisable(GL_CULL_FACE);  // the light sees shapes from any side
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(2.0f, 4.0f);  // lit surfaces do not shadow themselves
  for (const SceneShape& shape : scene.shapes) {
    double radius = 0.0;
    const GpuGeometry& geometry = ShadowGeometryOf(shape, &radius);
    const Eigen::Matrix4f clip_from_shape =
        (clip_from_W * shape.X_WS.matrix() * shape.Scale().homogeneous().asDiagonal())
            .cast<float>();
    glUniformMatrix4fv(depth_program.clip_from_shape, 1, GL_FALSE, clip_from_shape.data());
    glBindVertexArray(geometry.vertex_array.get());
    glDrawElements(GL_TRIANGLES, geometry.index_count, GL_UNSIGNED_INT, nullptr);
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  glEnable(GL_CULL_FACE);
  gl::CheckGlError("drawing the shadow map");
  return true;
}

GLuint Renderer::Impl::TagTexture(int tag_id) {
  gl::Object& texture = tag_textures[static_cast<std::size_t>(tag_id)];
  if (texture.get() != 0) return texture.get();
  // The 10 x 10 pattern upsampled with hard cell edges, then mipmapped for small/oblique views.
  const cv::Mat pattern = TagPattern36h11(tag_id);
  cv::Mat texels;
  cv::resize(pattern, texels, cv::Size(), options.tag_texels_per_cell, options.tag_texels_per_cell,
             cv::INTER_NEAREST);
  texture = gl::Object::NewTexture();
  glBindTexture(GL_TEXTURE_2D, texture.get());
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, texels.cols, texels.rows, 0, GL_RED, GL_UNSIGNED_BYTE,
               texels.data);
  SampleMipmapped(GL_CLAMP_TO_EDGE);
  gl::CheckGlError("creating a tag texture");
  return texture.get();
}

void Renderer::Impl::SampleMipmapped(GLint wrap) const {
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
  if (anisotropy_supported && options.tag_max_anisotropy > 1.0f)
    glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_ANISOTROPY_EXT, options.tag_max_anisotropy);
}

GLuint Renderer::Impl::DiffuseTexture(const std::shared_ptr<const Texture>& texture) {
  auto it = diffuse_textures.find(texture.get());
  if (it != diffuse_textures.end()) return it->second.object.get();
  // Row 0 of a GL texture is t = 0, the image's bottom; filtered as the tags are (mipmapped,
  // anisotropic), repeating as OBJ's texture coordinates do.
  cv::Mat bottom_up;
  cv::flip(texture->bgr, bottom_up, 0);
  gl::Object object = gl::Object::NewTexture();
  glBindTexture(GL_TEXTURE_2D, object.get());
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, bottom_up.cols, bottom_up.rows, 0, GL_BGR,
               GL_UNSIGNED_BYTE, bottom_up.data);
  SampleMipmapped(GL_REPEAT);
  gl::CheckGlError("creating a diffuse texture");
  const GLuint id = object.get();
  diffuse_textures.emplace(texture.get(), CachedTexture{texture, std::move(object)});
  return id;
}

namespace {

// Unit direction toward `light` in the camera frame.
Eigen::Vector3f ToLightInCamera(const DirectionalLight& light, const Eigen::Isometry3d& X_CW) {
  const Eigen::Vector3d travel_C = light.frame == DirectionalLight::Frame::kWorld
                                       ? Eigen::Vector3d(X_CW.linear() * light.direction)
                                       : light.direction;
  return (-travel_C.normalized()).cast<float>();
}

}  // namespace

void Renderer::Impl::SetLight(const gl::ShadedProgram& p, const Scene& scene,
                              const Eigen::Isometry3d& X_CW) {
  const Eigen::Vector3f to_light_C = ToLightInCamera(scene.light, X_CW);
  glUniform3f(p.to_light_camera, to_light_C.x(), to_light_C.y(), to_light_C.z());
  glUniform1f(p.light_intensity, scene.light.intensity);
  const Eigen::Vector3f to_fill_C = ToLightInCamera(scene.fill, X_CW);
  glUniform3f(p.to_fill_camera, to_fill_C.x(), to_fill_C.y(), to_fill_C.z());
  glUniform1f(p.fill_intensity, scene.fill.intensity);
  if (shadows_on) {
    const Eigen::Matrix4f shadow_from_camera =
        (shadow_from_world * X_CW.inverse().matrix()).cast<float>();
    glUniformMatrix4fv(p.shadow_from_camera, 1, GL_FALSE, shadow_from_camera.data());
    glUniform1f(p.shadow_normal_offset, static_cast<float>(1.5 * shadow_texel_m));
    glActiveTexture(GL_TEXTURE0 + gl::kShadowMapUnit);
    glBindTexture(GL_TEXTURE_2D, shadow_texture.get());
    glActiveTexture(GL_TEXTURE0);
  }
}

void Renderer::Impl::SetMaterial(const gl::ShadedProgram& p, const Material& m,
                                 float ambient_scale) {
  glUniform3f(p.albedo, m.rgb.x(), m.rgb.y(), m.rgb.z());
  glUniform4f(p.shading, m.ambient * ambient_scale, m.diffuse, m.specular, m.shininess);
}

void Renderer::Impl::SetPose(const gl::ShadedProgram& p, const Eigen::Isometry3d& X_CS,
                             const Eigen::Vector3d& scale) {
  // Composed in double (world coordinates may be large), handed to GL in float.
  const Eigen::Matrix4f camera_from_shape =
      (X_CS.matrix() * scale.homogeneous().asDiagonal()).cast<float>();
  const Eigen::Matrix3f normal_from_shape =
      (X_CS.linear() * scale.cwiseInverse().asDiagonal()).cast<float>();
  glUniformMatrix4fv(p.camera_from_shape, 1, GL_FALSE, camera_from_shape.data());
  glUniformMatrix3fv(p.normal_camera_from_shape, 1, GL_FALSE, normal_from_shape.data());
}

void Renderer::Impl::Draw(const Scene& scene, const Eigen::Isometry3d& X_WC, bool full) {
  RenderShadowMap(scene, X_WC);
  // Clear the attachments this pass writes.
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer.get());
  glViewport(0, 0, render_k.width, render_k.height);
  // GL's window row y is image row y (projection.h), so the scissor box is the region as it is.
  const bool partial = region != cv::Rect(0, 0, render_k.width, render_k.height);
  if (partial) {
    glEnable(GL_SCISSOR_TEST);
    glScissor(region.x, region.y, region.width, region.height);
  } else {
    glDisable(GL_SCISSOR_TEST);
  }
  glDrawBuffers(full ? 3 : 1, kDrawBuffers.data());
  const std::array<float, 4> background = {scene.background_rgb.x(), scene.background_rgb.y(),
                                           scene.background_rgb.z(), 1.0f};
  glClearBufferfv(GL_COLOR, 0, background.data());
  if (full) {
    const std::array<float, 4> no_depth = {0.0f, 0.0f, 0.0f, 0.0f};
    const std::array<GLuint, 4> no_instance = {kBackgroundInstanceId, 0, 0, 0};
    glClearBufferfv(GL_COLOR, 1, no_depth.data());
    glClearBufferuiv(GL_COLOR, 2, no_instance.data());
  }
  const float far_depth = 1.0f;
  glClearBufferfv(GL_DEPTH, 0, &far_depth);

  const Eigen::Isometry3d X_CW = X_WC.inverse();
  last_triangles = 0;
  DrawShapes(scene, X_CW, full);
  DrawTextured(scene, X_CW, full);
  DrawSpheres(scene, X_CW, full);
  DrawTags(scene, X_CW, full);
}

void Renderer::Impl::DrawShapes(const Scene& scene, const Eigen::Isometry3d& X_CW, bool full) {
  if (scene.shapes.empty()) return;
  const gl::ShadedProgram& p = Program(gl::Surface::kPlain, full, scene);
  glUseProgram(p.program.get());
  SetLight(p, scene, X_CW);
  // Front to back by the shapes' origins, so that hidden fragments fail the early depth test.
  // Spheres that can be ray-cast wait for their own pass.
  // Spheres that can be ray-cast and shapes with a diffuse map wait for their own passes.
  draw_order.clear();
  ray_cast_spheres.clear();
  textured_order.clear();
  for (std::size_t i = 0; i < scene.shapes.size(); ++i) {
    const Eigen::Vector3d centre_C = X_CW * scene.shapes[i].X_WS.translation();
    if (RayCastable(scene.shapes[i], centre_C))
      ray_cast_spheres.push_back(i);
    else if (scene.shapes[i].diffuse_map)
      textured_order.emplace_back(centre_C.z(), i);
    else
      draw_order.emplace_back(centre_C.z(), i);
  }
  std::sort(draw_order.begin(), draw_order.end());
  GLuint bound = 0;
  for (const auto& [z, i] : draw_order) {
    const SceneShape& shape = scene.shapes[i];
    const Eigen::Isometry3d X_CS = X_CW * shape.X_WS;
    int triangles = 0;
    const GpuGeometry* geometry = GeometryOf(shape, X_CS, &triangles);
    if (geometry == nullptr) continue;
    if (geometry->vertex_array.get() != bound) {
      bound = geometry->vertex_array.get();
      glBindVertexArray(bound);
    }
    SetPose(p, X_CS, shape.Scale());
    SetMaterial(p, shape.material, scene.ambient_scale);
    if (full) glUniform1ui(p.instance_id, shape.instance_id);
    glDrawElements(GL_TRIANGLES, geometry->index_count, GL_UNSIGNED_INT, nullptr);
    last_triangles += triangles;
  }
}

void Renderer::Impl::DrawTextured(const Scene& scene, const Eigen::Isometry3d& X_CW, bool full) {
  if (textured_order.empty()) return;
  const gl::ShadedProgram& p = Program(gl::Surface::kDiffuseMap, full, scene);
  glUseProgram(p.program.get());
  SetLight(p, scene, X_CW);
  glActiveTexture(GL_TEXTURE0);
  std::sort(textured_order.begin(), textured_order.end());
  bool edge_on_sampler_bound = false;
  for (const auto& [z, i] : textured_order) {
    const SceneShape& shape = scene.shapes[i];
    const Eigen::Isometry3d X_CS = X_CW * shape.X_WS;
    int triangles = 0;
    const GpuGeometry* geometry = GeometryOf(shape, X_CS, &triangles);
    if (geometry == nullptr) continue;
    glBindVertexArray(geometry->vertex_array.get());
    glBindTexture(GL_TEXTURE_2D, DiffuseTexture(shape.diffuse_map));
    // A mesh with a triangle seen edge-on without the anisotropic filter (kMinVanishingLine...).
    const bool edge_on = HasEdgeOnTriangle(render_k, *shape.mesh, X_CS, shape.Scale());
    if (edge_on != edge_on_sampler_bound) {
      glBindSampler(0, edge_on ? edge_on_diffuse_sampler.get() : 0);
      edge_on_sampler_bound = edge_on;
    }
    SetPose(p, X_CS, shape.Scale());
    SetMaterial(p, shape.material, scene.ambient_scale);
    if (full) glUniform1ui(p.instance_id, shape.instance_id);
    glDrawElements(GL_TRIANGLES, geometry->index_count, GL_UNSIGNED_INT, nullptr);
    last_triangles += triangles;
  }
  if (edge_on_sampler_bound) glBindSampler(0, 0);
}

void Renderer::Impl::DrawSpheres(const Scene& scene, const Eigen::Isometry3d& X_CW, bool full) {
  if (ray_cast_spheres.empty()) return;
  const gl::ShadedProgram& p = Program(gl::Surface::kSphere, full, scene);
  glUseProgram(p.program.get());
  SetLight(p, scene, X_CW);
  glBindVertexArray(tag_quad.vertex_array.get());
  // The quads face the camera either way round; their fragments decide coverage themselves.
  glDisable(GL_CULL_FACE);
  for (std::size_t i : ray_cast_spheres) {
    const SceneShape& shape = scene.shapes[i];
    const Eigen::Vector3d centre_C = X_CW * shape.X_WS.translation();
    const double r = shape.radius_m, d = centre_C.norm();
    if (!InView(centre_C, r)) continue;
    // Square through the centre, facing the camera, just covering the cone of rays that touch
    // the sphere (half-width r d / sqrt(d^2 - r^2), 1 % wider for rounding).
    const Eigen::Vector3d w = centre_C / d;
    const Eigen::Vector3d e =
        std::abs(w.x()) < 0.6 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d u = w.cross(e).normalized(), v = w.cross(u);
    const double edge = 2.0 * 1.01 * r * d / std::sqrt(d * d - r * r);
    Eigen::Isometry3d X_CQ = Eigen::Isometry3d::Identity();
    X_CQ.linear() << u, v, w;
    X_CQ.translation() = centre_C;
    SetPose(p, X_CQ, Eigen::Vector3d(edge, edge, 1.0));
    glUniform3f(p.sphere_centre, static_cast<float>(centre_C.x()), static_cast<float>(centre_C.y()),
                static_cast<float>(centre_C.z()));
    glUniform1f(p.sphere_radius, static_cast<float>(r));
    SetMaterial(p, shape.material, scene.ambient_scale);
    if (full) glUniform1ui(p.instance_id, shape.instance_id);
    glDrawElements(GL_TRIANGLES, tag_quad.index_count, GL_UNSIGNED_INT, nullptr);
    last_triangles += tag_quad.index_count / 3;
  }
  glEnable(GL_CULL_FACE);
}

void Renderer::Impl::DrawTags(const Scene& scene, const Eigen::Isometry3d& X_CW, bool full) {
  if (scene.tags.empty()) return;
  const gl::ShadedProgram& p = Program(gl::Surface::kTagTextured, full, scene);
  glUseProgram(p.program.get());
  SetLight(p, scene, X_CW);
  glBindVertexArray(tag_quad.vertex_array.get());
  glActiveTexture(GL_TEXTURE0);
  // Pull tags slightly forward in the depth test only, so that they win against the surface
  // they are printed on even without a physical gap (the depth image keeps their true z).
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(-1.0f, -4.0f);
  bool edge_on_sampler_bound = false;
  for (const SceneTag& tag : scene.tags) {
    const double edge = tag.size_m * TagTotalWidthCells() / TagBlackWidthCells();
    const Eigen::Isometry3d X_CT = X_CW * tag.X_WT;
    // Skip tags outside the view, and tags seen from behind (their quad faces -z_T; face
    // culling would discard them), with a margin for the float arithmetic of the pipeline.
    const Eigen::Vector3d& centre_C = X_CT.translation();
    const Eigen::Vector3d front_C = -X_CT.linear().col(2);
    if (!InView(centre_C, edge * M_SQRT1_2) || (-centre_C).dot(front_C) < -1e-4 * centre_C.norm())
      continue;
    glBindTexture(GL_TEXTURE_2D, TagTexture(tag.tag_id));
    // Edge-on tags without the anisotropic filter, which could loop for hours on them.
    const bool edge_on =
        VanishingLineDistancePx(render_k, X_CT, edge) < kMinVanishingLineDistancePx;
    if (edge_on != edge_on_sampler_bound) {
      glBindSampler(0, edge_on ? edge_on_tag_sampler.get() : 0);
      edge_on_sampler_bound = edge_on;
    }
    SetPose(p, X_CT, Eigen::Vector3d(edge, edge, 1.0));
    SetMaterial(p, tag.material, scene.ambient_scale);
    glUniform1f(p.ink, tag.ink);
    if (full) glUniform1ui(p.instance_id, tag.instance_id);
    glDrawElements(GL_TRIANGLES, tag_quad.index_count, GL_UNSIGNED_INT, nullptr);
    last_triangles += tag_quad.index_count / 3;
  }
  if (edge_on_sampler_bound) glBindSampler(0, 0);
  glDisable(GL_POLYGON_OFFSET_FILL);
}

void Renderer::Impl::ReadColor(cv::Mat* rgb) {
  // Mesa copies RGBA8 to GL_RGBA without conversion; swizzling to BGR in OpenCV afterwards is
  // 1.6-1.7x faster than asking glReadPixels for GL_BGR (measured at 640x480 and 1280x720).
  Prepare(region.size(), CV_8UC4, &readback_rgba);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(region.x, region.y, region.width, region.height, GL_RGBA, GL_UNSIGNED_BYTE,
               readback_rgba.data);
  Prepare(region.size(), CV_8UC3, rgb);
  cv::cvtColor(readback_rgba, *rgb, cv::COLOR_RGBA2BGR);
}

void Renderer::Impl::ReadDepthAndMask(cv::Mat* depth, cv::Mat* mask) const {
  Prepare(region.size(), CV_32FC1, depth);
  Prepare(region.size(), CV_16UC1, mask);
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(region.x, region.y, region.width, region.height, GL_RED, GL_FLOAT, depth->data);
  glReadBuffer(GL_COLOR_ATTACHMENT2);
  glReadPixels(region.x, region.y, region.width, region.height, GL_RED_INTEGER, GL_UNSIGNED_SHORT,
               mask->data);
}

void Renderer::Impl::Finish(bool full, RenderedFrame* frame) {
  if (!full) {
    frame->depth.release();
    frame->mask.release();
  }
  // With distortion the region is the whole pinhole image, and the output is the whole image.
  frame->region =
      distortion ? cv::Rect(0, 0, camera.intrinsics.width, camera.intrinsics.height) : region;
  if (!distortion) return;
  distortion->RemapLinear(pinhole.rgb, &frame->rgb);
  if (full) {
    distortion->RemapNearest(pinhole.depth, &frame->depth);
    distortion->RemapNearest(pinhole.mask, &frame->mask);
  }
}

void Renderer::Impl::Render(const Scene& scene, const Eigen::Isometry3d& X_WC,
                            RenderOutputs outputs, const std::optional<cv::Rect>& wanted,
                            RenderedFrame* frame) {
  CheckInputs(scene, X_WC);
  SetRegion(wanted);
  const gl::CurrentScope current(context);
  ForgetUnusedMeshes();
  const bool full = outputs == RenderOutputs::kRgbDepthMask;
  Draw(scene, X_WC, full);
  // Read straight into the frame without distortion, into the pinhole images with it.
  RenderedFrame& target = distortion ? pinhole : *frame;
  ReadColor(&target.rgb);
  if (full) ReadDepthAndMask(&target.depth, &target.mask);
  gl::CheckGlError("rendering a frame");
  Finish(full, frame);
}

void Renderer::Impl::RenderExposure(std::span<const Scene> scenes,
                                    std::span<const Eigen::Isometry3d> X_WC, RenderOutputs outputs,
                                    const std::optional<cv::Rect>& wanted, RenderedFrame* frame) {
  if (scenes.empty() || scenes.size() != X_WC.size())
    throw vfg::Error(
        fmt::format("render exposure: needs as many camera poses as scenes (>= 1), "
                    "got {} scenes and {} poses",
                    scenes.size(), X_WC.size()));
  if (scenes.size() == 1) {
    Render(scenes[0], X_WC[0], outputs, wanted, frame);
    return;
  }
  for (std::size_t i = 0; i < scenes.size(); ++i) CheckInputs(scenes[i], X_WC[i]);
  SetRegion(wanted);
  const gl::CurrentScope current(context);
  ForgetUnusedMeshes();

  // Sum the sub-frames' colour in float; depth and mask from the middle one.
  const bool full = outputs == RenderOutputs::kRgbDepthMask;
  const std::size_t middle = scenes.size() / 2;
  RenderedFrame& target = distortion ? pinhole : *frame;
  accumulator.create(region.size(), CV_32FC3);
  accumulator.setTo(cv::Scalar::all(0));
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const bool full_here = full && i == middle;
    Draw(scenes[i], X_WC[i], full_here);
    ReadColor(&subframe_rgb);
    cv::accumulate(subframe_rgb, accumulator);
    if (full_here) ReadDepthAndMask(&target.depth, &target.mask);
  }
  gl::CheckGlError("rendering an exposure");
  Prepare(region.size(), CV_8UC3, &target.rgb);
  accumulator.convertTo(target.rgb, CV_8U, 1.0 / static_cast<double>(scenes.size()));
  Finish(full, frame);
}

Renderer::Renderer(const CameraConfig& camera, const RendererOptions& options)
    : impl_(std::make_unique<Impl>(camera, options)) {}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

Renderer::Impl& Renderer::impl() const {
  if (!impl_) throw vfg::Error("renderer used after it was moved from");
  return *impl_;
}

namespace {

// Marks a renderer busy for one call of its public API; a second thread entering meanwhile gets
// an error instead of a corrupted context.
class CallGuard {
 public:
  explicit CallGuard(std::atomic<bool>& in_call) : in_call_(in_call) {
    if (in_call_.exchange(true))
      throw vfg::Error(
          "renderer called from two threads at once (one renderer is for one thread at a time; "
          "give each thread its own)");
  }
  ~CallGuard() { in_call_.store(false); }
  CallGuard(const CallGuard&) = delete;
  CallGuard& operator=(const CallGuard&) = delete;

 private:
  std::atomic<bool>& in_call_;
};

}  // namespace

void Renderer::Render(const Scene& scene, const Eigen::Isometry3d& X_WC, RenderOutputs outputs,
                      RenderedFrame* frame, const std::optional<cv::Rect>& region) {
  if (frame == nullptr) throw vfg::Error("render: frame must not be null");
  Impl& i = impl();
  const CallGuard guard(i.in_call);
  i.Render(scene, X_WC, outputs, region, frame);
}

RenderedFrame Renderer::Render(const Scene& scene, const Eigen::Isometry3d& X_WC,
                               RenderOutputs outputs) {
  RenderedFrame frame;
  Render(scene, X_WC, outputs, &frame);
  return frame;
}

void Renderer::RenderExposure(std::span<const Scene> scenes,
                              std::span<const Eigen::Isometry3d> X_WC, RenderOutputs outputs,
                              RenderedFrame* frame, const std::optional<cv::Rect>& region) {
  if (frame == nullptr) throw vfg::Error("render exposure: frame must not be null");
  Impl& i = impl();
  const CallGuard guard(i.in_call);
  i.RenderExposure(scenes, X_WC, outputs, region, frame);
}

const Intrinsics& Renderer::intrinsics() const { return impl().camera.intrinsics; }
const Intrinsics& Renderer::render_intrinsics() const { return impl().render_k; }
const std::string& Renderer::gl_description() const { return impl().context.description(); }
int Renderer::cached_mesh_count() const { return static_cast<int>(impl().meshes.size()); }
int Renderer::last_triangle_count() const { return impl().last_triangles; }

std::vector<TimeUs> ExposureSubframeTimes(TimeUs t_capture_us, TimeUs exposure_us, int subframes) {
  if (subframes < 1 || exposure_us < 0)
    throw vfg::Error(
        fmt::format("exposure sub-frames: need n >= 1 and exposure >= 0, got {} and {}", subframes,
                    exposure_us));
  std::vector<TimeUs> times;
  times.reserve(static_cast<std::size_t>(subframes));
  for (int k = 0; k < subframes; ++k)
    times.push_back(t_capture_us + static_cast<TimeUs>(std::llround(
                                       (k + 0.5) * static_cast<double>(exposure_us) / subframes)));
  return times;
}

}  // namespace vfg::cam
