#include "synthetic_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>

#include "camera/opencv_camera.h"
#include "camera/tag_family.h"

namespace vfg::cam::testing {
namespace {

// Whether p lies inside the convex polygon (either winding).
bool InsideConvex(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  int sign = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
    const double cross = (b - a).x() * (p - a).y() - (b - a).y() * (p - a).x();
    const int s = cross > 0 ? 1 : (cross < 0 ? -1 : 0);
    if (s == 0) continue;
    if (sign == 0) sign = s;
    if (s != sign) return false;
  }
  return true;
}

}  // namespace

void AddTag(SyntheticScene* scene, int id, double size_m, const Eigen::Isometry3d& X_CT,
            TagShade shade) {
  const cv::Mat pattern = TagPattern36h11(id);
  cv::Mat texture(pattern.size(), CV_8UC1);
  for (int r = 0; r < pattern.rows; ++r)
    for (int c = 0; c < pattern.cols; ++c)
      texture.at<uchar>(r, c) =
          cv::saturate_cast<uchar>(pattern.at<uchar>(r, c) > 127 ? shade.white : shade.black);
  // The pattern's total width spans TotalWidth / BlackWidth times the black square.
  const double half = 0.5 * size_m * TagTotalWidthCells() / TagBlackWidthCells();
  SyntheticQuad q;
  q.X_CQ = X_CT;
  q.x_range = {-half, half};
  q.y_range = {-half, half};
  q.texture = texture;
  scene->quads.push_back(q);
}

SyntheticScene ObjectScene(const TagLayout& layout, const Eigen::Isometry3d& X_CO, double face_grey,
                           TagShade shade) {
  SyntheticScene scene;
  for (const ObjectFace& f : layout.faces) {
    // Face frame with z into the solid: x = u, y = z x x, so y = -v.
    Eigen::Isometry3d X_OQ = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d z = -f.normal;
    X_OQ.linear().col(0) = f.u_axis;
    X_OQ.linear().col(1) = z.cross(f.u_axis);
    X_OQ.linear().col(2) = z;
    X_OQ.translation() = f.origin;
    SyntheticQuad q;
    q.X_CQ = X_CO * X_OQ;
    const Eigen::Vector2d u_range = f.u_range.value_or(Eigen::Vector2d(-1, 1));
    const Eigen::Vector2d v_range = f.v_range.value_or(Eigen::Vector2d(-1, 1));
    q.x_range = u_range;
    q.y_range = {-v_range[1], -v_range[0]};
    if (!f.outline.empty()) {
      // Polygonal face (an end cap): its outline, and ranges that bound it.
      q.x_range = {1e9, -1e9};
      q.y_range = {1e9, -1e9};
      for (const Eigen::Vector2d& uv : f.outline) {
        const Eigen::Vector2d xy(uv.x(), -uv.y());
        q.outline.push_back(xy);
        q.x_range = {std::min(q.x_range[0], xy.x()), std::max(q.x_range[1], xy.x())};
        q.y_range = {std::min(q.y_range[0], xy.y()), std::max(q.y_range[1], xy.y())};
      }
    }
    q.grey = face_grey;
    scene.quads.push_back(q);
  }
  for (const TagPlacement& t : layout.tags) AddTag(&scene, t.id, t.size_m, X_CO * t.X_OT, shade);
  return scene;
}

SyntheticCamera::SyntheticCamera(const CameraConfig& camera, int supersample)
    : camera_(camera), s_(supersample) {
  if (camera_.distortion.IsZero()) return;
  // Undistort the centre of every sub-pixel sample once; fixed-point iterations converge
  // geometrically for moderate distortion (checked by the generator's own test).
  const int w = camera_.intrinsics.width * s_, h = camera_.intrinsics.height * s_;
  std::vector<cv::Point2d> samples;
  samples.reserve(static_cast<std::size_t>(w) * h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) samples.emplace_back((i + 0.5) / s_ - 0.5, (j + 0.5) / s_ - 0.5);
  std::vector<cv::Point2d> ideal;
  cv::undistortPoints(samples, ideal, CameraMatrix(camera_.intrinsics),
                      DistortionVector(camera_.distortion), cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT, 40, 0.0));
  rays_.resize(ideal.size());
  for (std::size_t k = 0; k < ideal.size(); ++k)
    rays_[k] = Eigen::Vector2f(static_cast<float>(ideal[k].x), static_cast<float>(ideal[k].y));
}

Eigen::Vector2d SyntheticCamera::Ray(int i, int j) const {
  if (!rays_.empty()) {
    const Eigen::Vector2f& r =
        rays_[static_cast<std::size_t>(j) * camera_.intrinsics.width * s_ + i];
    return r.cast<double>();
  }
  const Intrinsics& k = camera_.intrinsics;
  return {((i + 0.5) / s_ - 0.5 - k.cx) / k.fx, ((j + 0.5) / s_ - 0.5 - k.cy) / k.fy};
}

