#include "camera/vision/pose_estimator.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <optional>
#include <tuple>

#include "camera/opencv_camera.h"
#include "camera/vision/pose_gates.h"
#include "core/error.h"
#include "core/rotation.h"

namespace vfg::cam {
namespace {

// A layout tag that passed the image gates, with its corners ready for PnP.
struct UsableTag {
  const TagPlacement* placement = nullptr;
  double decision_margin = 0.0;
  double edge_noise_px = 0.0;        // the verifier's spread of edge positions (0 if not verified)
  double corner_offset_px = 0.0;     // the verifier's largest edge offset at the corners
  std::array<cv::Point2d, 4> ideal;  // undistorted pixels
  std::array<cv::Point3d, 4> p_O;    // corners in the object frame
};

// An object pose hypothesis and its RMS reprojection error over the corners in use.
struct Candidate {
  Eigen::Isometry3d X_CO = Eigen::Isometry3d::Identity();
  double rms = 0.0;
};

Eigen::Isometry3d FromRvecTvec(const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
  cv::Matx33d R;
  cv::Rodrigues(rvec, R);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = R(r, c);
    X.translation()(r) = tvec[r];
  }
  return X;
}

void ToRvecTvec(const Eigen::Isometry3d& X, cv::Vec3d* rvec, cv::Vec3d* tvec) {
  cv::Matx33d R;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = X.linear()(r, c);
    (*tvec)[r] = X.translation()(r);
  }
  cv::Rodrigues(R, *rvec);
}

// Sum of squared pixel errors of one tag's corners under X_CO (points behind the camera count
// as a huge error).
double SquaredError(const Eigen::Isometry3d& X_CO, const UsableTag& tag, const Intrinsics& k) {
  double sum = 0.0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p = X_CO * Eigen::Vector3d(tag.p_O[i].x, tag.p_O[i].y, tag.p_O[i].z);
    if (p.z() <= 1e-9) return 1e12;
    const double du = k.fx * p.x() / p.z() + k.cx - tag.ideal[i].x;
    const double dv = k.fy * p.y() / p.z() + k.cy - tag.ideal[i].y;
    sum += du * du + dv * dv;
  }
  return sum;
}

double Rms(const Eigen::Isometry3d& X_CO, std::span<const UsableTag> tags, const Intrinsics& k) {
  double sum = 0.0;
  for (const UsableTag& t : tags) sum += SquaredError(X_CO, t, k);
  return std::sqrt(sum / (4.0 * static_cast<double>(tags.size())));
}

// The two IPPE_SQUARE solutions for one tag, as object poses.
std::vector<Candidate> TagCandidates(const UsableTag& tag, const cv::Mat& K, const Intrinsics& k) {
  const std::array<Eigen::Vector3d, 4> c_T = TagCornersInTag(tag.placement->size_m);
  std::array<cv::Point3d, 4> object;
  for (int i = 0; i < 4; ++i) object[i] = {c_T[i].x(), c_T[i].y(), 0.0};
  std::vector<cv::Mat> rvecs, tvecs;
  cv::solvePnPGeneric(object, tag.ideal, K, cv::noArray(), rvecs, tvecs, false,
                      cv::SOLVEPNP_IPPE_SQUARE);
  std::vector<Candidate> out;
  const Eigen::Isometry3d X_TO = tag.placement->X_OT.inverse();
  for (std::size_t s = 0; s < rvecs.size(); ++s) {
    Candidate c;
    c.X_CO = FromRvecTvec(cv::Vec3d(rvecs[s]), cv::Vec3d(tvecs[s])) * X_TO;
    c.rms = std::sqrt(SquaredError(c.X_CO, tag, k) / 4.0);
    out.push_back(c);
  }
  return out;
}

// Levenberg-Marquardt refinement of X_CO over all corners of `tags`.
Candidate Refine(const Eigen::Isometry3d& X_CO, std::span<const UsableTag> tags, const cv::Mat& K,
                 const Intrinsics& k) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  object.reserve(4 * tags.size());
  image.reserve(4 * tags.size());
  for (const UsableTag& t : tags) {
    object.insert(object.end(), t.p_O.begin(), t.p_O.end());
    image.insert(image.end(), t.ideal.begin(), t.ideal.end());
  }
  cv::Vec3d rvec, tvec;
  ToRvecTvec(X_CO, &rvec, &tvec);
  cv::solvePnPRefineLM(
      object, image, K, cv::noArray(), rvec, tvec,
      cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 1e-10));
  Candidate c;
  c.X_CO = FromRvecTvec(rvec, tvec);
  c.rms = Rms(c.X_CO, tags, k);
  // LM cannot make things worse than its start; keep the start if it somehow did.
  const double start = Rms(X_CO, tags, k);
  if (!(c.rms <= start)) {
    c.X_CO = X_CO;
    c.rms = start;
  }
  return c;
}

