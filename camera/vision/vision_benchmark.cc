#include "camera/vision/vision_benchmark.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string_view>

#include "camera/image_noise.h"
#include "camera/opencv_camera.h"
#include "camera/vision/vision_pipeline.h"
#include "core/error.h"
#include "core/rotation.h"

namespace vfg::cam {
namespace {

using Polygon = std::vector<cv::Point2d>;

// Ground truth of one tag in one image.
struct TagTruth {
  int id = -1;
  std::array<cv::Point2d, 4> corners;  // distorted pixels, detector order
  double size_px = 0.0;                // sqrt of the projected black-square area
  bool in_view = false;                // facing the camera within the view angle, inside the image
};

double Area(const Polygon& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const cv::Point2d& u = p[i];
    const cv::Point2d& v = p[(i + 1) % p.size()];
    a += u.x * v.y - v.x * u.y;
  }
  return 0.5 * std::abs(a);
}

// The part of convex polygon `p` where n . x >= c (Sutherland-Hodgman, one plane).
Polygon ClipHalfPlane(const Polygon& p, const cv::Point2d& n, double c) {
  Polygon out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const cv::Point2d& a = p[i];
    const cv::Point2d& b = p[(i + 1) % p.size()];
    const double da = n.dot(a) - c, db = n.dot(b) - c;
    if (da >= 0) out.push_back(a);
    if ((da >= 0) != (db >= 0)) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

Polygon InsideImage(const Polygon& p, const Intrinsics& k) {
  // Pixel centres run 0..W-1; the image covers [-0.5, W-0.5] x [-0.5, H-0.5].
  Polygon q = ClipHalfPlane(p, {1, 0}, -0.5);
  q = ClipHalfPlane(q, {-1, 0}, -(k.width - 0.5));
  q = ClipHalfPlane(q, {0, 1}, -0.5);
  return ClipHalfPlane(q, {0, -1}, -(k.height - 0.5));
}

std::vector<TagTruth> Truth(const CameraConfig& camera, const TagLayout& layout,
                            const Eigen::Isometry3d& X_CO, double max_view_angle_deg) {
  const cv::Mat K = CameraMatrix(camera.intrinsics), D = DistortionVector(camera.distortion);
  std::vector<TagTruth> out;
  for (const TagPlacement& tag : layout.tags) {
    TagTruth t;
    t.id = tag.id;
    const Eigen::Isometry3d X_CT = X_CO * tag.X_OT;
    const Eigen::Vector3d sight = X_CT.translation().normalized();
    // z_T points into the face: the tag faces the camera when z_T runs along the line of sight.
    const double cos_view = X_CT.linear().col(2).dot(sight);
    std::vector<cv::Point3d> p;
    bool in_front = true;
    for (const Eigen::Vector3d& c : TagCornersInObject(tag)) {
      const Eigen::Vector3d q = X_CO * c;
      in_front = in_front && q.z() > 0.01;
      p.emplace_back(q.x(), q.y(), q.z());
    }
    if (!in_front) {
      out.push_back(t);
      continue;
    }
    std::vector<cv::Point2d> px;
    cv::projectPoints(p, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, px);
    std::copy(px.begin(), px.end(), t.corners.begin());
    const Polygon quad(px.begin(), px.end());
    t.size_px = std::sqrt(Area(quad));
    const bool inside = std::all_of(px.begin(), px.end(), [&](const cv::Point2d& c) {
      return c.x >= 4 && c.y >= 4 && c.x <= camera.intrinsics.width - 5 &&
             c.y <= camera.intrinsics.height - 5;
    });
    t.in_view = inside && cos_view > std::cos(Radians(max_view_angle_deg));
    out.push_back(t);
  }
  return out;
}

// A random object pose at depth `z` whose origin projects into the central part of the image,
// with at least one tag in view.
Eigen::Isometry3d RandomPose(std::mt19937_64& rng, double z, const CameraConfig& camera,
                             const TagLayout& layout, double max_view_angle_deg) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.25, 0.75);
  const Intrinsics& k = camera.intrinsics;
  for (int attempt = 0; attempt < 10000; ++attempt) {
    Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
    q.normalize();
    Eigen::Isometry3d X_CO = Eigen::Isometry3d::Identity();
    X_CO.linear() = q.toRotationMatrix();
    const double u = uniform(rng) * k.width, v = uniform(rng) * k.height;
    X_CO.translation() = Eigen::Vector3d((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
    for (const TagTruth& t : Truth(camera, layout, X_CO, max_view_angle_deg))
      if (t.in_view) return X_CO;
  }
  throw vfg::Error(fmt::format("vision benchmark: no object pose at {} m shows a tag", z));
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]);
}

