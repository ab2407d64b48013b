#pragma once
// Accuracy, robustness and speed of the vision pipeline on rendered images with ground truth.
// The caller supplies the images (the OSMesa renderer for `vfgrasp bench vision`, a synthetic
// generator in tests); the benchmark chooses the object poses, adds occluders, image-border cuts,
// pixel noise and motion blur itself, runs VisionPipeline on every image and compares with the
// truth.
//
// Errors are those of X_CO (the object frame's origin and orientation in the camera), the
// quantity the controller consumes. A "false accept" is an accepted measurement whose error
// exceeds false_accept_translation_mm or false_accept_rotation_deg.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "camera/camera_model.h"
#include "camera/tag_layout.h"
#include "camera/vision/vision_pipeline.h"

namespace vfg::cam {

/// Renders the tagged object at X_CO (camera frame C of the benchmark's camera, OpenCV
/// convention) and nothing else in front of it; returns an 8-bit grey or BGR (OpenCV order, as the
/// renderer) image of the camera's size, distorted as the camera model says.
using BenchmarkImageSource = std::function<cv::Mat(const Eigen::Isometry3d& X_CO)>;

/// What to sweep. Distances are the depth z of the object origin in the camera frame.
struct VisionBenchmarkConfig {
  /// Working range: accuracy statistics (and timing) come from these distances [m].
  std::vector<double> distances_m = {0.4, 0.6, 0.8, 1.0, 1.3, 1.6};
  /// Extra far distances used only for detection rate against tag size [m].
  std::vector<double> far_distances_m = {2.0, 2.6, 3.3, 4.2};
  /// Random object orientations per distance.
  int poses_per_distance = 30;
  /// A tag counts as "in view" when its normal is within this angle of the line of sight [deg].
  double max_view_angle_deg = 75.0;
  /// Bin edges of tag size, sqrt(projected area of the black square) [px].
  std::vector<double> tag_size_bins_px = {0, 12, 16, 20, 25, 32, 45, 64, 90, 1e9};
  /// Occluded fractions of one tag's black square, by each kind of occlusion: "card" (a
  /// straight-edged occluder from a random side), "disc" (a round occluder centred on the tag,
  /// like a fingertip) and "border" (the object slid partly out of the image).
  std::vector<double> occluded_fractions = {0.0, 0.02, 0.05, 0.1, 0.2, 0.3,
                                            0.4, 0.5,  0.6,  0.7, 0.8, 0.9};
  /// Trials per fraction and kind.
  int occlusion_trials = 12;
  /// Distances for the occlusion, noise and blur sweeps [m].
  std::vector<double> robustness_distances_m = {0.6, 0.9, 1.2};
  /// Gaussian pixel-noise standard deviations [grey levels] and motion-blur lengths [px].
  std::vector<double> noise_sigmas = {0.0, 2.0, 5.0, 10.0, 20.0, 30.0};
  std::vector<double> blur_lengths_px = {0.0, 2.0, 4.0, 6.0, 9.0, 12.0};
  /// Images per noise level and per blur length.
  int degradation_trials = 20;
  /// Error above which an accepted measurement is a false accept.
  double false_accept_translation_mm = 5.0;
  double false_accept_rotation_deg = 3.0;
  /// Runs per clean image for timing (the fastest counts).
  int timing_repeats = 3;
  std::uint64_t seed = 1;

