#include "camera/render/shaders.h"

#include <fmt/format.h>

#include <string>
#include <vector>

#include "core/error.h"

namespace vfg::cam::gl {
namespace {

// Vertices go to OpenCV's camera frame, then to clip space with GlClipFromCamera.
constexpr const char* kVertexBody = R"(
layout(location = 0) in vec3 a_position_S;
layout(location = 1) in vec3 a_normal_S;
uniform mat4 u_camera_from_shape;
uniform mat3 u_normal_camera_from_shape;
uniform mat4 u_clip_from_camera;
out vec3 v_position_C;
out vec3 v_normal_C;
#ifdef TEXTURED
layout(location = 2) in vec2 a_uv;
out vec2 v_uv;
#endif
void main() {
  vec4 p_C = u_camera_from_shape * vec4(a_position_S, 1.0);
  v_position_C = p_C.xyz;
  v_normal_C = u_normal_camera_from_shape * a_normal_S;
#ifdef TEXTURED
  v_uv = a_uv;
#endif
  gl_Position = u_clip_from_camera * p_C;
}
)";

// Blinn-Phong with a key and a fill light (directional); depth is the camera-frame z, interpolated
// perspective-correctly, so it is exact for the drawn triangle. Spheres replace the interpolated
// point by the ray's hit on the true sphere.
constexpr const char* kFragmentBody = R"(
in vec3 v_position_C;
in vec3 v_normal_C;
uniform vec3 u_albedo;
uniform vec4 u_shading;
uniform vec3 u_to_light_C;
uniform float u_light_intensity;
uniform vec3 u_to_fill_C;
uniform float u_fill_intensity;
uniform mat4 u_shadow_from_camera;
uniform float u_shadow_normal_offset;
uniform sampler2DShadow u_shadow_map;
layout(location = 0) out vec4 o_color;
#ifdef TEXTURED
in vec2 v_uv;
uniform sampler2D u_tag;
uniform float u_ink;
#endif
#ifdef SPHERE
uniform vec3 u_sphere_centre_C;
uniform float u_sphere_radius;
uniform vec2 u_ndc_depth;
#endif
#ifdef FULL_OUTPUTS
uniform uint u_instance_id;
layout(location = 1) out float o_depth;
layout(location = 2) out uint o_instance;
#endif
void main() {
#ifdef SPHERE
  // Nearest hit of the pixel's ray with the sphere; q is the centre's offset from the ray.
  vec3 ray = normalize(v_position_C);
  float along = dot(ray, u_sphere_centre_C);
  vec3 q = u_sphere_centre_C - along * ray;
  float disc = u_sphere_radius * u_sphere_radius - dot(q, q);
  if (disc < 0.0) discard;
  vec3 p_C = (along - sqrt(disc)) * ray;
  vec3 n = (p_C - u_sphere_centre_C) / u_sphere_radius;
  gl_FragDepth = 0.5 * (u_ndc_depth.x + u_ndc_depth.y / p_C.z) + 0.5;
#else
  vec3 p_C = v_position_C;
  vec3 n = normalize(v_normal_C);
#endif
  vec3 to_eye = normalize(-p_C);
  vec3 albedo = u_albedo;
#ifdef DIFFUSE_MAP
  albedo *= texture(u_tag, v_uv).rgb;
#elif defined(TEXTURED)
  albedo *= mix(u_ink, 1.0, texture(u_tag, v_uv).r);
#endif
  float lambert = max(dot(n, u_to_light_C), 0.0);
  vec3 halfway = normalize(u_to_light_C + to_eye);
  float highlight = pow(max(dot(n, halfway), 0.0), u_shading.w) * step(1e-6, lambert);
  float key = u_light_intensity;
#ifdef SHADOWS
  {  // times 1 where the key light reaches p_C, 0 in its shadow
    // Looked up a little off the surface, along its normal: a surface the light grazes does not
    // shadow itself where it meets the texels of a neighbouring face.
    vec4 s = u_shadow_from_camera * vec4(p_C + u_shadow_normal_offset * n, 1.0);
    key *= texture(u_shadow_map, s.xyz);
  }
#endif
  vec3 lit = albedo * (u_shading.x + u_shading.y * key * lambert) +
             vec3(u_shading.z * key * highlight);
#ifdef FILL_LIGHT
  {
    float fill_lambert = max(dot(n, u_to_fill_C), 0.0);
    vec3 fill_halfway = normalize(u_to_fill_C + to_eye);
    float fill_highlight =
        pow(max(dot(n, fill_halfway), 0.0), u_shading.w) * step(1e-6, fill_lambert);
    lit += albedo * (u_shading.y * u_fill_intensity * fill_lambert) +
           vec3(u_shading.z * u_fill_intensity * fill_highlight);
  }
#endif
  o_color = vec4(lit, 1.0);
#ifdef FULL_OUTPUTS
  o_depth = p_C.z;
  o_instance = u_instance_id;
#endif
}
)";

