#pragma once
// Private to camera/render: the OSMesa context and OpenGL object handles as RAII types. This is
// the only header that includes OSMesa/GL headers; it is included by .cc files only.

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <array>
#include <cstdint>
#include <string>

namespace vfg::cam::gl {

/// An OSMesa (llvmpipe) OpenGL core-profile context. Rendering goes into framebuffer objects;
/// the context's own 1x1 buffer only exists because OSMesaMakeCurrent needs one.
class OsMesaContext {
 public:
  /// Creates a core context of at least version major.minor. `lp_num_threads` >= 0 sets
  /// LP_NUM_THREADS before the process's first context (Mesa reads it once per process); < 0
  /// leaves the environment alone. Throws vfg::Error with the reason if there is no context, or
  /// if an earlier context already fixed a different thread count.
  OsMesaContext(int major, int minor, int lp_num_threads);
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  /// Makes this context current on the calling thread (no-op if it already is).
  void MakeCurrent();
  /// GL_VERSION and GL_RENDERER strings, e.g. "4.5 (Core Profile) Mesa 22.3.6 / llvmpipe ...".
  const std::string& description() const { return description_; }

 private:
  OSMesaContext context_ = nullptr;
  std::array<std::uint8_t, 4> buffer_{};
  std::string description_;
};

/// Kinds of GL object names, each with its own delete call.
enum class ObjectKind {
  kBuffer,
  kVertexArray,
  kTexture,
  kRenderbuffer,
  kFramebuffer,
  kProgram,
  kShader
};

/// Owns one GL object name; deletes it on destruction (the owning context must be current).
class Object {
 public:
  Object() = default;
  Object(ObjectKind kind, GLuint name) : kind_(kind), name_(name) {}
  ~Object() { Reset(); }
  Object(Object&& other) noexcept : kind_(other.kind_), name_(other.name_) { other.name_ = 0; }
  Object& operator=(Object&& other) noexcept;
  Object(const Object&) = delete;
  Object& operator=(const Object&) = delete;

  GLuint get() const { return name_; }
  void Reset();

  static Object NewBuffer();
  static Object NewVertexArray();
  static Object NewTexture();
  static Object NewRenderbuffer();
  static Object NewFramebuffer();

 private:
  ObjectKind kind_ = ObjectKind::kBuffer;
  GLuint name_ = 0;
};

/// Throws vfg::Error naming `what` if glGetError reports an error.
void CheckGlError(const char* what);

}  // namespace vfg::cam::gl
