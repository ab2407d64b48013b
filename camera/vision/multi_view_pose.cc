#include "camera/vision/multi_view_pose.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>

#include "camera/opencv_camera.h"
#include "camera/vision/pose_gates.h"
#include "core/rotation.h"

namespace vfg::cam {
namespace {

constexpr double kBehindCamera = 1e12;  // squared error of a corner behind its camera

// One gated tag of one view.
struct Observation {
  std::size_t view = 0;
  const GatedTag* tag = nullptr;
};

// A pose hypothesis and its RMS reprojection error over the observations in use.
struct Candidate {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  double rms = 0.0;
};

class JointFit {
 public:
  // `noise_floor_px`: the smallest corner noise a tag's weight assumes.
  JointFit(std::span<const PoseView> views, double noise_floor_px)
      : views_(views), noise_floor_px_(noise_floor_px) {
    for (const PoseView& v : views) X_CW_.push_back(v.X_WC.inverse());
  }

  // A tag's corners count by the inverse of the noise its verifier saw on them: the largest of
  // the floor, its edges' spread and its edges' offset at the corners.
  double Weight(const Observation& o) const {
    return 1.0 / std::max({noise_floor_px_, o.tag->edge_noise_px, o.tag->corner_offset_px});
  }
  double WeightedCost(const Eigen::Isometry3d& X_WO, std::span<const Observation> obs) const {
    double sum = 0.0;
    for (const Observation& o : obs) sum += Weight(o) * Weight(o) * SquaredError(X_WO, o);
    return sum;
  }

  // Sum of squared pixel errors of one tag's corners under X_WO.
  double SquaredError(const Eigen::Isometry3d& X_WO, const Observation& o) const {
    const Intrinsics& k = views_[o.view].intrinsics;
    double sum = 0.0;
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector3d p = X_CW_[o.view] * (X_WO * o.tag->p_O[c]);
      if (p.z() <= 1e-9) return kBehindCamera;
      const double du = k.fx * p.x() / p.z() + k.cx - o.tag->ideal[c].x();
      const double dv = k.fy * p.y() / p.z() + k.cy - o.tag->ideal[c].y();
      sum += du * du + dv * dv;
    }
    return sum;
  }
  double TagRms(const Eigen::Isometry3d& X_WO, const Observation& o) const {
    return std::sqrt(SquaredError(X_WO, o) / 4.0);
  }
  double Rms(const Eigen::Isometry3d& X_WO, std::span<const Observation> obs) const {
    double sum = 0.0;
    for (const Observation& o : obs) sum += SquaredError(X_WO, o);
    return std::sqrt(sum / (4.0 * static_cast<double>(obs.size())));
  }

  // Residuals and their Jacobian with respect to (w, v) of R <- Exp(w) R, x <- x + v (world),
  // each tag's rows scaled by `weighted` ? Weight : 1.
  void Linearise(const Eigen::Isometry3d& X_WO, std::span<const Observation> obs,
                 Eigen::MatrixXd* J, Eigen::VectorXd* r, bool weighted) const {
    J->resize(8 * static_cast<Eigen::Index>(obs.size()), 6);
    r->resize(8 * static_cast<Eigen::Index>(obs.size()));
    Eigen::Index row = 0;
    for (const Observation& o : obs) {
      const Intrinsics& k = views_[o.view].intrinsics;
      const Eigen::Matrix3d& R_CW = X_CW_[o.view].linear();
      for (int c = 0; c < 4; ++c, row += 2) {
        const Eigen::Vector3d r_W = X_WO.linear() * o.tag->p_O[c];
        const Eigen::Vector3d p = X_CW_[o.view] * (r_W + X_WO.translation());
        Eigen::Matrix<double, 2, 3> P;
        P << k.fx / p.z(), 0.0, -k.fx * p.x() / (p.z() * p.z()), 0.0, k.fy / p.z(),
            -k.fy * p.y() / (p.z() * p.z());
        J->block<2, 3>(row, 0) = -P * R_CW * Skew(r_W);
        J->block<2, 3>(row, 3) = P * R_CW;
        (*r)(row) = k.fx * p.x() / p.z() + k.cx - o.tag->ideal[c].x();
        (*r)(row + 1) = k.fy * p.y() / p.z() + k.cy - o.tag->ideal[c].y();
        if (weighted) {
          J->block<2, 6>(row, 0) *= Weight(o);
          r->segment<2>(row) *= Weight(o);
        }
      }
    }
  }