// Best and (if distinct) second-best object pose over all corners of `tags`: every tag's two
// IPPE solutions seed a candidate; the best seed and the best seed that differs from it are
// refined by LM.
std::vector<Candidate> ObjectCandidatesOrThrow(std::span<const UsableTag> tags, const cv::Mat& K,
                                               const Intrinsics& k) {
  if (tags.size() == 1) {
    std::vector<Candidate> c = TagCandidates(tags[0], K, k);
    std::sort(c.begin(), c.end(),
              [](const Candidate& a, const Candidate& b) { return a.rms < b.rms; });
    return c;
  }
  std::vector<Candidate> seeds;
  for (const UsableTag& t : tags)
    for (Candidate c : TagCandidates(t, K, k)) {
      c.rms = Rms(c.X_CO, tags, k);
      seeds.push_back(c);
    }
  std::sort(seeds.begin(), seeds.end(),
            [](const Candidate& a, const Candidate& b) { return a.rms < b.rms; });
  std::vector<Candidate> out;
  if (seeds.empty()) return out;
  out.push_back(Refine(seeds.front().X_CO, tags, K, k));
  // Distinct: rotated by more than 1 degree from the refined best.
  for (std::size_t i = 1; i < seeds.size(); ++i) {
    if (RotationDistance(seeds[i].X_CO.linear(), out[0].X_CO.linear()) < Radians(1.0)) continue;
    Candidate second = Refine(seeds[i].X_CO, tags, K, k);
    if (RotationDistance(second.X_CO.linear(), out[0].X_CO.linear()) >= Radians(1.0)) {
      out.push_back(second);
      if (out[1].rms < out[0].rms) std::swap(out[0], out[1]);
    }
    break;
  }
  return out;
}

// The measure that fails the photometric gates, tested in this order, or none.
struct EdgeFailure {
  const char* measure = nullptr;
  double value = 0.0;
};
EdgeFailure FailedEdgeCheck(const EdgeCheck& e, const PoseEstimatorConfig& g) {
  if (!e.verified) return {"edges not verified", 0.0};
  if (e.support < g.min_edge_support) return {"edge support", e.support};
  if (e.contrast < g.min_edge_contrast) return {"edge contrast", e.contrast};
  const double sigma = e.residual_sigma_px;
  if (e.max_offset_px > std::max(g.max_edge_offset_px, 0.5 * g.edge_noise_sigmas * sigma))
    return {"edge offset px", e.max_offset_px};
  if (e.max_residual_px > std::max(g.max_edge_residual_px, g.edge_noise_sigmas * sigma))
    return {"edge residual px", e.max_residual_px};
  if (e.cell_mismatches > g.max_cell_mismatches)
    return {"mismatched cells", static_cast<double>(e.cell_mismatches)};
  return {};
}

// Predicted 1-sigma errors of the object origin [m] and orientation [rad], worst direction:
// covariance sigma_px^2 (J^T J)^-1 of the perturbation p_C = Exp(w) R p_O + t + v, with J the
// Jacobian of all corners' pixels with respect to (w, v).
std::pair<double, double> PoseSigma(const Eigen::Isometry3d& X_CO, std::span<const UsableTag> tags,
                                    const Intrinsics& k, double sigma_px) {
  Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
  for (const UsableTag& tag : tags) {
    for (const cv::Point3d& c : tag.p_O) {
      const Eigen::Vector3d r = X_CO.linear() * Eigen::Vector3d(c.x, c.y, c.z);
      const Eigen::Vector3d p = r + X_CO.translation();
      // d(pixel)/d(p_C), then d(p_C)/d(w) = -[r]x and d(p_C)/d(v) = I.
      Eigen::Matrix<double, 2, 3> P;
      P << k.fx / p.z(), 0.0, -k.fx * p.x() / (p.z() * p.z()), 0.0, k.fy / p.z(),
          -k.fy * p.y() / (p.z() * p.z());
      Eigen::Matrix<double, 2, 6> J;
      J.leftCols<3>() = -P * Skew(r);
      J.rightCols<3>() = P;
      JtJ += J.transpose() * J;
    }
  }
  return PoseSigmaFromNormalMatrix(JtJ, sigma_px);
}

