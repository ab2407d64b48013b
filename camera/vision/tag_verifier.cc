#include "camera/vision/tag_verifier.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "camera/opencv_camera.h"
#include "camera/tag_family.h"

namespace vfg::cam {
namespace {

// Samples along each edge, points across it, and how far across [cells of the tag's 8 x 8 black
// square]: 0.75 cells stays inside the one-cell black border ring and the one-cell white quiet
// zone on either side of the edge.
constexpr int kSamplesPerEdge = 12;
constexpr int kProfilePoints = 13;
constexpr int kLevelPoints = 3;
constexpr double kHalfWidthCells = 0.75;

// Bilinear interpolation of an 8-bit image; false outside the pixel centres' hull.
bool Bilinear(const cv::Mat& g, const cv::Point2d& p, double* value) {
  if (!(p.x >= 0.0 && p.y >= 0.0 && p.x <= g.cols - 1 && p.y <= g.rows - 1)) return false;
  const int x0 = std::min(static_cast<int>(p.x), g.cols - 2);
  const int y0 = std::min(static_cast<int>(p.y), g.rows - 2);
  const double fx = p.x - x0, fy = p.y - y0;
  const uchar* r0 = g.ptr<uchar>(y0);
  const uchar* r1 = g.ptr<uchar>(y0 + 1);
  *value =
      (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
  return true;
}

}  // namespace

TagEdgeVerifier::TagEdgeVerifier(const CameraConfig& camera)
    : k_(camera.intrinsics), d_(camera.distortion) {}

cv::Point2d TagEdgeVerifier::Distort(const cv::Point2d& ideal) const {
  if (d_.IsZero()) return ideal;
  // OpenCV's radial-tangential model on normalised coordinates.
  const double x = (ideal.x - k_.cx) / k_.fx, y = (ideal.y - k_.cy) / k_.fy;
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d_.k1 + r2 * (d_.k2 + r2 * d_.k3));
  const double xd = x * radial + 2.0 * d_.p1 * x * y + d_.p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + d_.p1 * (r2 + 2.0 * y * y) + 2.0 * d_.p2 * x * y;
  return {k_.fx * xd + k_.cx, k_.fy * yd + k_.cy};
}

void TagEdgeVerifier::Verify(const cv::Mat& grey, TagDetection* detection) const {
  EdgeCheck& out = detection->edge;
  out = EdgeCheck{};
  out.verified = true;
  if (grey.empty() || grey.type() != CV_8UC1) {
    out.max_offset_px = std::numeric_limits<double>::infinity();
    return;
  }

  // Corners in the undistorted image, where the edges are straight.
  std::array<cv::Point2d, 4> q = detection->corners;
  if (!d_.IsZero()) {
    const cv::Mat K = CameraMatrix(k_), D = DistortionVector(d_);
    std::vector<cv::Point2d> in(q.begin(), q.end()), ideal;
    cv::undistortPoints(
        in, ideal, K, D, cv::noArray(), K,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 1e-6));
    std::copy(ideal.begin(), ideal.end(), q.begin());
  }
  // The tag's own coordinates: its black square is [-4, 4]^2 cells, corners in detector order
  // (tag_layout.h): (-4, 4), (4, 4), (4, -4), (-4, -4). H maps them to the undistorted image, so
  // the profiles follow the tag's perspective.
  const double half = 0.5 * TagBlackWidthCells();
  const std::array<cv::Point2f, 4> square = {cv::Point2f(-half, half), cv::Point2f(half, half),
                                             cv::Point2f(half, -half), cv::Point2f(-half, -half)};
  std::array<cv::Point2f, 4> image;
  for (int i = 0; i < 4; ++i) image[i] = cv::Point2f(q[i]);
  const cv::Matx33d H = cv::getPerspectiveTransform(square.data(), image.data());
  const auto map = [&](double x, double y) {
    const cv::Vec3d p = H * cv::Vec3d(x, y, 1.0);
    return cv::Point2d(p[0] / p[2], p[1] / p[2]);
  };
  const double w = kHalfWidthCells;
  const double h = 2.0 * w / (kProfilePoints - 1);

