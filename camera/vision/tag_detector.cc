#include "camera/vision/tag_detector.h"

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <string_view>

#include "core/error.h"

namespace vfg::cam {
namespace {

// The library reports corners with pixel centres at +0.5 (its image origin is the corner of the
// first pixel); OpenCV puts pixel centres at integers.
constexpr double kLibraryPixelOffset = 0.5;

// Decimation factors the library implements exactly (others are truncated to an integer).
bool IsSupportedDecimation(double d) {
  return d == 1.5 || (d >= 1.0 && d <= 8.0 && d == std::floor(d));
}

}  // namespace

void DetectorConfig::Check(FieldChecker& c) const {
  c.Require(family == "tag36h11", "family",
            fmt::format("only 'tag36h11' is supported, got '{}'", family));
  c.Require(
      IsSupportedDecimation(decimate), "decimate",
      fmt::format("must be 1, 1.5 or a whole number up to 8, got {}", vfg::FormatNumber(decimate)));
}

void DetectorConfig::Validate() const { ValidateFields(*this, "detector"); }

int DetectorConfig::ThresholdTilePx() const {
  constexpr int kTileSide = 4;  // the library's tile side in the decimated image
  // 1.5 maps blocks of 3 pixels onto 2: 4 decimated pixels span 6.
  if (decimate == 1.5) return kTileSide * 3 / 2;
  return kTileSide * std::max(1, static_cast<int>(decimate));
}

struct TagDetector::Impl {
  apriltag_family_t* family = nullptr;
  apriltag_detector_t* detector = nullptr;
  // Grey copy of the input when it is colour or when the library would blur it in place.
  cv::Mat grey;

  ~Impl() {
    if (detector != nullptr) apriltag_detector_destroy(detector);
    if (family != nullptr) tag36h11_destroy(family);
  }
};

TagDetector::TagDetector(const DetectorConfig& config) : config_(config) {
  config_.Validate();
  impl_ = std::make_unique<Impl>();
  impl_->family = tag36h11_create();
  impl_->detector = apriltag_detector_create();
  if (impl_->family == nullptr || impl_->detector == nullptr)
    throw vfg::Error("TagDetector: the apriltag library could not allocate its detector");
  errno = 0;
  apriltag_detector_add_family_bits(impl_->detector, impl_->family, config_.max_bits_corrected);
  if (errno != 0)
    throw vfg::Error(
        fmt::format("TagDetector: adding family tag36h11 failed: {}", std::strerror(errno)));
  apriltag_detector_t* td = impl_->detector;
  td->nthreads = config_.threads;
  td->quad_decimate = static_cast<float>(config_.decimate);
  td->quad_sigma = static_cast<float>(config_.sigma);
  td->refine_edges = config_.refine_edges;
  td->decode_sharpening = config_.decode_sharpening;
  td->debug = false;
}

TagDetector::~TagDetector() = default;
TagDetector::TagDetector(TagDetector&&) noexcept = default;
TagDetector& TagDetector::operator=(TagDetector&&) noexcept = default;

DetectStatus TagDetector::Detect(const cv::Mat& image, std::vector<TagDetection>* detections) {
  detections->clear();
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw vfg::Error(
        fmt::format("TagDetector: expected an 8-bit grey or BGR image, got type {}", image.type()));

  // The library blurs its input in place when it does not decimate first: never let it touch
  // the caller's pixels.
  const cv::Mat* grey = &image;
  if (image.channels() == 3) {
    cv::cvtColor(image, impl_->grey, cv::COLOR_BGR2GRAY);
    grey = &impl_->grey;
  } else if (config_.sigma != 0.0 && config_.decimate <= 1.0) {
    image.copyTo(impl_->grey);
    grey = &impl_->grey;
  }
  image_u8_t im{grey->cols, grey->rows, static_cast<int32_t>(grey->step[0]),
                const_cast<uint8_t*>(grey->ptr<uint8_t>(0))};

  // A worker pool that cannot start its threads leaves the detector without one and returns an
  // empty list with errno set: check both, so that a failure never reads as "no tags". With one
  // thread there is no pool to start, and errno is only what some libc call inside left behind
  // (seen as spurious failures on frames without tags), so it is not read then.
  errno = 0;
  zarray_t* found = apriltag_detector_detect(impl_->detector, &im);
  const int error_number = errno;
  const bool pool_missing = impl_->detector->wp == nullptr;
  const bool pool_failed =
      config_.threads > 1 && found != nullptr && zarray_size(found) == 0 && error_number != 0;
  if (found == nullptr || pool_missing || pool_failed) {
    if (found != nullptr) apriltag_detections_destroy(found);
    return DetectStatus{
        false, error_number,
        fmt::format("apriltag detection failed ({} worker threads{}): {}", config_.threads,
                    pool_missing ? ", worker pool not started" : "",
                    error_number != 0 ? std::strerror(error_number) : "no errno")};
  }

  // Copy out, moving corners from the library's pixel convention to OpenCV's.
  const int n = zarray_size(found);
  detections->reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(found, i, &det);
    TagDetection d;
    d.id = det->id;
    d.hamming = det->hamming;
    d.decision_margin = det->decision_margin;
    for (int k = 0; k < 4; ++k)
      d.corners[k] = {det->p[k][0] - kLibraryPixelOffset, det->p[k][1] - kLibraryPixelOffset};
    d.centre = {det->c[0] - kLibraryPixelOffset, det->c[1] - kLibraryPixelOffset};
    detections->push_back(d);
  }
  apriltag_detections_destroy(found);
  std::stable_sort(detections->begin(), detections->end(),
                   [](const TagDetection& a, const TagDetection& b) { return a.id < b.id; });
  return DetectStatus{};
}

}  // namespace vfg::cam