// Accumulates errors of accepted measurements.
struct ErrorAccumulator {
  int images = 0, accepted = 0, false_accepts = 0;
  std::vector<double> t_mm, r_deg;

  void AddImage() { ++images; }
  // Returns true for a false accept.
  bool Add(const ObjectPoseMeasurement& m, const Eigen::Isometry3d& X_CO,
           const VisionBenchmarkConfig& c) {
    ++accepted;
    const double et = 1000.0 * (m.X_CO.translation() - X_CO.translation()).norm();
    const double er = Degrees(RotationDistance(m.X_CO.linear(), X_CO.linear()));
    t_mm.push_back(et);
    r_deg.push_back(er);
    const bool bad = et > c.false_accept_translation_mm || er > c.false_accept_rotation_deg;
    false_accepts += bad;
    return bad;
  }
  ErrorStats Stats() const {
    ErrorStats s;
    s.images = images;
    s.accepted = accepted;
    s.false_accepts = false_accepts;
    s.median_translation_mm = Percentile(t_mm, 0.5);
    s.p95_translation_mm = Percentile(t_mm, 0.95);
    s.median_rotation_deg = Percentile(r_deg, 0.5);
    s.p95_rotation_deg = Percentile(r_deg, 0.95);
    return s;
  }
};

bool Detected(const std::vector<TagDetection>& detections, int id) {
  return std::any_of(detections.begin(), detections.end(),
                     [&](const TagDetection& d) { return d.id == id; });
}

// Fraction of `quad` covered by {n . x >= c}.
double CoveredFraction(const Polygon& quad, const cv::Point2d& n, double c) {
  return Area(ClipHalfPlane(quad, n, c)) / Area(quad);
}

std::vector<cv::Point2f> ToFloat(const Polygon& p) {
  std::vector<cv::Point2f> out;
  for (const cv::Point2d& q : p) out.emplace_back(static_cast<float>(q.x), static_cast<float>(q.y));
  return out;
}

// A disc as a 64-gon.
Polygon Disc(const cv::Point2d& centre, double radius) {
  Polygon p;
  for (int i = 0; i < 64; ++i) {
    const double a = 2.0 * M_PI * i / 64.0;
    p.push_back(centre + radius * cv::Point2d(std::cos(a), std::sin(a)));
  }
  return p;
}

// Fraction of `quad` covered by the disc.
double DiscCoveredFraction(const Polygon& quad, const cv::Point2d& centre, double radius) {
  std::vector<cv::Point2f> overlap;
  const float a = cv::intersectConvexConvex(ToFloat(quad), ToFloat(Disc(centre, radius)), overlap);
  return a / Area(quad);
}

void PaintOccluder(cv::Mat* image, const Polygon& region, double grey) {
  if (region.size() < 3) return;
  // Sub-pixel vertices (8 fractional bits) with antialiased edges. OpenCV's fill puts pixel
  // centres at integers, as the camera model does.
  constexpr int kShift = 8;
  std::vector<cv::Point> pts;
  for (const cv::Point2d& p : region)
    pts.emplace_back(cvRound(p.x * (1 << kShift)), cvRound(p.y * (1 << kShift)));
  cv::fillConvexPoly(*image, pts, cv::Scalar::all(grey), cv::LINE_AA, kShift);
}

// A pose as 4 rows of 4 numbers.
nlohmann::json MatrixJson(const Eigen::Isometry3d& X) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r)
    rows.push_back({X.matrix()(r, 0), X.matrix()(r, 1), X.matrix()(r, 2), X.matrix()(r, 3)});
  return rows;
}

nlohmann::json StatsJson(const ErrorStats& s) {
  return {{"images", s.images},
          {"accepted", s.accepted},
          {"false_accepts", s.false_accepts},
          {"median_translation_error_mm", s.median_translation_mm},
          {"p95_translation_error_mm", s.p95_translation_mm},
          {"median_rotation_error_deg", s.median_rotation_deg},
          {"p95_rotation_error_deg", s.p95_rotation_deg}};
}

}  // namespace