  /// Throws vfg::Error naming the first unusable field.
  void Validate() const;
};

/// Error statistics of accepted measurements over a set of images.
struct ErrorStats {
  int images = 0;
  int accepted = 0;
  int false_accepts = 0;
  double median_translation_mm = 0.0, p95_translation_mm = 0.0;
  double median_rotation_deg = 0.0, p95_rotation_deg = 0.0;
};

/// Detection counts of in-view tags in one tag-size bin.
struct SizeBin {
  double min_px = 0.0, max_px = 0.0;
  int tags = 0;
  int detected = 0;
};

/// One occluded fraction of one kind ("card", "disc" or "border").
struct OcclusionRow {
  std::string kind;
  double fraction = 0.0;
  int trials = 0;
  /// The occluded tag decoded with its id.
  int detected = 0;
  /// The occluded tag alone (other tags' detections removed): accepted and false accepts.
  int accepted_alone = 0;
  int false_accepts_alone = 0;
  /// The whole image (all tags in view): accepted, accepted using the occluded tag, false accepts.
  int accepted_all = 0;
  int used_occluded_tag = 0;
  int false_accepts_all = 0;
};

/// One noise level or blur length.
struct DegradationRow {
  double level = 0.0;
  int tags = 0;
  int detected = 0;
  ErrorStats errors;
};

/// An accepted measurement that was wrong, and what it looked like.
struct FalseAccept {
  std::string sweep;   ///< "clean", "card_alone", "border_all_tags", "noise", ...
  double level = 0.0;  ///< distance [m], occluded fraction, noise sigma or blur length
  double distance_m = 0.0;
  std::vector<int> tag_ids;
  std::vector<double> decision_margins;
  double reprojection_rms_px = 0.0;
  bool ambiguous = false;
  double translation_error_mm = 0.0, rotation_error_deg = 0.0;
  Eigen::Isometry3d X_CO_true = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_CO_measured = Eigen::Isometry3d::Identity();
  /// The image that fooled the pipeline (as processed: occluder, noise, blur included).
  cv::Mat image;
};

struct VisionBenchmarkResult {
  /// Clean images over the working range.
  ErrorStats clean;
  /// Per working distance, same order as the config.
  std::vector<double> distances_m;
  std::vector<ErrorStats> per_distance;
  /// Measurements from one tag / several tags (clean, working range).
  ErrorStats clean_single_tag, clean_multi_tag;
  /// Why clean working-range images had no measurement: reason name -> images.
  std::map<std::string, int> clean_unavailable;
  std::vector<SizeBin> detection_vs_size;
  std::vector<OcclusionRow> occlusion;
  std::vector<DegradationRow> noise, blur;
  /// False accepts over all occlusion trials with fraction > 0, divided by those trials: the
  /// occluded tag alone, and the whole image.
  double false_accept_rate = 0.0;
  double false_accept_rate_all_tags = 0.0;
  /// Wall time of one image's detection (grey conversion, apriltag, edge verification) + pose
  /// over the clean working-range images: per image the fastest of timing_repeats runs, then the
  /// median (and p95) over images, and its two parts.
  double median_detect_and_pose_ms = 0.0;
  double p95_detect_and_pose_ms = 0.0;
  double median_detect_ms = 0.0;
  double median_pose_ms = 0.0;
  /// Median of the first run on each image, right after it was rendered.
  double median_first_call_ms = 0.0;
  /// Images timed.
  int timed_calls = 0;
  std::vector<FalseAccept> false_accepts;
};

/// Runs every sweep; `progress`, if given, receives short status lines.
VisionBenchmarkResult RunVisionBenchmark(
    const VisionBenchmarkConfig& config, const VisionConfig& vision, const CameraConfig& camera,
    const TagLayout& layout, const BenchmarkImageSource& source,
    const std::function<void(const std::string&)>& progress = nullptr);

/// The result as JSON (the fields `vfgrasp bench vision` writes to vision.json).
nlohmann::json ToJson(const VisionBenchmarkResult& result);

/// A copy of an 8-bit image with zero-mean Gaussian noise of `sigma` grey levels (the camera's
/// own noise, cam::AddGaussianNoise, frame 0 of `seed`).
cv::Mat AddPixelNoise(const cv::Mat& image, double sigma, std::uint64_t seed);

/// Linear motion blur of `length_px` along `angle_rad` (image x toward y), BORDER_REPLICATE.
cv::Mat AddMotionBlur(const cv::Mat& image, double length_px, double angle_rad);

}  // namespace vfg::cam
