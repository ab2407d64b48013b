#include "camera/render/gl_resources.h"

#include <fmt/format.h>

#include <cstdlib>
#include <mutex>
#include <optional>

#include "core/error.h"

namespace vfg::cam::gl {
namespace {

// LP_NUM_THREADS as it stood when this process created its first context (Mesa's llvmpipe reads
// it once, when it creates its screen); empty optional until then.
std::mutex& ThreadSettingMutex() {
  static std::mutex m;
  return m;
}
std::optional<std::string>& ThreadSettingInEffect() {
  static std::optional<std::string> value;
  return value;
}

void ApplyThreadSetting(int lp_num_threads) {
  std::optional<std::string>& in_effect = ThreadSettingInEffect();
  const std::string wanted = std::to_string(lp_num_threads);
  if (in_effect) {
    if (lp_num_threads >= 0 && *in_effect != wanted)
      throw vfg::Error(fmt::format(
          "renderer asks for LP_NUM_THREADS={}, but this process already created an OSMesa "
          "context with LP_NUM_THREADS={} and Mesa reads it only once per process; give every "
          "renderer the same lp_num_threads (or -1 to accept the one in effect)",
          wanted, in_effect->empty() ? "<unset: one per CPU>" : *in_effect));
    return;
  }
  if (lp_num_threads >= 0) setenv("LP_NUM_THREADS", wanted.c_str(), 1);
  const char* env = std::getenv("LP_NUM_THREADS");
  in_effect = env != nullptr ? std::string(env) : std::string();
}

}  // namespace

std::mutex& ProcessGlMutex() {
  static std::mutex m;
  return m;
}

OsMesaContext::OsMesaContext(int major, int minor, int lp_num_threads) {
  {
    const std::lock_guard<std::mutex> lock(ThreadSettingMutex());
    ApplyThreadSetting(lp_num_threads);
    // Core profile, no depth/stencil in the context's own buffer (framebuffer objects have them).
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              0,
                              OSMESA_STENCIL_BITS,
                              0,
                              OSMESA_ACCUM_BITS,
                              0,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              major,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              minor,
                              0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
  }
  if (context_ == nullptr)
    throw vfg::Error(fmt::format(
        "OSMesa could not create an OpenGL {}.{} core-profile context (OSMesaCreateContextAttribs "
        "returned NULL). The camera renders off-screen with Mesa's llvmpipe through libOSMesa "
        "(Debian: libosmesa6); check that it is installed and supports this version.",
        major, minor));
  if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
    OSMesaDestroyContext(context_);
    context_ = nullptr;
    throw vfg::Error("OSMesa created a context but could not make it current (OSMesaMakeCurrent)");
  }
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  description_ = fmt::format("{} / {}", version ? version : "?", renderer ? renderer : "?");
}

OsMesaContext::~OsMesaContext() {
  if (context_ != nullptr) OSMesaDestroyContext(context_);
}

void OsMesaContext::MakeCurrent() {
  if (OSMesaGetCurrentContext() == context_) return;
  if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, 1, 1))
    throw vfg::Error("OSMesaMakeCurrent failed for the renderer's context");
}

void OsMesaContext::Release() noexcept {
  // OSMesaMakeCurrent(NULL, NULL, ...) unbinds whatever context is current on this thread.
  if (context_ != nullptr && OSMesaGetCurrentContext() == context_)
    OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
}

Object& Object::operator=(Object&& other) noexcept {
  if (this != &other) {
    Reset();
    kind_ = other.kind_;
    name_ = other.name_;
    other.name_ = 0;
  }
  return *this;
}

void Object::Reset() {
  if (name_ == 0) return;
  switch (kind_) {
    case ObjectKind::kBuffer:
      glDeleteBuffers(1, &name_);
      break;
    case ObjectKind::kVertexArray:
      glDeleteVertexArrays(1, &name_);
      break;
    case ObjectKind::kTexture:
      glDeleteTextures(1, &name_);
      break;
    case ObjectKind::kRenderbuffer:
      glDeleteRenderbuffers(1, &name_);
      break;
    case ObjectKind::kFramebuffer:
      glDeleteFramebuffers(1, &name_);
      break;
    case ObjectKind::kProgram:
      glDeleteProgram(name_);
      break;
    case ObjectKind::kShader:
      glDeleteShader(name_);
      break;
    case ObjectKind::kSampler:
      glDeleteSamplers(1, &name_);
      break;
  }
  name_ = 0;
}

Object Object::NewBuffer() {
  GLuint name = 0;
  glGenBuffers(1, &name);
  return Object(ObjectKind::kBuffer, name);
}

Object Object::NewVertexArray() {
  GLuint name = 0;
  glGenVertexArrays(1, &name);
  return Object(ObjectKind::kVertexArray, name);
}

Object Object::NewTexture() {
  GLuint name = 0;
  glGenTextures(1, &name);
  return Object(ObjectKind::kTexture, name);
}

Object Object::NewRenderbuffer() {
  GLuint name = 0;
  glGenRenderbuffers(1, &name);
  return Object(ObjectKind::kRenderbuffer, name);
}

Object Object::NewFramebuffer() {
  GLuint name = 0;
  glGenFramebuffers(1, &name);
  return Object(ObjectKind::kFramebuffer, name);
}

Object Object::NewSampler() {
  GLuint name = 0;
  glGenSamplers(1, &name);
  return Object(ObjectKind::kSampler, name);
}

void CheckGlError(const char* what) {
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR)
    throw vfg::Error(
        fmt::format("OpenGL error 0x{:04x} in {}", static_cast<unsigned>(error), what));
}

}  // namespace vfg::cam::gl