cv::Point2d SyntheticCamera::Project(const Eigen::Vector3d& p_C) const {
  std::vector<cv::Point3d> in{{p_C.x(), p_C.y(), p_C.z()}};
  std::vector<cv::Point2d> out;
  cv::projectPoints(in, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), CameraMatrix(camera_.intrinsics),
                    DistortionVector(camera_.distortion), out);
  return out[0];
}

cv::Mat SyntheticCamera::Render(const SyntheticScene& scene) const {
  const int W = camera_.intrinsics.width, H = camera_.intrinsics.height;
  const int w = W * s_, h = H * s_;
  std::vector<float> depth(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::infinity());
  std::vector<float> value(depth.size(), static_cast<float>(scene.background));

  for (const SyntheticQuad& q : scene.quads) {
    const Eigen::Matrix3d R = q.X_CQ.linear();
    const Eigen::Vector3d o = q.X_CQ.translation();
    const Eigen::Vector3d n = R.col(2);
    // Pixel bounding box of the quad from points along its edges (exact enough under moderate
    // distortion with a 2 px margin); a quad reaching behind the camera covers the whole image.
    int i0 = 0, i1 = w - 1, j0 = 0, j1 = h - 1;
    bool in_front = true;
    double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
    const Eigen::Vector2d xs = q.x_range, ys = q.y_range;
    for (int e = 0; e < 4 && in_front; ++e) {
      for (int k = 0; k <= 16; ++k) {
        const double t = k / 16.0;
        Eigen::Vector3d p_Q;
        if (e == 0) p_Q = {xs[0] + t * (xs[1] - xs[0]), ys[0], 0};
        if (e == 1) p_Q = {xs[1], ys[0] + t * (ys[1] - ys[0]), 0};
        if (e == 2) p_Q = {xs[1] - t * (xs[1] - xs[0]), ys[1], 0};
        if (e == 3) p_Q = {xs[0], ys[1] - t * (ys[1] - ys[0]), 0};
        const Eigen::Vector3d p_C = q.X_CQ * p_Q;
        if (p_C.z() < 1e-3) {
          in_front = false;
          break;
        }
        const cv::Point2d px = Project(p_C);
        umin = std::min(umin, px.x), umax = std::max(umax, px.x);
        vmin = std::min(vmin, px.y), vmax = std::max(vmax, px.y);
      }
    }
    if (in_front) {
      const auto clampi = [](double x, int hi) {
        return static_cast<int>(std::clamp(x, 0.0, static_cast<double>(hi)));
      };
      i0 = clampi(std::floor((umin - 2.0 + 0.5) * s_), w - 1);
      i1 = clampi(std::ceil((umax + 2.0 + 0.5) * s_), w - 1);
      j0 = clampi(std::floor((vmin - 2.0 + 0.5) * s_), h - 1);
      j1 = clampi(std::ceil((vmax + 2.0 + 0.5) * s_), h - 1);
      if (umax < -3.0 || vmax < -3.0 || umin > W + 2.0 || vmin > H + 2.0) continue;
    }

    // Ray-plane intersection per sample, nearest hit wins.
    const double n_dot_o = n.dot(o);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const Eigen::Vector2d r = Ray(i, j);
        const Eigen::Vector3d d(r.x(), r.y(), 1.0);
        const double denom = n.dot(d);
        if (std::abs(denom) < 1e-12) continue;
        const double t = n_dot_o / denom;
        const std::size_t idx = static_cast<std::size_t>(j) * w + i;
        if (t <= 0.0 || t >= depth[idx]) continue;
        const Eigen::Vector3d p_Q = R.transpose() * (t * d - o);
        if (p_Q.x() < xs[0] || p_Q.x() >= xs[1] || p_Q.y() < ys[0] || p_Q.y() >= ys[1]) continue;
        if (!q.outline.empty() && !InsideConvex(q.outline, p_Q.head<2>())) continue;
        float v = static_cast<float>(scene.back_face_grey);
        if (denom > 0.0) {
          v = static_cast<float>(q.grey);
          if (!q.texture.empty()) {
            const int c =
                std::min(q.texture.cols - 1,
                         static_cast<int>((p_Q.x() - xs[0]) / (xs[1] - xs[0]) * q.texture.cols));
            const int rr =
                std::min(q.texture.rows - 1,
                         static_cast<int>((p_Q.y() - ys[0]) / (ys[1] - ys[0]) * q.texture.rows));
            v = q.texture.at<uchar>(rr, c);
          }
        }
        depth[idx] = static_cast<float>(t);
        value[idx] = v;
      }
    }
  }

  // Box filter: each pixel is the mean of its S x S samples.
  cv::Mat image(H, W, CV_8UC1);
  const double inv = 1.0 / (s_ * s_);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      double sum = 0.0;
      for (int b = 0; b < s_; ++b) {
        const float* row = &value[static_cast<std::size_t>(y * s_ + b) * w + x * s_];
        for (int a = 0; a < s_; ++a) sum += row[a];
      }
      image.at<uchar>(y, x) = cv::saturate_cast<uchar>(sum * inv);
    }
  }
  return image;
}

}  // namespace vfg::cam::testing