cv::Mat AddPixelNoise(const cv::Mat& image, double sigma, std::uint64_t seed) {
  cv::Mat out = image.clone();
  AddGaussianNoise(sigma, seed, 0, &out);
  return out;
}

cv::Mat AddMotionBlur(const cv::Mat& image, double length_px, double angle_rad) {
  if (length_px <= 0.5) return image.clone();
  // Kernel: the segment of the given length splatted bilinearly at fine steps, normalised.
  const int half = static_cast<int>(std::ceil(0.5 * length_px)) + 1;
  const int size = 2 * half + 1;
  cv::Mat kernel(size, size, CV_32F, cv::Scalar(0));
  const int steps = static_cast<int>(std::ceil(length_px * 20.0)) + 1;
  const double dx = std::cos(angle_rad), dy = std::sin(angle_rad);
  for (int s = 0; s < steps; ++s) {
    const double t = (static_cast<double>(s) / (steps - 1) - 0.5) * length_px;
    const double x = half + t * dx, y = half + t * dy;
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double fx = x - x0, fy = y - y0;
    kernel.at<float>(y0, x0) += static_cast<float>((1 - fx) * (1 - fy));
    kernel.at<float>(y0, x0 + 1) += static_cast<float>(fx * (1 - fy));
    kernel.at<float>(y0 + 1, x0) += static_cast<float>((1 - fx) * fy);
    kernel.at<float>(y0 + 1, x0 + 1) += static_cast<float>(fx * fy);
  }
  kernel /= cv::sum(kernel)[0];
  cv::Mat out;
  cv::filter2D(image, out, -1, kernel, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
  return out;
}

void VisionBenchmarkConfig::Validate() const {
  const auto fail = [](const std::string& what) {
    throw vfg::Error("vision benchmark config: " + what);
  };
  const auto positive = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return x > 0.05 && x < 100.0; });
  };
  if (distances_m.empty() || !positive(distances_m))
    fail("distances_m must be non-empty, each in (0.05, 100) m");
  if (!positive(far_distances_m)) fail("far_distances_m must each be in (0.05, 100) m");
  if (robustness_distances_m.empty() || !positive(robustness_distances_m))
    fail("robustness_distances_m must be non-empty, each in (0.05, 100) m");
  if (poses_per_distance < 1 || occlusion_trials < 1 || degradation_trials < 1 ||
      timing_repeats < 1)
    fail(
        "poses_per_distance, occlusion_trials, degradation_trials and timing_repeats must be >= 1");
  if (!(max_view_angle_deg > 0.0 && max_view_angle_deg < 90.0))
    fail("max_view_angle_deg must be in (0, 90)");
  if (tag_size_bins_px.size() < 2 ||
      !std::is_sorted(tag_size_bins_px.begin(), tag_size_bins_px.end()))
    fail("tag_size_bins_px must be at least two ascending edges");
  for (double f : occluded_fractions)
    if (!(f >= 0.0 && f <= 0.95)) fail("occluded_fractions must each be in [0, 0.95]");
  for (double x : noise_sigmas)
    if (!(x >= 0.0 && x <= 128.0)) fail("noise_sigmas must each be in [0, 128]");
  for (double x : blur_lengths_px)
    if (!(x >= 0.0 && x <= 100.0)) fail("blur_lengths_px must each be in [0, 100]");
  if (!(false_accept_translation_mm > 0.0 && false_accept_rotation_deg > 0.0))
    fail("false-accept thresholds must be > 0");
}

namespace {

// A robustness pose: its clean image and the truth of its tags.
struct Base {
  Eigen::Isometry3d X_CO;
  cv::Mat image;
  std::vector<TagTruth> truth;
};

// Detection and pose timings of one call [ms].
struct Timing {
  double detect_ms = 0.0, pose_ms = 0.0;
};

// One benchmark run: the vision pipeline (which times detection and pose apart), the image
// source, one seeded generator drawn in a fixed order, the result.
class BenchmarkRun {
 public:
  BenchmarkRun(const VisionBenchmarkConfig& config, const VisionConfig& vision,
               const CameraConfig& camera, const TagLayout& layout,
               const BenchmarkImageSource& source,
               const std::function<void(const std::string&)>& progress)
      : config_(config),
        camera_(camera),
        layout_(layout),
        source_(source),
        progress_(progress),
        pipeline_(vision, camera, layout),
        rng_(config.seed) {
    for (std::size_t i = 0; i + 1 < config.tag_size_bins_px.size(); ++i)
      bins_.push_back({config.tag_size_bins_px[i], config.tag_size_bins_px[i + 1], 0, 0});
  }