  // Profile across the edge at each sample: black and white levels from its ends, and where the
  // step is, relative to the detected edge (+ outward), from the area under the normalised
  // profile (a step at c leaves w - c of the width white); c is converted from cells to pixels
  // with the local scale of H.
  struct EdgeSample {
    double t = 0.0, offset = 0.0, contrast = 0.0;
    bool inside = false;
  };
  std::array<std::array<EdgeSample, kSamplesPerEdge>, 4> samples;
  std::array<double, 4 * kSamplesPerEdge> contrasts;
  for (int e = 0; e < 4; ++e) {
    const cv::Point2d a(square[e]), b(square[(e + 1) % 4]);
    // Outward normal of this edge of the square (its midpoint direction from the centre).
    const cv::Point2d n = (a + b) * (1.0 / half) * 0.5;
    for (int k = 0; k < kSamplesPerEdge; ++k) {
      EdgeSample& s = samples[e][k];
      s.t = (k + 0.5) / kSamplesPerEdge;
      const cv::Point2d base = a + s.t * (b - a);
      std::array<double, kProfilePoints> v;
      s.inside = true;
      for (int j = 0; j < kProfilePoints && s.inside; ++j) {
        const cv::Point2d p = base + (-w + j * h) * n;
        s.inside = Bilinear(grey, Distort(map(p.x, p.y)), &v[j]);
      }
      if (s.inside) {
        double black = 0.0, white = 0.0;
        for (int j = 0; j < kLevelPoints; ++j) {
          black += v[j] / kLevelPoints;
          white += v[kProfilePoints - 1 - j] / kLevelPoints;
        }
        s.contrast = white - black;
        if (s.contrast > 0.0) {
          double area = 0.0;
          for (int j = 0; j < kProfilePoints; ++j) {
            const double u = std::clamp((v[j] - black) / s.contrast, 0.0, 1.0);
            area += (j == 0 || j == kProfilePoints - 1) ? 0.5 * u : u;
          }
          const double px_per_cell =
              cv::norm(map(base.x + n.x, base.y + n.y) - map(base.x, base.y));
          s.offset = (w - h * area) * px_per_cell;
        }
      }
      contrasts[e * kSamplesPerEdge + k] = s.inside ? s.contrast : 0.0;
    }
  }
  std::nth_element(contrasts.begin(), contrasts.begin() + contrasts.size() / 2, contrasts.end());
  out.contrast = contrasts[contrasts.size() / 2];

  // Every cell of the printed pattern, read as the mean of five points around its centre, must
  // be clearly black or white as the decoded id says.
  const cv::Mat pattern = TagPattern36h11(detection->id);
  const int cells = pattern.rows;
  const double first = -0.5 * cells + 0.5;  // tag coordinate of cell 0's centre
  std::vector<double> black_levels, white_levels, levels(static_cast<std::size_t>(cells * cells));
  bool all_inside = true;
  for (int r = 0; r < cells; ++r) {
    for (int c = 0; c < cells; ++c) {
      double sum = 0.0;
      for (const cv::Point2d& o : {cv::Point2d(0, 0), cv::Point2d(0.25, 0), cv::Point2d(-0.25, 0),
                                   cv::Point2d(0, 0.25), cv::Point2d(0, -0.25)}) {
        double v = 0.0;
        all_inside =
            all_inside && Bilinear(grey, Distort(map(first + c + o.x, first + r + o.y)), &v);
        sum += v / 5.0;
      }
      levels[static_cast<std::size_t>(r * cells + c)] = sum;
      (pattern.at<uchar>(r, c) > 127 ? white_levels : black_levels).push_back(sum);
    }
  }
  if (!all_inside) {
    out.cell_mismatches = cells * cells;
  } else {
    const auto median = [](std::vector<double> v) {
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      return v[v.size() / 2];
    };
    const double lo = median(black_levels), hi = median(white_levels);
    const double mid = 0.5 * (lo + hi), margin = 0.25 * (hi - lo);
    for (int r = 0; r < cells; ++r)
      for (int c = 0; c < cells; ++c) {
        const double v = levels[static_cast<std::size_t>(r * cells + c)];
        const bool clear = pattern.at<uchar>(r, c) > 127 ? v >= mid + margin : v <= mid - margin;
        out.cell_mismatches += !clear || hi - lo <= 0.0;
      }
  }

  // Per edge: the fraction of samples with a clear step, and a line fitted to the step's offset
  // along the edge, read at the edge's two ends (the corners).
  out.support = 1.0;
  std::vector<double> residuals;
  residuals.reserve(4 * kSamplesPerEdge);
  for (int e = 0; e < 4; ++e) {
    double n = 0, st = 0, so = 0, stt = 0, sto = 0;
    for (const EdgeSample& s : samples[e]) {
      if (!s.inside || s.contrast <= 0.0 || s.contrast < 0.5 * out.contrast) continue;
      const double t = s.t - 0.5;
      n += 1, st += t, so += s.offset, stt += t * t, sto += t * s.offset;
    }
    out.support = std::min(out.support, n / kSamplesPerEdge);
    if (n < 3) {
      out.max_offset_px = std::numeric_limits<double>::infinity();
      continue;
    }
    const double slope = (n * sto - st * so) / (n * stt - st * st);
    const double mean = (so - slope * st) / n;
    out.max_offset_px =
        std::max({out.max_offset_px, std::abs(mean - 0.5 * slope), std::abs(mean + 0.5 * slope)});
    for (const EdgeSample& s : samples[e]) {
      if (!s.inside || s.contrast <= 0.0 || s.contrast < 0.5 * out.contrast) continue;
      residuals.push_back(std::abs(s.offset - mean - slope * (s.t - 0.5)));
      out.max_residual_px = std::max(out.max_residual_px, residuals.back());
    }
  }
  if (!residuals.empty()) {
    std::nth_element(residuals.begin(), residuals.begin() + residuals.size() / 2, residuals.end());
    out.residual_sigma_px = 1.4826 * residuals[residuals.size() / 2];
  }
}

}  // namespace vfg::cam
