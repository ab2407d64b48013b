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

// OpenCV's radial-tangential model applied to an ideal (undistorted) pixel.
cv::Point2d DistortPixel(const Intrinsics& k, const Distortion& d, const cv::Point2d& ideal) {
  if (d.IsZero()) return ideal;
  const double x = (ideal.x - k.cx) / k.fx, y = (ideal.y - k.cy) / k.fy;
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  const double xd = x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y;
  return {k.fx * xd + k.cx, k.fy * yd + k.cy};
}

// The tag's own coordinates (its black square is [-4, 4]^2 cells, corners in detector order
// (tag_layout.h): (-4, 4), (4, 4), (4, -4), (-4, -4)) to image pixels, through the homography H
// onto the undistorted corners (so profiles follow the tag's perspective), then the lens.
class TagToImage {
 public:
  TagToImage(const std::array<cv::Point2d, 4>& ideal_corners, const Intrinsics& k,
             const Distortion& d)
      : k_(k), d_(d) {
    const double half = 0.5 * TagBlackWidthCells();
    square_ = {cv::Point2f(-half, half), cv::Point2f(half, half), cv::Point2f(half, -half),
               cv::Point2f(-half, -half)};
    std::array<cv::Point2f, 4> image;
    for (int i = 0; i < 4; ++i) image[i] = cv::Point2f(ideal_corners[i]);
    H_ = cv::getPerspectiveTransform(square_.data(), image.data());
  }
  // Undistorted pixel of tag point (x, y).
  cv::Point2d Ideal(double x, double y) const {
    const cv::Vec3d p = H_ * cv::Vec3d(x, y, 1.0);
    return cv::Point2d(p[0] / p[2], p[1] / p[2]);
  }
  // Pixel of tag point (x, y) in the (distorted) image.
  cv::Point2d operator()(double x, double y) const { return DistortPixel(k_, d_, Ideal(x, y)); }
  const std::array<cv::Point2f, 4>& square() const { return square_; }

 private:
  Intrinsics k_;
  Distortion d_;
  std::array<cv::Point2f, 4> square_;
  cv::Matx33d H_;
};

// One profile across an edge: where along it (0..1), the step's offset from the detected edge
// [px, + outward], its contrast, and whether all its points were inside the image.
struct EdgeSample {
  double t = 0.0, offset = 0.0, contrast = 0.0;
  bool inside = false;
};
using EdgeSamples = std::array<std::array<EdgeSample, kSamplesPerEdge>, 4>;

// The profile across the edge through `base` along the outward normal n: black and white levels
// from its ends, and where the step is, from the area under the normalised profile (a step at c
// leaves w - c of the width white); c is converted from cells to pixels with H's local scale.
EdgeSample SampleAcross(const cv::Mat& grey, const TagToImage& map, const cv::Point2d& base,
                        const cv::Point2d& n, double t) {
  const double w = kHalfWidthCells;
  const double h = 2.0 * w / (kProfilePoints - 1);
  EdgeSample s;
  s.t = t;
  std::array<double, kProfilePoints> v;
  s.inside = true;
  for (int j = 0; j < kProfilePoints && s.inside; ++j) {
    const cv::Point2d p = base + (-w + j * h) * n;
    s.inside = Bilinear(grey, map(p.x, p.y), &v[j]);
  }
  if (!s.inside) return s;
  double black = 0.0, white = 0.0;
  for (int j = 0; j < kLevelPoints; ++j) {
    black += v[j] / kLevelPoints;
    white += v[kProfilePoints - 1 - j] / kLevelPoints;
  }
  s.contrast = white - black;
  if (s.contrast <= 0.0) return s;
  double area = 0.0;
  for (int j = 0; j < kProfilePoints; ++j) {
    const double u = std::clamp((v[j] - black) / s.contrast, 0.0, 1.0);
    area += (j == 0 || j == kProfilePoints - 1) ? 0.5 * u : u;
  }
  const double px_per_cell =
      cv::norm(map.Ideal(base.x + n.x, base.y + n.y) - map.Ideal(base.x, base.y));
  s.offset = (w - h * area) * px_per_cell;
  return s;
}