// The same, with OpenCV's failures on degenerate corners (thrown) turned into "no candidate".
std::vector<Candidate> ObjectCandidates(std::span<const UsableTag> tags, const cv::Mat& K,
                                        const Intrinsics& k) {
  try {
    return ObjectCandidatesOrThrow(tags, K, k);
  } catch (const cv::Exception&) {
    return {};
  }
}

std::string TagList(std::span<const UsableTag> tags) {
  std::string s;
  for (const UsableTag& t : tags) s += fmt::format("{}{}", s.empty() ? "" : ", ", t.placement->id);
  return s;
}

// The previous accepted estimate, when recent enough to compare with (in the world frame when
// both the camera pose and the previous X_WO are known, else in the camera frame).
struct Previous {
  const PoseEstimatorState::Accepted* accepted = nullptr;
  double dt = -1.0;  // since it [s]
  bool world = false;
  std::optional<Eigen::Isometry3d> X_WC;
  // X_CO as it is compared with the previous estimate.
  Eigen::Isometry3d Compared(const Eigen::Isometry3d& X_CO) const {
    return world ? Eigen::Isometry3d(*X_WC * X_CO) : X_CO;
  }
  Eigen::Isometry3d Pose() const { return world ? *accepted->X_WO : accepted->X_CO; }
};

Previous FindPrevious(const PoseEstimatorState& state, TimeUs t_capture_us,
                      const std::optional<Eigen::Isometry3d>& X_WC, double window_s) {
  Previous p;
  p.X_WC = X_WC;
  p.dt = state.last ? UsToSeconds(t_capture_us - state.last->t_capture_us) : -1.0;
  if (state.last && p.dt >= 0.0 && p.dt <= window_s) p.accepted = &*state.last;
  p.world = X_WC.has_value() && p.accepted != nullptr && p.accepted->X_WO.has_value();
  return p;
}

// The candidate taken and how the planar ambiguity was settled.
struct Choice {
  Candidate chosen;
  bool ambiguous = false;
  AmbiguityResolution resolution = AmbiguityResolution::kNone;
};

// One Estimate call: the stages in order, the rejections collected on the way.
class PoseFit {
 public:
  PoseFit(const PoseEstimatorConfig& g, const Intrinsics& k, const Distortion& d,
          const TagLayout& layout, TimeUs t_capture_us)
      : g_(g), k_(k), d_(d), layout_(layout), t_(t_capture_us), K_(CameraMatrix(k)) {}

  PoseResult Unavailable(UnavailableReason reason, std::string detail) const {
    return cam::Unavailable{t_, reason, std::move(detail), rejected_};
  }

  const std::vector<TagRejection>& rejected() const { return rejected_; }

  // 1. Image gates on each detection of a layout tag (ids of other tags are ignored).
  std::vector<const TagDetection*> GateDetections(std::span<const TagDetection> detections,
                                                  int* layout_tags_seen) {
    std::vector<const TagDetection*> passed;
    for (const TagDetection& d : detections) {
      if (layout_.FindTag(d.id) == nullptr) continue;
      ++*layout_tags_seen;
      const auto reject = [&](UnavailableReason r, double v, const char* what) {
        rejected_.push_back({d.id, r, v, what});
      };
      const long copies = std::count_if(detections.begin(), detections.end(),
                                        [&](const TagDetection& o) { return o.id == d.id; });
      double border = std::numeric_limits<double>::infinity();
      for (const cv::Point2d& p : d.corners)
        border = std::min({border, p.x, p.y, k_.width - 1 - p.x, k_.height - 1 - p.y});
      if (copies > 1) {
        reject(UnavailableReason::kDuplicateTag, static_cast<double>(copies), "detections");
      } else if (d.hamming > g_.max_hamming) {
        reject(UnavailableReason::kHamming, d.hamming, "corrected bits");
      } else if (d.decision_margin < g_.min_decision_margin) {
        reject(UnavailableReason::kDecisionMargin, d.decision_margin, "decision margin");
      } else if (border < g_.min_border_distance_px) {
        reject(UnavailableReason::kImageBorder, border, "px from the border");
      } else {
        passed.push_back(&d);
      }
    }
    return passed;
  }