  VisionBenchmarkResult Run() {
    RunClean();
    RunFar();
    BuildPool();
    RunOcclusion();
    result_.noise = Degrade(config_.noise_sigmas, true);
    Say("noise done");
    result_.blur = Degrade(config_.blur_lengths_px, false);
    Say("blur done");
    return result_;
  }

 private:
  void Say(const std::string& s) const {
    if (progress_) progress_(s);
  }

  cv::Mat Render(const Eigen::Isometry3d& X_CO) const {
    cv::Mat img = source_(X_CO);
    if (img.cols != camera_.intrinsics.width || img.rows != camera_.intrinsics.height)
      throw vfg::Error(
          fmt::format("vision benchmark: the image source returned {}x{}, the camera "
                      "is {}x{}",
                      img.cols, img.rows, camera_.intrinsics.width, camera_.intrinsics.height));
    return img;
  }

  // Detection and pose on a fresh state (every image on its own, no previous estimate).
  PoseResult Process(const cv::Mat& img, Timing* timing) {
    PoseEstimatorState state;
    PoseResult r = pipeline_.Process(img, 0, std::nullopt, &state);
    if (const Unavailable* u = std::get_if<Unavailable>(&r);
        u != nullptr && u->reason == UnavailableReason::kDetectorFailure)
      throw vfg::Error(fmt::format("vision benchmark: the detector failed: {}", u->detail));
    if (timing != nullptr) {
      timing->detect_ms = 1e3 * pipeline_.last_detect_seconds();
      timing->pose_ms = 1e3 * pipeline_.last_pose_seconds();
    }
    return r;
  }

  // Keeps the particulars of a false accept.
  void Record(const std::string& sweep, double level, const ObjectPoseMeasurement& m,
              const Eigen::Isometry3d& X_CO, const cv::Mat& image) {
    FalseAccept fa;
    fa.sweep = sweep;
    fa.level = level;
    fa.tag_ids = m.tag_ids;
    fa.decision_margins = m.decision_margins;
    fa.reprojection_rms_px = m.reprojection_rms_px;
    fa.ambiguous = m.ambiguous;
    fa.translation_error_mm = 1000.0 * (m.X_CO.translation() - X_CO.translation()).norm();
    fa.rotation_error_deg = Degrees(RotationDistance(m.X_CO.linear(), X_CO.linear()));
    fa.distance_m = X_CO.translation().z();
    fa.X_CO_true = X_CO;
    fa.X_CO_measured = m.X_CO;
    fa.image = image.clone();
    result_.false_accepts.push_back(fa);
  }

  // Tags in view per size bin, and how many of them the last Process detected.
  void CountSizes(const std::vector<TagTruth>& truth) {
    for (const TagTruth& t : truth) {
      if (!t.in_view) continue;
      for (SizeBin& b : bins_)
        if (t.size_px >= b.min_px && t.size_px < b.max_px) {
          ++b.tags;
          b.detected += Detected(pipeline_.detections(), t.id);
        }
    }
  }

  // Timed three times; the fastest run is the cost of the work, the first one also carries
  // whatever the rendering left behind (cold caches, renderer threads winding down).
  PoseResult TimedProcess(const cv::Mat& img) {
    Timing timing, best;
    const PoseResult r = Process(img, &timing);
    first_times_.push_back(timing.detect_ms + timing.pose_ms);
    best = timing;
    for (int repeat = 0; repeat < config_.timing_repeats - 1; ++repeat) {
      const PoseResult again = Process(img, &timing);
      (void)again;
      if (timing.detect_ms + timing.pose_ms < best.detect_ms + best.pose_ms) best = timing;
    }
    times_.push_back(best.detect_ms + best.pose_ms);
    detect_times_.push_back(best.detect_ms);
    pose_times_.push_back(best.pose_ms);
    return r;
  }

