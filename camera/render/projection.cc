#include "camera/render/projection.h"

namespace vfg::cam {

Eigen::Matrix4d GlClipFromCamera(const Intrinsics& k, double near_m, double far_m) {
  // NDC x = 2 (u + 0.5) / W - 1 with u = fx x / z + cx, times w_clip = z (same for y with v, H).
  const double W = k.width, H = k.height;
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  M(0, 0) = 2.0 * k.fx / W;
  M(0, 2) = 2.0 * (k.cx + 0.5) / W - 1.0;
  M(1, 1) = 2.0 * k.fy / H;
  M(1, 2) = 2.0 * (k.cy + 0.5) / H - 1.0;
  // NDC z = A + B / z: -1 at the near plane, +1 at the far plane.
  M(2, 2) = (far_m + near_m) / (far_m - near_m);
  M(2, 3) = -2.0 * far_m * near_m / (far_m - near_m);
  M(3, 2) = 1.0;
  return M;
}

}  // namespace vfg::cam
