#pragma once
// AprilTag detection: a RAII wrapper around the apriltag C library (which stays out of this
// header). Corners come back in OpenCV's pixel convention (pixel centres at integer coordinates;
// the library's +0.5 px offset removed) and still distorted: undistortion belongs to the pose
// stage, which knows the camera model.

#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/config_node.h"
#include "core/field_list.h"

namespace vfg::cam {

/// Detector settings (YAML mapping `detector`, all keys optional).
struct DetectorConfig {
  /// Tag family; only "tag36h11" (the prism's) is supported.
  std::string family = "tag36h11";
  /// Worker threads of the library (1 = run in the calling thread, no worker pool).
  int threads = 1;
  /// Quad detection on an image decimated by this factor (1 = full resolution). Decoding and
  /// edge refinement always use the full-resolution image.
  double decimate = 2.0;
  /// Gaussian blur sigma for quad detection [px]; 0 = off, < 0 sharpens.
  double sigma = 0.0;
  /// Refine quad edges on the full-resolution image (needed for accuracy when decimating).
  bool refine_edges = true;
  /// Sharpening of the decoded samples (the library's default 0.25).
  double decode_sharpening = 0.25;
  /// Bit errors the library corrects when decoding (0..3); reported as `hamming`.
  int max_bits_corrected = 2;

  /// The field list (core/field_list.h).
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("family", s.family);
    v("threads", s.threads, Between(1, 64));
    v("decimate", s.decimate);
    v("sigma", s.sigma, Between(-10, 10, "px"));
    v("refine_edges", s.refine_edges);
    v("decode_sharpening", s.decode_sharpening, Between(0, 10));
    v("max_bits_corrected", s.max_bits_corrected, Between(0, 3));
  }
  /// The family and the decimation factors the library supports.
  void Check(FieldChecker& c) const;
  /// Throws vfg::Error naming the first invalid field.
  void Validate() const;
  /// The pixel grid of the library's threshold tiles (4 x 4 pixels of the decimated image): a
  /// region of interest aligned to it changes the thresholds of only the tiles along its edge.
  int ThresholdTilePx() const;
};

/// Photometric check of a detected quad against the image (TagEdgeVerifier, tag_verifier.h):
/// does the image show the tag's black-to-white step all along each detected edge? Occluders
/// and the image border make the library report quads whose corners are not the tag's.
struct EdgeCheck {
  /// False until a TagEdgeVerifier has filled the fields below.
  bool verified = false;
  /// Smallest fraction, over the four edges, of edge samples showing the expected step.
  double support = 0.0;
  /// Largest distance [px, undistorted] between a detected edge and the step the image shows,
  /// at the edge's ends (a straight line fitted to the step along the edge).
  double max_offset_px = 0.0;
  /// Largest distance [px] of one edge sample's step from the straight line fitted along its
  /// edge: a dark occluder merged with the black border bends the visible edge.
  double max_residual_px = 0.0;
  /// Robust spread of those distances (1.4826 x median absolute deviation) [px]: image noise.
  double residual_sigma_px = 0.0;
  /// Median height of the step (white minus black) [grey levels].
  double contrast = 0.0;
  /// Cells of the printed pattern (quiet zone, black border and code: 10 x 10 for tag36h11)
  /// that do not read clearly as the decoded id's pattern says: on the wrong side of the
  /// black/white midpoint, or within a quarter of the contrast of it.
  int cell_mismatches = 0;
};

/// One decoded tag. Corners are in the library's order p[0..3] (see tag_layout.h: bottom-left,
/// bottom-right, top-right, top-left of the printed tag), in distorted image pixels with
/// OpenCV's convention (pixel centres at integers).
struct TagDetection {
  int id = -1;
  /// Bits corrected to decode the id.
  int hamming = 0;
  /// The library's decision margin: mean distance of the sampled bits from the threshold
  /// [grey levels]; small values mean a weak or damaged code.
  double decision_margin = 0.0;
  std::array<cv::Point2d, 4> corners;
  cv::Point2d centre;
  EdgeCheck edge;
};

/// Outcome of one detection call. `ok == false` means the library failed (e.g. its worker
/// threads could not be started): the detection list is then empty and means nothing, which is
/// not the same as "no tag in view".
struct [[nodiscard]] DetectStatus {
  bool ok = true;
  /// errno reported by the library on failure (0 if it set none).
  int error_number = 0;
  /// What failed, for logs.
  std::string message;
};

/// The apriltag detector for one family, configured once. Not thread-safe: use one per thread.
class TagDetector {
 public:
  explicit TagDetector(const DetectorConfig& config);
  ~TagDetector();
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;
  TagDetector(TagDetector&&) noexcept;
  TagDetector& operator=(TagDetector&&) noexcept;

  /// Detects tags in an 8-bit grey (CV_8UC1) or colour (CV_8UC3, B G R) image. Fills `detections`
  /// (cleared first; its capacity is reused) sorted by id. Throws vfg::Error for an image of
  /// another type; library failures are returned, not thrown.
  DetectStatus Detect(const cv::Mat& image, std::vector<TagDetection>* detections);

  const DetectorConfig& config() const { return config_; }

 private:
  struct Impl;
  DetectorConfig config_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vfg::cam
