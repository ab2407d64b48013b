#pragma once
// Private to camera/render: the GLSL programs. The variants are compiled from one source with
// preprocessor switches rather than uniform branches (a uniform branch around the texture fetch
// made llvmpipe 3x slower, and one around the fill light 10-40 % slower): plain surfaces,
// tag-textured surfaces, surfaces with a diffuse map and ray-cast spheres, each writing colour only
// or colour + depth + instance id, each with or without the fill light and the key light's shadows.

#include "camera/render/gl_resources.h"

namespace vfg::cam::gl {

/// What a program draws.
enum class Surface {
  kPlain,        ///< triangles with vertex normals
  kTagTextured,  ///< the tag quad, albedo modulated by the tag texture
  kSphere,       ///< a camera-facing quad around a sphere, ray-cast per pixel (exact silhouette,
                 ///< normal and depth; writes gl_FragDepth)
  kDiffuseMap,   ///< triangles with texture coordinates, albedo times the diffuse map's texel
};
inline constexpr int kSurfaces = 4;

/// A linked program and the locations of its uniforms (-1 where a variant lacks one).
struct ShadedProgram {
  Object program;
  GLint camera_from_shape = -1;         // mat4: shape frame -> OpenCV camera frame (with scale)
  GLint normal_camera_from_shape = -1;  // mat3: inverse transpose of its linear part
  GLint clip_from_camera = -1;          // mat4: GlClipFromCamera
  GLint albedo = -1;                    // vec3
  GLint shading = -1;                   // vec4: ambient, diffuse, specular, shininess
  GLint to_light_camera = -1;           // vec3: unit direction toward the light, camera frame
  GLint light_intensity = -1;           // float
  GLint to_fill_camera = -1;            // vec3: unit direction toward the fill light, camera frame
  GLint fill_intensity = -1;            // float (0: no fill light)
  GLint shadow_from_camera = -1;        // mat4: camera frame -> shadow map [0, 1]^3
  GLint shadow_map = -1;                // sampler2DShadow (texture unit 1)
  GLint shadow_normal_offset = -1;      // float: lookup offset along the normal [m]
  GLint instance_id = -1;               // uint (full outputs only)
  GLint tag_texture = -1;               // sampler2D: the tag texture or the diffuse map (unit 0)
  GLint ink = -1;                       // float (tag only)
  GLint sphere_centre = -1;             // vec3: sphere centre, camera frame (sphere only)
  GLint sphere_radius = -1;             // float (sphere only)
  GLint ndc_depth = -1;                 // vec2 (A, B): NDC depth = A + B / z (sphere only)
};

/// The lighting a variant computes beyond the key light and the ambient term.
struct Lighting {
  bool fill = false;     ///< a fill light
  bool shadows = false;  ///< the key light's shadow map
  int Index() const { return (fill ? 1 : 0) + (shadows ? 2 : 0); }
};
inline constexpr int kLightingVariants = 4;

/// Compiles and links one variant; throws vfg::Error with the GLSL log on failure.
ShadedProgram BuildShadedProgram(Surface surface, bool full_outputs, Lighting lighting);

/// The depth-only program of the shadow map: positions through one matrix, no colour.
struct DepthProgram {
  Object program;
  GLint clip_from_shape = -1;  // mat4: shape frame (with scale) -> the light's clip space
};
DepthProgram BuildDepthProgram();

/// Texture unit of the shadow map (the tag texture and the diffuse map use unit 0).
inline constexpr int kShadowMapUnit = 1;

}  // namespace vfg::cam::gl