  // 1. Clean images over the working range (accuracy, timing).
  void RunClean() {
    ErrorAccumulator clean, single, multi;
    const double view = config_.max_view_angle_deg;
    for (double z : config_.distances_m) {
      ErrorAccumulator here;
      for (int i = 0; i < config_.poses_per_distance; ++i) {
        const Eigen::Isometry3d X_CO = RandomPose(rng_, z, camera_, layout_, view);
        const cv::Mat img = Render(X_CO);
        const PoseResult r = TimedProcess(img);
        here.AddImage();
        clean.AddImage();
        if (const ObjectPoseMeasurement* m = Measurement(r)) {
          here.Add(*m, X_CO, config_);
          if (clean.Add(*m, X_CO, config_)) Record("clean", z, *m, X_CO, img);
          (m->tag_ids.size() == 1 ? single : multi).Add(*m, X_CO, config_);
        } else {
          ++result_.clean_unavailable[EnumName(std::get<Unavailable>(r).reason)];
        }
        CountSizes(Truth(camera_, layout_, X_CO, view));
      }
      result_.distances_m.push_back(z);
      result_.per_distance.push_back(here.Stats());
      Say(fmt::format("clean {} m: {}/{} accepted", z, here.accepted, here.images));
    }
    result_.clean = clean.Stats();
    result_.clean_single_tag = single.Stats();
    result_.clean_multi_tag = multi.Stats();
  }

  // 1b. Far away (detection only), then the size bins and the timings.
  void RunFar() {
    const double view = config_.max_view_angle_deg;
    for (double z : config_.far_distances_m) {
      for (int i = 0; i < config_.poses_per_distance; ++i) {
        const Eigen::Isometry3d X_CO = RandomPose(rng_, z, camera_, layout_, view);
        const PoseResult r = Process(Render(X_CO), nullptr);
        (void)r;
        CountSizes(Truth(camera_, layout_, X_CO, view));
      }
      Say(fmt::format("far {} m done", z));
    }
    result_.detection_vs_size = bins_;
    result_.median_detect_and_pose_ms = Percentile(times_, 0.5);
    result_.p95_detect_and_pose_ms = Percentile(times_, 0.95);
    result_.timed_calls = static_cast<int>(times_.size());
    result_.median_detect_ms = Percentile(detect_times_, 0.5);
    result_.median_pose_ms = Percentile(pose_times_, 0.5);
    result_.median_first_call_ms = Percentile(first_times_, 0.5);
  }

  // Poses for the robustness sweeps, each with one in-view tag to occlude (seen well enough to
  // be detected when clean: within 60 degrees of frontal and at least kTargetMinPx). A bounded
  // search: a layout whose tags never look that large at these distances is an error that says
  // so (it looped for ever before, issue 24).
  void BuildPool() {
    constexpr int kAttempts = 2000;
    const int pool_size = std::max(config_.occlusion_trials, config_.degradation_trials);
    for (int i = 0; i < pool_size; ++i) {
      const double z = config_.robustness_distances_m[static_cast<std::size_t>(i) %
                                                      config_.robustness_distances_m.size()];
      double largest_px = 0.0;
      for (int attempt = 0;; ++attempt) {
        if (attempt == kAttempts)
          throw vfg::Error(fmt::format(
              "vision benchmark: in {} random object poses at {} m no tag was seen at least {} px "
              "wide within 60 deg of frontal (the largest: {:.1f} px), so the occlusion, noise "
              "and blur sweeps have no tag to work on: use larger tags (--tags), a camera with a "
              "longer focal length or a larger image (--camera)",
              kAttempts, z, kTargetMinPx, largest_px));
        const Eigen::Isometry3d X_CO = RandomPose(rng_, z, camera_, layout_, 60.0);
        std::vector<TagTruth> truth = Truth(camera_, layout_, X_CO, 60.0);
        for (const TagTruth& t : truth)
          if (t.in_view) largest_px = std::max(largest_px, t.size_px);
        if (std::none_of(truth.begin(), truth.end(), IsTarget)) continue;
        pool_.push_back({X_CO, Render(X_CO), std::move(truth)});
        break;
      }
    }
  }

  // A tag the robustness sweeps may occlude or degrade.
  static constexpr double kTargetMinPx = 20.0;
  static bool IsTarget(const TagTruth& t) { return t.in_view && t.size_px >= kTargetMinPx; }

  TagTruth PickTarget(const Base& b) {
    std::vector<const TagTruth*> ok;
    for (const TagTruth& t : b.truth)
      if (IsTarget(t)) ok.push_back(&t);
    return *ok[std::uniform_int_distribution<std::size_t>(0, ok.size() - 1)(rng_)];
  }