  // 2. The corners of the tags that passed, undistorted (P = K: ideal pixels); gates on size and
  // on the edge check.
  std::vector<UsableTag> UsableTags(const std::vector<const TagDetection*>& passed) {
    std::vector<cv::Point2d> distorted, ideal;
    distorted.reserve(4 * passed.size());
    for (const TagDetection* d : passed)
      distorted.insert(distorted.end(), d->corners.begin(), d->corners.end());
    if (!distorted.empty() && !d_.IsZero()) {
      cv::undistortPoints(
          distorted, ideal, K_, DistortionVector(d_), cv::noArray(), K_,
          cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 1e-6));
    } else {
      ideal = distorted;
    }
    std::vector<UsableTag> tags;
    tags.reserve(passed.size());
    for (std::size_t i = 0; i < passed.size(); ++i) {
      const UsableTag t = Usable(*passed[i], &ideal[4 * i]);
      if (Passes(t, *passed[i])) tags.push_back(t);
    }
    return tags;
  }

  // Why no tag is usable: none of the layout seen, or the gate the most promising one failed
  // (the latest in gate order).
  PoseResult NoUsableTag(int layout_tags_seen, std::size_t detections) const {
    if (layout_tags_seen == 0)
      return Unavailable(UnavailableReason::kNoTag,
                         fmt::format("no tag of the layout among {} detections", detections));
    UnavailableReason worst = rejected_.front().reason;
    for (const TagRejection& r : rejected_) worst = std::max(worst, r.reason);
    return Unavailable(worst, RejectSummary());
  }

  // 3. Pose over all usable tags. While the fit is poor (one tag, or all corners together, above
  // its gate), drop the tag that disagrees most with the others and refit.
  std::optional<PoseResult> FitTags(std::vector<UsableTag>* tags,
                                    std::vector<Candidate>* candidates) {
    *candidates = ObjectCandidates(*tags, K_, k_);
    if (candidates->empty()) return NoFit(*tags);
    while (tags->size() > 1) {
      std::size_t worst = 0;
      double worst_rms = -1.0;
      for (std::size_t i = 0; i < tags->size(); ++i) {
        const double rms = std::sqrt(SquaredError((*candidates)[0].X_CO, (*tags)[i], k_) / 4.0);
        if (rms > worst_rms) worst_rms = rms, worst = i;
      }
      if (worst_rms <= g_.max_tag_reprojection_rms_px &&
          (*candidates)[0].rms <= g_.max_reprojection_rms_px)
        break;
      rejected_.push_back({(*tags)[worst].placement->id, UnavailableReason::kReprojectionError,
                           worst_rms, "px RMS against the other tags"});
      tags->erase(tags->begin() + static_cast<std::ptrdiff_t>(worst));
      *candidates = ObjectCandidates(*tags, K_, k_);
      if (candidates->empty()) return NoFit(*tags);
    }
    const double rms = (*candidates)[0].rms;
    if (tags->size() == 1 && rms > g_.max_tag_reprojection_rms_px) {
      rejected_.push_back(
          {(*tags)[0].placement->id, UnavailableReason::kReprojectionError, rms, "px RMS"});
      return Unavailable(UnavailableReason::kReprojectionError,
                         fmt::format("tag {}: corners fit no square pose (RMS {} px > {} px)",
                                     (*tags)[0].placement->id, vfg::FormatNumber(rms),
                                     vfg::FormatNumber(g_.max_tag_reprojection_rms_px)));
    }
    return std::nullopt;
  }

  // 4. The planar ambiguity: settled by the previous estimate when there is a recent one.
  std::optional<PoseResult> Choose(const std::vector<Candidate>& candidates,
                                   const std::vector<UsableTag>& tags, const Previous& prev,
                                   Choice* choice) const {
    choice->chosen = candidates[0];
    if (!(candidates.size() > 1 && CandidatesAmbiguous(g_, candidates[0].rms, candidates[1].rms)))
      return std::nullopt;
    choice->ambiguous = true;
    if (prev.accepted != nullptr) {
      const Eigen::Matrix3d R_prev = prev.Pose().linear();
      const double d0 = RotationDistance(prev.Compared(candidates[0].X_CO).linear(), R_prev);
      const double d1 = RotationDistance(prev.Compared(candidates[1].X_CO).linear(), R_prev);
      if (d1 < d0) choice->chosen = candidates[1];
      choice->resolution = AmbiguityResolution::kPreviousEstimate;
      return std::nullopt;
    }
    const double apart =
        Degrees(RotationDistance(candidates[0].X_CO.linear(), candidates[1].X_CO.linear()));
    if (auto f =
            UnresolvedAmbiguity(g_, TagList(tags), apart, candidates[0].rms, candidates[1].rms))
      return Unavailable(f->reason, f->detail);
    choice->resolution = AmbiguityResolution::kUnresolved;
    return std::nullopt;
  }

  // 5. Overall fit and predicted precision; fills the 1-sigma errors [m], [rad].
  std::optional<PoseResult> CheckPrecision(const Choice& choice, const std::vector<UsableTag>& tags,
                                           double* sigma_t, double* sigma_r) const {
    const Candidate& chosen = choice.chosen;
    double corner_noise = std::max(g_.corner_noise_px, chosen.rms);
    for (const UsableTag& t : tags) corner_noise = std::max(corner_noise, t.edge_noise_px);
    if (chosen.rms <= g_.max_reprojection_rms_px)
      std::tie(*sigma_t, *sigma_r) = PoseSigma(chosen.X_CO, tags, k_, corner_noise);
    if (auto f = FitAndPrecision(g_, TagList(tags), chosen.rms, *sigma_t, *sigma_r))
      return Unavailable(f->reason, f->detail);
    return std::nullopt;
  }

  // 5b. Consistency with the previous estimate (within the motion allowed since).
  std::optional<PoseResult> CheckConsistency(const Choice& choice,
                                             const std::vector<UsableTag>& tags,
                                             const Previous& prev) const {
    if (prev.accepted == nullptr) return std::nullopt;
    const Eigen::Isometry3d now = prev.Compared(choice.chosen.X_CO), before = prev.Pose();
    const double moved = (now.translation() - before.translation()).norm();
    const double turned = Degrees(RotationDistance(now.linear(), before.linear()));
    if (auto f = ConsistencyJump(g_, TagList(tags), moved, turned, prev.dt))
      return Unavailable(f->reason, f->detail);
    return std::nullopt;
  }

  // 6. The accepted measurement.
  ObjectPoseMeasurement Accept(const Choice& choice, std::vector<UsableTag> tags,
                               const std::optional<Eigen::Isometry3d>& X_WC, double sigma_t,
                               double sigma_r) {
    ObjectPoseMeasurement m;
    m.t_capture_us = t_;
    m.X_CO = choice.chosen.X_CO;
    if (X_WC) m.X_WO = *X_WC * choice.chosen.X_CO;
    std::sort(tags.begin(), tags.end(), [](const UsableTag& a, const UsableTag& b) {
      return a.placement->id < b.placement->id;
    });
    for (const UsableTag& t : tags) {
      m.tag_ids.push_back(t.placement->id);
      m.decision_margins.push_back(t.decision_margin);
    }
    m.reprojection_rms_px = choice.chosen.rms;
    m.translation_sigma_m = sigma_t;
    m.rotation_sigma_deg = Degrees(sigma_r);
    m.ambiguous = choice.ambiguous;
    m.resolution = choice.resolution;
    m.rejected = std::move(rejected_);
    return m;
  }

 private:
  // The tag of detection `d` with its undistorted corners `ideal` (four).
  UsableTag Usable(const TagDetection& d, const cv::Point2d* ideal) const {
    UsableTag t;
    t.placement = layout_.FindTag(d.id);
    t.decision_margin = d.decision_margin;
    if (d.edge.verified) {
      t.edge_noise_px = d.edge.residual_sigma_px;
      t.corner_offset_px = d.edge.max_offset_px;
    }
    for (int c = 0; c < 4; ++c) t.ideal[c] = ideal[c];
    const std::array<Eigen::Vector3d, 4> p_O = TagCornersInObject(*t.placement);
    for (int c = 0; c < 4; ++c) t.p_O[c] = {p_O[c].x(), p_O[c].y(), p_O[c].z()};
    return t;
  }

  // The size and edge gates (a failure is recorded as a rejection).
  bool Passes(const UsableTag& t, const TagDetection& d) {
    double side = std::numeric_limits<double>::infinity();
    for (int c = 0; c < 4; ++c) side = std::min(side, cv::norm(t.ideal[c] - t.ideal[(c + 1) % 4]));
    if (side < g_.min_tag_side_px) {
      rejected_.push_back({t.placement->id, UnavailableReason::kTooFewPixels, side, "px edge"});
      return false;
    }
    if (!g_.verify_edges) return true;
    const EdgeFailure failed = FailedEdgeCheck(d.edge, g_);
    if (failed.measure == nullptr) return true;
    rejected_.push_back(
        {t.placement->id, UnavailableReason::kEdgeCheck, failed.value, failed.measure});
    return false;
  }

  PoseResult NoFit(const std::vector<UsableTag>& tags) const {
    return Unavailable(UnavailableReason::kReprojectionError,
                       fmt::format("tags [{}]: no pose fits their corners", TagList(tags)));
  }

  std::string RejectSummary() const {
    std::string s;
    for (const TagRejection& r : rejected_)
      s += fmt::format("{}tag {}: {} ({} {})", s.empty() ? "" : "; ", r.id, EnumName(r.reason),
                       r.measure, vfg::FormatNumber(r.value));
    return s;
  }

  const PoseEstimatorConfig& g_;
  const Intrinsics& k_;
  const Distortion& d_;
  const TagLayout& layout_;
  TimeUs t_;
  cv::Mat K_;
  std::vector<TagRejection> rejected_;
};

}  // namespace

