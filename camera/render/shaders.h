#pragma once
// Private to camera/render: the GLSL programs. There are six variants, compiled from one source
// with preprocessor switches rather than uniform branches (a uniform branch around the texture
// fetch made llvmpipe 3x slower): plain surfaces, tag-textured surfaces and ray-cast spheres,
// each writing colour only or colour + depth + instance id.

#include "camera/render/gl_resources.h"

namespace vfg::cam::gl {

/// What a program draws.
enum class Surface {
  kPlain,        ///< triangles with vertex normals
  kTagTextured,  ///< the tag quad, albedo modulated by the tag texture
  kSphere,       ///< a camera-facing quad around a sphere, ray-cast per pixel (exact silhouette,
                 ///< normal and depth; writes gl_FragDepth)
};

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
  GLint instance_id = -1;               // uint (full outputs only)
  GLint tag_texture = -1;               // sampler2D (textured only)
  GLint ink = -1;                       // float (textured only)
  GLint sphere_centre = -1;             // vec3: sphere centre, camera frame (sphere only)
  GLint sphere_radius = -1;             // float (sphere only)
  GLint ndc_depth = -1;                 // vec2 (A, B): NDC depth = A + B / z (sphere only)
};

/// Compiles and links one variant; throws vfg::Error with the GLSL log on failure.
ShadedProgram BuildShadedProgram(Surface surface, bool full_outputs);

}  // namespace vfg::cam::gl