  // A straight-edged card from a random side, covering fraction f of the black square and
  // reaching a little past the tag.
  cv::Mat CardImage(const Base& base, const Polygon& quad, double f, double shade) {
    cv::Mat img = base.image.clone();
    if (f <= 0.0) return img;
    const double a = std::uniform_real_distribution<double>(0.0, 2.0 * M_PI)(rng_);
    const cv::Point2d n(std::cos(a), std::sin(a));
    double lo = 1e300, hi = -1e300;
    for (const cv::Point2d& p : quad) lo = std::min(lo, n.dot(p)), hi = std::max(hi, n.dot(p));
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (CoveredFraction(quad, n, mid) > f ? lo : hi) = mid;
    }
    cv::Point2d centre(0, 0);
    for (const cv::Point2d& p : quad) centre += 0.25 * p;
    Polygon card;
    for (const cv::Point2d& p : quad) card.push_back(centre + 1.6 * (p - centre));
    PaintOccluder(&img, ClipHalfPlane(card, n, 0.5 * (lo + hi)), shade);
    return img;
  }

  // A round occluder (a fingertip) centred at a random point of the black square, its radius
  // set so that it covers fraction f of the square.
  cv::Mat DiscImage(const Base& base, const Polygon& quad, double f, double shade) {
    cv::Mat img = base.image.clone();
    if (f <= 0.0) return img;
    cv::Point2d lo_c = quad[0], hi_c = quad[0];
    for (const cv::Point2d& p : quad) {
      lo_c = {std::min(lo_c.x, p.x), std::min(lo_c.y, p.y)};
      hi_c = {std::max(hi_c.x, p.x), std::max(hi_c.y, p.y)};
    }
    cv::Point2d centre;
    std::uniform_real_distribution<double> ux(lo_c.x, hi_c.x), uy(lo_c.y, hi_c.y);
    // Rejection sampling inside the square (a target of >= kTargetMinPx fills a good part of its
    // bounding box); bounded, in case a quad is degenerate.
    for (int attempt = 0;; ++attempt) {
      if (attempt == 100000)
        throw vfg::Error("vision benchmark: no point found inside a tag's projected square");
      centre = {ux(rng_), uy(rng_)};
      if (cv::pointPolygonTest(ToFloat(quad), cv::Point2f(centre), false) > 0) break;
    }
    double lo = 0.0, hi = 2.0 * std::max(hi_c.x - lo_c.x, hi_c.y - lo_c.y);
    for (int it = 0; it < 50; ++it) {
      const double mid = 0.5 * (lo + hi);
      (DiscCoveredFraction(quad, centre, mid) < f ? lo : hi) = mid;
    }
    PaintOccluder(&img, Disc(centre, 0.5 * (lo + hi)), shade);
    return img;
  }

