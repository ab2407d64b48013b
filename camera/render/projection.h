#pragma once
// The one place where OpenCV's camera convention meets OpenGL's.
//
// Shapes are transformed into OpenCV's camera frame C (x right, y down, z forward) and this clip
// matrix takes them straight to OpenGL clip space; there is no separate GL eye frame. It maps
//   pixel u (OpenCV, centres at integers)  ->  GL window x = u + 0.5 (GL pixel centres at i + 0.5)
//   pixel v (OpenCV, row 0 at the top)     ->  GL window y = v + 0.5
// so GL's window row 0, which glReadPixels returns first, is image row 0: the readback needs no
// flip, and the image is exact in OpenCV's convention. The price is a mirror of GL's window y,
// under which triangles that are counter-clockwise seen from outside are clockwise on screen:
// the renderer culls with glFrontFace(GL_CW) (kFrontFacesAreClockwise below).

#include <Eigen/Core>

#include "camera/camera_model.h"

namespace vfg::cam {

/// Clip coordinates from OpenCV camera coordinates for a pinhole camera: x_clip = M (x, y, z, 1)
/// with w_clip = z, so that GL's rasteriser samples pixel (u, v) = (fx x/z + cx, fy y/z + cy)
/// and z in [near_m, far_m] maps to NDC depth [-1, 1].
Eigen::Matrix4d GlClipFromCamera(const Intrinsics& intrinsics, double near_m, double far_m);

/// With GlClipFromCamera, front faces (counter-clockwise seen from outside) are clockwise on
/// screen.
inline constexpr bool kFrontFacesAreClockwise = true;

}  // namespace vfg::cam