  // Levenberg-Marquardt over all corners of `obs` (weighted), from X_WO.
  Candidate Refine(const Eigen::Isometry3d& start, std::span<const Observation> obs) const {
    Eigen::Isometry3d best = start;
    double cost = WeightedCost(start, obs);
    double lambda = 1e-3;
    Eigen::MatrixXd J;
    Eigen::VectorXd r;
    for (int iteration = 0; iteration < 50 && Rms(best, obs) < kBehindCamera; ++iteration) {
      Linearise(best, obs, &J, &r, true);
      const Eigen::Matrix<double, 6, 6> JtJ = J.transpose() * J;
      const Eigen::Matrix<double, 6, 1> g = J.transpose() * r;
      Eigen::Matrix<double, 6, 6> H = JtJ;
      H.diagonal() += lambda * JtJ.diagonal().cwiseMax(1e-12);
      const Eigen::Matrix<double, 6, 1> step = -H.ldlt().solve(g);
      if (!step.allFinite()) break;
      Eigen::Isometry3d next = best;
      next.linear() = ExpSO3(step.head<3>()) * best.linear();
      next.translation() += step.tail<3>();
      const double next_cost = WeightedCost(next, obs);
      if (next_cost < cost) {
        const bool converged = cost - next_cost < 1e-12 * std::max(1.0, cost);
        best = next;
        cost = next_cost;
        lambda = std::max(lambda / 10.0, 1e-9);
        if (converged || step.norm() < 1e-12) break;
      } else {
        lambda *= 10.0;
        if (lambda > 1e9) break;
      }
    }
    return {best, Rms(best, obs)};
  }

  // The two IPPE solutions of one tag, as world-frame object poses.
  std::vector<Eigen::Isometry3d> Seeds(const Observation& o) const {
    const std::array<Eigen::Vector3d, 4> c_T = TagCornersInTag(o.tag->size_m);
    std::array<cv::Point3d, 4> object;
    std::array<cv::Point2d, 4> image;
    for (int c = 0; c < 4; ++c) {
      object[c] = {c_T[c].x(), c_T[c].y(), 0.0};
      image[c] = {o.tag->ideal[c].x(), o.tag->ideal[c].y()};
    }
    std::vector<cv::Mat> rvecs, tvecs;
    std::vector<Eigen::Isometry3d> out;
    try {
      cv::solvePnPGeneric(object, image, CameraMatrix(views_[o.view].intrinsics), cv::noArray(),
                          rvecs, tvecs, false, cv::SOLVEPNP_IPPE_SQUARE);
    } catch (const cv::Exception&) {
      return out;  // degenerate corners
    }
    for (std::size_t s = 0; s < rvecs.size(); ++s) {
      cv::Matx33d R;
      cv::Rodrigues(rvecs[s], R);
      Eigen::Isometry3d X_CT = Eigen::Isometry3d::Identity();
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) X_CT.linear()(i, j) = R(i, j);
        X_CT.translation()(i) = tvecs[s].at<double>(i);
      }
      out.push_back(views_[o.view].X_WC * X_CT * o.tag->X_OT.inverse());
    }
    return out;
  }

  // The best candidate and, if one differs from it by more than 1 degree, the second best, both
  // refined over all observations.
  std::vector<Candidate> Candidates(std::span<const Observation> obs) const {
    std::vector<Candidate> seeds;
    for (const Observation& o : obs)
      for (const Eigen::Isometry3d& X : Seeds(o)) seeds.push_back({X, Rms(X, obs)});
    std::sort(seeds.begin(), seeds.end(),
              [](const Candidate& a, const Candidate& b) { return a.rms < b.rms; });
    std::vector<Candidate> out;
    if (seeds.empty()) return out;
    out.push_back(Refine(seeds.front().X_WO, obs));
    for (std::size_t i = 1; i < seeds.size(); ++i) {
      if (RotationDistance(seeds[i].X_WO.linear(), out[0].X_WO.linear()) < Radians(1.0)) continue;
      const Candidate second = Refine(seeds[i].X_WO, obs);
      if (RotationDistance(second.X_WO.linear(), out[0].X_WO.linear()) >= Radians(1.0)) {
        out.push_back(second);
        if (out[1].rms < out[0].rms) std::swap(out[0], out[1]);
      }
      break;
    }
    return out;
  }

  // Predicted 1-sigma errors (worst direction) of the object origin [m] and orientation [rad].
  std::pair<double, double> Sigma(const Eigen::Isometry3d& X_WO, std::span<const Observation> obs,
                                  double sigma_px) const {
    Eigen::MatrixXd J;
    Eigen::VectorXd r;
    Linearise(X_WO, obs, &J, &r, false);
    return PoseSigmaFromNormalMatrix(J.transpose() * J, sigma_px);
  }

 private:
  std::span<const PoseView> views_;
  double noise_floor_px_;
  std::vector<Eigen::Isometry3d> X_CW_;
};

std::string TagList(std::span<const Observation> obs) {
  std::string s;
  for (const Observation& o : obs) {
    if (!s.empty()) s += ", ";
    s += fmt::format("{}:{}", o.view, o.tag->id);
  }
  return s;
}