// Profiles along all four edges; returns their median contrast (0 for profiles outside).
double SampleEdges(const cv::Mat& grey, const TagToImage& map, EdgeSamples* samples) {
  std::array<double, 4 * kSamplesPerEdge> contrasts;
  const double half = 0.5 * TagBlackWidthCells();
  for (int e = 0; e < 4; ++e) {
    const cv::Point2d a(map.square()[e]), b(map.square()[(e + 1) % 4]);
    // Outward normal of this edge of the square (its midpoint direction from the centre).
    const cv::Point2d n = (a + b) * (1.0 / half) * 0.5;
    for (int k = 0; k < kSamplesPerEdge; ++k) {
      const double t = (k + 0.5) / kSamplesPerEdge;
      EdgeSample& s = (*samples)[e][k];
      s = SampleAcross(grey, map, a + t * (b - a), n, t);
      contrasts[e * kSamplesPerEdge + k] = s.inside ? s.contrast : 0.0;
    }
  }
  std::nth_element(contrasts.begin(), contrasts.begin() + contrasts.size() / 2, contrasts.end());
  return contrasts[contrasts.size() / 2];
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Cells of tag `id`'s printed pattern that are not clearly black or white as the pattern says
// (each read as the mean of five points around its centre); all of them if any is outside.
int CellMismatches(const cv::Mat& grey, const TagToImage& map, int id) {
  const cv::Mat pattern = TagPattern36h11(id);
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
        all_inside = all_inside && Bilinear(grey, map(first + c + o.x, first + r + o.y), &v);
        sum += v / 5.0;
      }
      levels[static_cast<std::size_t>(r * cells + c)] = sum;
      (pattern.at<uchar>(r, c) > 127 ? white_levels : black_levels).push_back(sum);
    }
  }
  if (!all_inside) return cells * cells;
  const double lo = Median(black_levels), hi = Median(white_levels);
  const double mid = 0.5 * (lo + hi), margin = 0.25 * (hi - lo);
  int mismatches = 0;
  for (int r = 0; r < cells; ++r)
    for (int c = 0; c < cells; ++c) {
      const double v = levels[static_cast<std::size_t>(r * cells + c)];
      const bool clear = pattern.at<uchar>(r, c) > 127 ? v >= mid + margin : v <= mid - margin;
      mismatches += !clear || hi - lo <= 0.0;
    }
  return mismatches;
}

// Per edge: the fraction of samples with a clear step, and a line fitted to the step's offset
// along the edge, read at the edge's two ends (the corners).
void FitEdges(const EdgeSamples& samples, EdgeCheck* out) {
  out->support = 1.0;
  std::vector<double> residuals;
  residuals.reserve(4 * kSamplesPerEdge);
  const auto clear = [&](const EdgeSample& s) {
    return s.inside && s.contrast > 0.0 && s.contrast >= 0.5 * out->contrast;
  };
  for (int e = 0; e < 4; ++e) {
    double n = 0, st = 0, so = 0, stt = 0, sto = 0;
    for (const EdgeSample& s : samples[e]) {
      if (!clear(s)) continue;
      const double t = s.t - 0.5;
      n += 1, st += t, so += s.offset, stt += t * t, sto += t * s.offset;
    }
    out->support = std::min(out->support, n / kSamplesPerEdge);
    if (n < 3) {
      out->max_offset_px = std::numeric_limits<double>::infinity();
      continue;
    }
    const double slope = (n * sto - st * so) / (n * stt - st * st);
    const double mean = (so - slope * st) / n;
    out->max_offset_px =
        std::max({out->max_offset_px, std::abs(mean - 0.5 * slope), std::abs(mean + 0.5 * slope)});
    for (const EdgeSample& s : samples[e]) {
      if (!clear(s)) continue;
      residuals.push_back(std::abs(s.offset - mean - slope * (s.t - 0.5)));
      out->max_residual_px = std::max(out->max_residual_px, residuals.back());
    }
  }
  if (!residuals.empty()) out->residual_sigma_px = 1.4826 * Median(residuals);
}

}  // namespace

TagEdgeVerifier::TagEdgeVerifier(const CameraConfig& camera)
    : k_(camera.intrinsics), d_(camera.distortion) {}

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
    std::vector<cv::Point2d> in(q.begin(), q.end()), ideal;
    cv::undistortPoints(
        in, ideal, CameraMatrix(k_), DistortionVector(d_), cv::noArray(), CameraMatrix(k_),
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 1e-6));
    std::copy(ideal.begin(), ideal.end(), q.begin());
  }
  const TagToImage map(q, k_, d_);
  EdgeSamples samples;
  out.contrast = SampleEdges(grey, map, &samples);
  out.cell_mismatches = CellMismatches(grey, map, detection->id);
  FitEdges(samples, &out);
}

}  // namespace vfg::cam