  // The object slid sideways until fraction f of the target tag is outside the image.
  cv::Mat BorderImage(const Base& base, const TagTruth& target, double f, Eigen::Isometry3d* X_CO) {
    const int side = std::uniform_int_distribution<int>(0, 3)(rng_);
    const Eigen::Vector3d dir = side == 0   ? Eigen::Vector3d(-1, 0, 0)
                                : side == 1 ? Eigen::Vector3d(1, 0, 0)
                                : side == 2 ? Eigen::Vector3d(0, -1, 0)
                                            : Eigen::Vector3d(0, 1, 0);
    const auto outside = [&](double s) {
      Eigen::Isometry3d X = base.X_CO;
      X.translation() += s * dir;
      for (const TagTruth& t : Truth(camera_, layout_, X, 90.0))
        if (t.id == target.id) {
          const Polygon q(t.corners.begin(), t.corners.end());
          return 1.0 - Area(InsideImage(q, camera_.intrinsics)) / Area(q);
        }
      return 1.0;
    };
    if (f <= 0.0) return base.image;
    double lo = 0.0, hi = 4.0 * base.X_CO.translation().z();
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (outside(mid) < f ? lo : hi) = mid;
    }
    X_CO->translation() += 0.5 * (lo + hi) * dir;
    return Render(*X_CO);
  }

  // One occluded image: the estimate over all tags and from the occluded tag alone.
  void OcclusionTrial(std::string_view kind, double f, int trial, OcclusionRow* row) {
    static constexpr double kShades[3] = {30.0, 128.0, 220.0};
    const Base& base = pool_[static_cast<std::size_t>(trial) % pool_.size()];
    const TagTruth target = PickTarget(base);
    Eigen::Isometry3d X_CO = base.X_CO;
    const Polygon quad(target.corners.begin(), target.corners.end());
    const cv::Mat img = kind == "card"   ? CardImage(base, quad, f, kShades[trial % 3])
                        : kind == "disc" ? DiscImage(base, quad, f, kShades[trial % 3])
                                         : BorderImage(base, target, f, &X_CO);
    ++row->trials;
    const PoseResult all = Process(img, nullptr);
    row->detected += Detected(pipeline_.detections(), target.id);
    ErrorAccumulator acc_all, acc_alone;
    if (const ObjectPoseMeasurement* m = Measurement(all)) {
      ++row->accepted_all;
      row->used_occluded_tag += std::count(m->tag_ids.begin(), m->tag_ids.end(), target.id) > 0;
      if (acc_all.Add(*m, X_CO, config_)) {
        ++row->false_accepts_all;
        Record(fmt::format("{}_all_tags", kind), f, *m, X_CO, img);
      }
    }
    std::vector<TagDetection> alone;
    for (const TagDetection& d : pipeline_.detections())
      if (d.id == target.id) alone.push_back(d);
    PoseEstimatorState state;
    const PoseResult one = pipeline_.estimator().Estimate(alone, 0, std::nullopt, &state);
    if (const ObjectPoseMeasurement* m = Measurement(one)) {
      ++row->accepted_alone;
      if (acc_alone.Add(*m, X_CO, config_)) {
        ++row->false_accepts_alone;
        Record(fmt::format("{}_alone", kind), f, *m, X_CO, img);
      }
    }
  }

  // 2. Partial occlusion of one tag, by an occluder and by the image border.
  void RunOcclusion() {
    int occluded_trials = 0, false_alone = 0, false_all = 0;
    for (const std::string_view kind : {"card", "disc", "border"}) {
      for (double f : config_.occluded_fractions) {
        OcclusionRow row;
        row.kind = std::string(kind);
        row.fraction = f;
        for (int trial = 0; trial < config_.occlusion_trials; ++trial) {
          OcclusionTrial(kind, f, trial, &row);
          if (f > 0.0) ++occluded_trials;
        }
        if (f > 0.0) {
          false_alone += row.false_accepts_alone;
          false_all += row.false_accepts_all;
        }
        result_.occlusion.push_back(row);
      }
      Say(fmt::format("occlusion by {} done", kind));
    }
    if (occluded_trials > 0) {
      result_.false_accept_rate = static_cast<double>(false_alone) / occluded_trials;
      result_.false_accept_rate_all_tags = static_cast<double>(false_all) / occluded_trials;
    }
  }

  // 3. Pixel noise or motion blur on the clean robustness images.
  std::vector<DegradationRow> Degrade(const std::vector<double>& levels, bool noise) {
    std::vector<DegradationRow> rows;
    for (double level : levels) {
      DegradationRow row;
      row.level = level;
      ErrorAccumulator acc;
      for (int i = 0; i < config_.degradation_trials; ++i) {
        const Base& base = pool_[static_cast<std::size_t>(i) % pool_.size()];
        const cv::Mat img =
            noise ? AddPixelNoise(base.image, level,
                                  config_.seed * 7919 + static_cast<std::uint64_t>(i))
                  : AddMotionBlur(base.image, level,
                                  std::uniform_real_distribution<double>(0.0, M_PI)(rng_));
        const PoseResult r = Process(img, nullptr);
        acc.AddImage();
        if (const ObjectPoseMeasurement* m = Measurement(r))
          if (acc.Add(*m, base.X_CO, config_))
            Record(noise ? "noise" : "blur", level, *m, base.X_CO, img);
        for (const TagTruth& t : base.truth) {
          if (!t.in_view) continue;
          ++row.tags;
          row.detected += Detected(pipeline_.detections(), t.id);
        }
      }
      row.errors = acc.Stats();
      rows.push_back(row);
    }
    return rows;
  }

  const VisionBenchmarkConfig& config_;
  const CameraConfig& camera_;
  const TagLayout& layout_;
  const BenchmarkImageSource& source_;
  const std::function<void(const std::string&)>& progress_;
  VisionPipeline pipeline_;
  std::mt19937_64 rng_;
  VisionBenchmarkResult result_;
  std::vector<SizeBin> bins_;
  std::vector<double> times_, detect_times_, pose_times_, first_times_;
  std::vector<Base> pool_;
};

}  // namespace