// One EstimateMultiView call: the stages in order, the rejections collected on the way.
class MultiViewFit {
 public:
  MultiViewFit(const PoseEstimatorConfig& g, std::span<const PoseView> views, TimeUs t)
      : g_(g), views_(views), t_(t), fit_(views, g.corner_noise_px) {
    for (std::size_t v = 0; v < views.size(); ++v) {
      for (const GatedTag& tag : views[v].gated.tags) obs_.push_back({v, &tag});
      rejected_.insert(rejected_.end(), views[v].gated.rejected.begin(),
                       views[v].gated.rejected.end());
    }
  }

  MultiViewPose Run(PoseEstimatorState* state) {
    ++state->images;
    if (obs_.empty()) return NoUsableTag();
    if (auto failed = FitTags()) return Done(*failed);
    const double rms = candidates_[0].rms;
    if (obs_.size() == 1 && rms > g_.max_tag_reprojection_rms_px)
      return Done(Unavailable(
          UnavailableReason::kReprojectionError,
          fmt::format("tag {}: corners fit no square pose (RMS {} px > {} px)", TagList(obs_),
                      vfg::FormatNumber(rms), vfg::FormatNumber(g_.max_tag_reprojection_rms_px))));
    const PoseEstimatorState::Accepted* prev = Previous(*state);
    if (auto failed = Choose(prev)) return Done(*failed);
    double sigma_t = 0.0, sigma_r = 0.0;
    if (auto failed = CheckPrecision(&sigma_t, &sigma_r)) return Done(*failed);
    if (auto failed = CheckConsistency(prev)) return Done(*failed);
    ObjectPoseMeasurement m = Accept(sigma_t, sigma_r);
    state->last = PoseEstimatorState::Accepted{t_, m.X_CO, m.X_WO};
    ++state->accepted;
    return Done(m);
  }

 private:
  PoseResult Unavailable(UnavailableReason reason, std::string detail) const {
    return cam::Unavailable{t_, reason, std::move(detail), rejected_};
  }

  // No view has a usable tag: the worst of the views' own reasons.
  MultiViewPose NoUsableTag() const {
    UnavailableReason worst = UnavailableReason::kDetectorFailure;
    std::string detail;
    for (std::size_t v = 0; v < views_.size(); ++v) {
      const std::optional<cam::Unavailable>& none = views_[v].gated.none;
      const UnavailableReason r = none ? none->reason : UnavailableReason::kNoTag;
      worst = v == 0 ? r : std::max(worst, r);
      detail += fmt::format("{}view {}: {}", detail.empty() ? "" : "; ", v, EnumName(r));
    }
    return Done(Unavailable(worst, "no usable tag in any view (" + detail + ")"));
  }

  // While the fit is poor, drop the tag that disagrees most with the others and refit.
  std::optional<PoseResult> FitTags() {
    candidates_ = fit_.Candidates(obs_);
    while (!candidates_.empty() && obs_.size() > 1) {
      std::size_t worst = 0;
      double worst_rms = -1.0;
      for (std::size_t i = 0; i < obs_.size(); ++i) {
        const double rms = fit_.TagRms(candidates_[0].X_WO, obs_[i]);
        if (rms > worst_rms) worst_rms = rms, worst = i;
      }
      if (worst_rms <= g_.max_tag_reprojection_rms_px &&
          candidates_[0].rms <= g_.max_reprojection_rms_px)
        break;
      rejected_.push_back({obs_[worst].tag->id, UnavailableReason::kReprojectionError, worst_rms,
                           "px RMS against the other tags"});
      obs_.erase(obs_.begin() + static_cast<std::ptrdiff_t>(worst));
      candidates_ = fit_.Candidates(obs_);
    }
    if (candidates_.empty())
      return Unavailable(UnavailableReason::kReprojectionError,
                         fmt::format("tags [{}]: no pose fits their corners", TagList(obs_)));
    return std::nullopt;
  }

  const PoseEstimatorState::Accepted* Previous(const PoseEstimatorState& state) const {
    if (!state.last || !state.last->X_WO) return nullptr;
    const double dt = UsToSeconds(t_ - state.last->t_capture_us);
    return dt >= 0.0 && dt <= g_.consistency.window_s ? &*state.last : nullptr;
  }

