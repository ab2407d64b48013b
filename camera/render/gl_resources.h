#pragma once
// Private to camera/render: the OSMesa context and OpenGL object handles as RAII types. This is
// the only header that includes OSMesa/GL headers; it is included by .cc files only.

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <array>
#include <cstdint>
#include <mutex>
#include <string>

namespace vfg::cam::gl {

/// An OSMesa (llvmpipe) OpenGL core-profile context. Rendering goes into framebuffer objects;
/// the context's own 1x1 buffer only exists because OSMesaMakeCurrent needs one.
///
/// Binding: the context is current on a thread only between MakeCurrent() and Release() (use
/// CurrentScope), never left current after its owner's call returns. That is what lets a context
/// be created, used and destroyed on different threads: Mesa keeps the current context in a
/// thread-local pointer, and OSMesaDestroyContext unbinds it only on the destroying thread, so a
/// context destroyed while still current on another thread leaves that thread a dangling current
/// context, which the thread's next OSMesaMakeCurrent flushes (a jump through freed memory; see
/// tests/camera/render/renderer_threads_test.cc).
class OsMesaContext {
 public:
  /// Creates a core context of at least version major.minor and leaves it current on the calling
  /// thread, for the owner to set up its objects (then Release()). `lp_num_threads` >= 0 sets
  /// LP_NUM_THREADS before the process's first context (Mesa reads it once per process); < 0
  /// leaves the environment alone. Throws vfg::Error with the reason if there is no context, or
  /// if an earlier context already fixed a different thread count.
  OsMesaContext(int major, int minor, int lp_num_threads);
  /// Destroys the context (from any thread, if it is current on no other thread).
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  /// Makes this context current on the calling thread (no-op if it already is).
  void MakeCurrent();
  /// Leaves no OSMesa context current on the calling thread if this one is (else a no-op).
  void Release() noexcept;
  /// GL_VERSION and GL_RENDERER strings, e.g. "4.5 (Core Profile) Mesa 22.3.6 / llvmpipe ...".
  const std::string& description() const { return description_; }

 private:
  OSMesaContext context_ = nullptr;
  std::array<std::uint8_t, 4> buffer_{};
  std::string description_;
};

/// The one lock under which every OSMesa/OpenGL call of the process runs (context creation, use
/// and destruction). Mesa 22.3's llvmpipe crashed with two contexts drawing on two threads at once
/// (a segfault inside glDrawElements on one thread while the other waited in glReadPixels for
/// llvmpipe's screen-wide rasteriser; 1 run in 20 of the dataset test), and that rasteriser is
/// shared by all contexts of a process anyway (lp_screen.c: screen->rast, lp_setup.c:
/// rast_mutex), so serialising the calls costs only the overlap of vertex setup and readback.
std::mutex& ProcessGlMutex();

/// Holds the process's GL lock and makes a context current on the calling thread for the scope's
/// life; releases the context and then the lock at the end of the scope, also when unwinding.
class CurrentScope {
 public:
  explicit CurrentScope(OsMesaContext& context) : lock_(ProcessGlMutex()), context_(context) {
    context_.MakeCurrent();
  }
  ~CurrentScope() { context_.Release(); }
  CurrentScope(const CurrentScope&) = delete;
  CurrentScope& operator=(const CurrentScope&) = delete;

 private:
  std::lock_guard<std::mutex> lock_;
  OsMesaContext& context_;
};

/// A member to declare right after an OsMesaContext and before the GL objects of the same owner:
/// members are destroyed in reverse order, so the owner's destructor makes the context current,
/// the GL objects are deleted in it, this releases it, and then the context is destroyed.
class ReleaseBeforeDestruction {
 public:
  explicit ReleaseBeforeDestruction(OsMesaContext& context) : context_(context) {}
  ~ReleaseBeforeDestruction() { context_.Release(); }
  ReleaseBeforeDestruction(const ReleaseBeforeDestruction&) = delete;
  ReleaseBeforeDestruction& operator=(const ReleaseBeforeDestruction&) = delete;

 private:
  OsMesaContext& context_;
};

/// Kinds of GL object names, each with its own delete call.
enum class ObjectKind {
  kBuffer,
  kVertexArray,
  kTexture,
  kRenderbuffer,
  kFramebuffer,
  kProgram,
  kShader,
  kSampler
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
  static Object NewSampler();

 private:
  ObjectKind kind_ = ObjectKind::kBuffer;
  GLuint name_ = 0;
};

/// Throws vfg::Error naming `what` if glGetError reports an error.
void CheckGlError(const char* what);

}  // namespace vfg::cam::gl