VisionBenchmarkResult RunVisionBenchmark(const VisionBenchmarkConfig& config,
                                         const VisionConfig& vision, const CameraConfig& camera,
                                         const TagLayout& layout,
                                         const BenchmarkImageSource& source,
                                         const std::function<void(const std::string&)>& progress) {
  config.Validate();
  return BenchmarkRun(config, vision, camera, layout, source, progress).Run();
}

nlohmann::json ToJson(const VisionBenchmarkResult& r) {
  nlohmann::json j;
  j["median_translation_error_mm"] = r.clean.median_translation_mm;
  j["p95_translation_error_mm"] = r.clean.p95_translation_mm;
  j["median_rotation_error_deg"] = r.clean.median_rotation_deg;
  j["p95_rotation_error_deg"] = r.clean.p95_rotation_deg;
  j["false_accept_rate"] = r.false_accept_rate;
  j["false_accept_rate_all_tags"] = r.false_accept_rate_all_tags;
  j["median_detect_and_pose_ms"] = r.median_detect_and_pose_ms;
  j["p95_detect_and_pose_ms"] = r.p95_detect_and_pose_ms;
  j["timed_calls"] = r.timed_calls;
  j["median_detect_ms"] = r.median_detect_ms;
  j["median_pose_ms"] = r.median_pose_ms;
  j["median_first_call_ms"] = r.median_first_call_ms;
  j["clean"] = StatsJson(r.clean);
  j["clean_single_tag"] = StatsJson(r.clean_single_tag);
  j["clean_unavailable"] = r.clean_unavailable;
  j["clean_multi_tag"] = StatsJson(r.clean_multi_tag);
  j["per_distance"] = nlohmann::json::array();
  for (std::size_t i = 0; i < r.per_distance.size(); ++i) {
    nlohmann::json d = StatsJson(r.per_distance[i]);
    d["distance_m"] = r.distances_m[i];
    j["per_distance"].push_back(d);
  }
  j["detection_vs_tag_size"] = nlohmann::json::array();
  for (const SizeBin& b : r.detection_vs_size)
    j["detection_vs_tag_size"].push_back(
        {{"min_px", b.min_px},
         {"max_px", b.max_px},
         {"tags", b.tags},
         {"detected", b.detected},
         {"rate", b.tags > 0 ? static_cast<double>(b.detected) / b.tags : 0.0}});
  j["occlusion"] = nlohmann::json::array();
  for (const OcclusionRow& o : r.occlusion)
    j["occlusion"].push_back({{"kind", o.kind},
                              {"fraction", o.fraction},
                              {"trials", o.trials},
                              {"detected", o.detected},
                              {"accepted_alone", o.accepted_alone},
                              {"false_accepts_alone", o.false_accepts_alone},
                              {"accepted_all", o.accepted_all},
                              {"used_occluded_tag", o.used_occluded_tag},
                              {"false_accepts_all", o.false_accepts_all}});
  const auto rows = [](const std::vector<DegradationRow>& v, const char* name) {
    nlohmann::json a = nlohmann::json::array();
    for (const DegradationRow& d : v) {
      nlohmann::json e = StatsJson(d.errors);
      e[name] = d.level;
      e["tags"] = d.tags;
      e["detected"] = d.detected;
      e["detection_rate"] = d.tags > 0 ? static_cast<double>(d.detected) / d.tags : 0.0;
      a.push_back(e);
    }
    return a;
  };
  j["false_accept_cases"] = nlohmann::json::array();
  for (const FalseAccept& f : r.false_accepts)
    j["false_accept_cases"].push_back({{"sweep", f.sweep},
                                       {"level", f.level},
                                       {"distance_m", f.distance_m},
                                       {"tag_ids", f.tag_ids},
                                       {"decision_margins", f.decision_margins},
                                       {"reprojection_rms_px", f.reprojection_rms_px},
                                       {"ambiguous", f.ambiguous},
                                       {"translation_error_mm", f.translation_error_mm},
                                       {"rotation_error_deg", f.rotation_error_deg},
                                       {"X_CO_true", MatrixJson(f.X_CO_true)},
                                       {"X_CO_measured", MatrixJson(f.X_CO_measured)}});
  j["noise"] = rows(r.noise, "sigma");
  j["blur"] = rows(r.blur, "length_px");
  return j;
}

}  // namespace vfg::cam