PoseEstimator::PoseEstimator(const PoseEstimatorConfig& config, const CameraConfig& camera,
                             const TagLayout& layout)
    : config_(config),
      intrinsics_(camera.intrinsics),
      distortion_(camera.distortion),
      layout_(layout) {
  config_.Validate();
  if (layout_.family != "tag36h11")
    throw vfg::Error(
        fmt::format("PoseEstimator: tag family '{}' is not supported", layout_.family));
  if (layout_.tags.empty()) throw vfg::Error("PoseEstimator: the tag layout has no tags");
}

PoseResult PoseEstimator::Estimate(std::span<const TagDetection> detections, TimeUs t_capture_us,
                                   const std::optional<Eigen::Isometry3d>& X_WC,
                                   PoseEstimatorState* state) const {
  ++state->images;
  PoseFit fit(config_, intrinsics_, distortion_, layout_, t_capture_us);
  int layout_tags_seen = 0;
  std::vector<UsableTag> tags = fit.UsableTags(fit.GateDetections(detections, &layout_tags_seen));
  if (tags.empty()) return fit.NoUsableTag(layout_tags_seen, detections.size());
  std::vector<Candidate> candidates;
  if (std::optional<PoseResult> failed = fit.FitTags(&tags, &candidates)) return *failed;
  const Previous prev = FindPrevious(*state, t_capture_us, X_WC, config_.consistency.window_s);
  Choice choice;
  double sigma_t = 0.0, sigma_r = 0.0;
  if (std::optional<PoseResult> failed = fit.Choose(candidates, tags, prev, &choice))
    return *failed;
  if (std::optional<PoseResult> failed = fit.CheckPrecision(choice, tags, &sigma_t, &sigma_r))
    return *failed;
  if (std::optional<PoseResult> failed = fit.CheckConsistency(choice, tags, prev)) return *failed;
  ObjectPoseMeasurement m = fit.Accept(choice, std::move(tags), X_WC, sigma_t, sigma_r);
  state->last = PoseEstimatorState::Accepted{t_capture_us, m.X_CO, m.X_WO};
  ++state->accepted;
  return m;
}

GatedTags PoseEstimator::GateTags(std::span<const TagDetection> detections,
                                  TimeUs t_capture_us) const {
  PoseFit fit(config_, intrinsics_, distortion_, layout_, t_capture_us);
  int layout_tags_seen = 0;
  const std::vector<UsableTag> usable =
      fit.UsableTags(fit.GateDetections(detections, &layout_tags_seen));
  GatedTags out;
  for (const UsableTag& u : usable) {
    GatedTag g;
    g.id = u.placement->id;
    g.size_m = u.placement->size_m;
    g.X_OT = u.placement->X_OT;
    g.decision_margin = u.decision_margin;
    g.edge_noise_px = u.edge_noise_px;
    g.corner_offset_px = u.corner_offset_px;
    for (int c = 0; c < 4; ++c) {
      g.ideal[c] = {u.ideal[c].x, u.ideal[c].y};
      g.p_O[c] = {u.p_O[c].x, u.p_O[c].y, u.p_O[c].z};
    }
    out.tags.push_back(g);
  }
  out.rejected = fit.rejected();
  if (out.tags.empty())
    out.none = std::get<Unavailable>(fit.NoUsableTag(layout_tags_seen, detections.size()));
  return out;
}

}  // namespace vfg::cam
