#pragma once
// Private to camera/render: the GLSL programs. There are four variants, compiled from one source
// with preprocessor switches rather than uniform branches (a uniform branch around the texture
// fetch made llvmpipe 3x slower): plain or tag-textured surfaces, each writing colour only or
// colour + depth + instance id.

#include "camera/render/gl_resources.h"

namespace vfg::cam::gl {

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
};

/// Compiles and links one variant; throws vfg::Error with the GLSL log on failure.
ShadedProgram BuildShadedProgram(bool textured, bool full_outputs);

}  // namespace vfg::cam::gl