constexpr const char* kDepthVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position_S;
uniform mat4 u_clip_from_shape;
void main() { gl_Position = u_clip_from_shape * vec4(a_position_S, 1.0); }
)";
constexpr const char* kDepthFragment = R"(#version 330 core
void main() {}
)";

Object Compile(GLenum stage, const std::string& source, const char* what) {
  Object shader(ObjectKind::kShader, glCreateShader(stage));
  const char* text = source.c_str();
  glShaderSource(shader.get(), 1, &text, nullptr);
  glCompileShader(shader.get());
  GLint ok = GL_FALSE;
  glGetShaderiv(shader.get(), GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetShaderiv(shader.get(), GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<std::size_t>(std::max(length, 1)), '\0');
    glGetShaderInfoLog(shader.get(), length, nullptr, log.data());
    throw vfg::Error(fmt::format("compiling the {} shader failed: {}", what, log.data()));
  }
  return shader;
}

Object Link(const Object& vertex, const Object& fragment) {
  Object program(ObjectKind::kProgram, glCreateProgram());
  const GLuint id = program.get();
  glAttachShader(id, vertex.get());
  glAttachShader(id, fragment.get());
  glLinkProgram(id);
  GLint ok = GL_FALSE;
  glGetProgramiv(id, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetProgramiv(id, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<std::size_t>(std::max(length, 1)), '\0');
    glGetProgramInfoLog(id, length, nullptr, log.data());
    throw vfg::Error(fmt::format("linking the shader program failed: {}", log.data()));
  }
  glDetachShader(id, vertex.get());
  glDetachShader(id, fragment.get());
  return program;
}

}  // namespace

DepthProgram BuildDepthProgram() {
  const Object vertex = Compile(GL_VERTEX_SHADER, kDepthVertex, "shadow-map vertex");
  const Object fragment = Compile(GL_FRAGMENT_SHADER, kDepthFragment, "shadow-map fragment");
  DepthProgram p;
  p.program = Link(vertex, fragment);
  p.clip_from_shape = glGetUniformLocation(p.program.get(), "u_clip_from_shape");
  CheckGlError("building the shadow-map program");
  return p;
}

ShadedProgram BuildShadedProgram(Surface surface, bool full_outputs, Lighting lighting) {
  // TEXTURED: texture coordinates and the tag texture; with DIFFUSE_MAP, the diffuse map instead.
  const char* surface_define = surface == Surface::kTagTextured ? "#define TEXTURED\n"
                               : surface == Surface::kSphere    ? "#define SPHERE\n"
                               : surface == Surface::kDiffuseMap
                                   ? "#define TEXTURED\n#define DIFFUSE_MAP\n"
                                   : "";
  const std::string header = fmt::format(
      "#version 330 core\n{}{}{}{}", surface_define, full_outputs ? "#define FULL_OUTPUTS\n" : "",
      lighting.fill ? "#define FILL_LIGHT\n" : "", lighting.shadows ? "#define SHADOWS\n" : "");
  const Object vertex = Compile(GL_VERTEX_SHADER, header + kVertexBody, "vertex");
  const Object fragment = Compile(GL_FRAGMENT_SHADER, header + kFragmentBody, "fragment");

  ShadedProgram p;
  p.program = Link(vertex, fragment);
  const GLuint id = p.program.get();

  p.camera_from_shape = glGetUniformLocation(id, "u_camera_from_shape");
  p.normal_camera_from_shape = glGetUniformLocation(id, "u_normal_camera_from_shape");
  p.clip_from_camera = glGetUniformLocation(id, "u_clip_from_camera");
  p.albedo = glGetUniformLocation(id, "u_albedo");
  p.shading = glGetUniformLocation(id, "u_shading");
  p.to_light_camera = glGetUniformLocation(id, "u_to_light_C");
  p.light_intensity = glGetUniformLocation(id, "u_light_intensity");
  p.to_fill_camera = glGetUniformLocation(id, "u_to_fill_C");
  p.fill_intensity = glGetUniformLocation(id, "u_fill_intensity");
  p.shadow_from_camera = glGetUniformLocation(id, "u_shadow_from_camera");
  p.shadow_map = glGetUniformLocation(id, "u_shadow_map");
  p.shadow_normal_offset = glGetUniformLocation(id, "u_shadow_normal_offset");
  p.instance_id = glGetUniformLocation(id, "u_instance_id");
  p.tag_texture = glGetUniformLocation(id, "u_tag");
  p.ink = glGetUniformLocation(id, "u_ink");
  p.sphere_centre = glGetUniformLocation(id, "u_sphere_centre_C");
  p.sphere_radius = glGetUniformLocation(id, "u_sphere_radius");
  p.ndc_depth = glGetUniformLocation(id, "u_ndc_depth");
  CheckGlError("building a shader program");
  return p;
}

}  // namespace vfg::cam::gl