  // The planar ambiguity, settled by the previous estimate when there is a recent one.
  std::optional<PoseResult> Choose(const PoseEstimatorState::Accepted* prev) {
    chosen_ = candidates_[0];
    if (!(candidates_.size() > 1 &&
          CandidatesAmbiguous(g_, candidates_[0].rms, candidates_[1].rms)))
      return std::nullopt;
    ambiguous_ = true;
    if (prev != nullptr) {
      const Eigen::Matrix3d& R_prev = prev->X_WO->linear();
      if (RotationDistance(candidates_[1].X_WO.linear(), R_prev) <
          RotationDistance(candidates_[0].X_WO.linear(), R_prev))
        chosen_ = candidates_[1];
      resolution_ = AmbiguityResolution::kPreviousEstimate;
      return std::nullopt;
    }
    const double apart =
        Degrees(RotationDistance(candidates_[0].X_WO.linear(), candidates_[1].X_WO.linear()));
    if (auto f =
            UnresolvedAmbiguity(g_, TagList(obs_), apart, candidates_[0].rms, candidates_[1].rms))
      return Unavailable(f->reason, f->detail);
    resolution_ = AmbiguityResolution::kUnresolved;
    return std::nullopt;
  }

  std::optional<PoseResult> CheckPrecision(double* sigma_t, double* sigma_r) const {
    double noise = std::max(g_.corner_noise_px, chosen_.rms);
    for (const Observation& o : obs_) noise = std::max(noise, o.tag->edge_noise_px);
    if (chosen_.rms <= g_.max_reprojection_rms_px)
      std::tie(*sigma_t, *sigma_r) = fit_.Sigma(chosen_.X_WO, obs_, noise);
    if (auto f = FitAndPrecision(g_, TagList(obs_), chosen_.rms, *sigma_t, *sigma_r))
      return Unavailable(f->reason, f->detail);
    return std::nullopt;
  }

  std::optional<PoseResult> CheckConsistency(const PoseEstimatorState::Accepted* prev) const {
    if (prev == nullptr) return std::nullopt;
    const double dt = UsToSeconds(t_ - prev->t_capture_us);
    const double moved = (chosen_.X_WO.translation() - prev->X_WO->translation()).norm();
    const double turned = Degrees(RotationDistance(chosen_.X_WO.linear(), prev->X_WO->linear()));
    if (auto f = ConsistencyJump(g_, TagList(obs_), moved, turned, dt))
      return Unavailable(f->reason, f->detail);
    return std::nullopt;
  }

  ObjectPoseMeasurement Accept(double sigma_t, double sigma_r) {
    ObjectPoseMeasurement m;
    m.t_capture_us = t_;
    m.X_WO = chosen_.X_WO;
    m.X_CO = views_[obs_.front().view].X_WC.inverse() * chosen_.X_WO;
    std::vector<std::pair<int, double>> margins;
    for (const Observation& o : obs_) margins.push_back({o.tag->id, o.tag->decision_margin});
    std::sort(margins.begin(), margins.end());
    for (const auto& [id, margin] : margins) {
      if (!m.tag_ids.empty() && m.tag_ids.back() == id) continue;  // seen by several views
      m.tag_ids.push_back(id);
      m.decision_margins.push_back(margin);
    }
    m.reprojection_rms_px = chosen_.rms;
    m.translation_sigma_m = sigma_t;
    m.rotation_sigma_deg = Degrees(sigma_r);
    m.ambiguous = ambiguous_;
    m.resolution = resolution_;
    m.rejected = rejected_;
    accepted_ = true;
    return m;
  }

  // The result with each view's outcome.
  MultiViewPose Done(PoseResult result) const {
    MultiViewPose out{std::move(result), std::vector<ViewOutcome>(views_.size())};
    const cam::Unavailable* failed = std::get_if<cam::Unavailable>(&out.result);
    for (std::size_t v = 0; v < views_.size(); ++v) {
      ViewOutcome& o = out.views[v];
      const std::optional<cam::Unavailable>& none = views_[v].gated.none;
      o.reason = none ? none->reason : UnavailableReason::kReprojectionError;
      if (!none && failed) o.reason = failed->reason;
      if (!accepted_) continue;
      std::vector<Observation> mine;
      for (const Observation& ob : obs_)
        if (ob.view == v) mine.push_back(ob), o.tag_ids.push_back(ob.tag->id);
      std::sort(o.tag_ids.begin(), o.tag_ids.end());
      if (!mine.empty()) o.rms_px = fit_.Rms(chosen_.X_WO, mine);
    }
    return out;
  }

  const PoseEstimatorConfig& g_;
  std::span<const PoseView> views_;
  TimeUs t_;
  JointFit fit_;
  std::vector<Observation> obs_;
  std::vector<TagRejection> rejected_;
  std::vector<Candidate> candidates_;
  Candidate chosen_;
  bool ambiguous_ = false;
  AmbiguityResolution resolution_ = AmbiguityResolution::kNone;
  bool accepted_ = false;
};

}  // namespace

MultiViewPose EstimateMultiView(const PoseEstimatorConfig& config, std::span<const PoseView> views,
                                TimeUs t_capture_us, PoseEstimatorState* state) {
  return MultiViewFit(config, views, t_capture_us).Run(state);
}

}  // namespace vfg::cam
