#include "cosim/measurement_gate.h"

namespace vfg::cosim {
namespace {

constexpr int kVisionCodeBase = 10;  // trace code of vision reason r: 10 + EnumCode(r)

}  // namespace

int PoseAvailability::TraceCode() const {
  return state == Availability::kVisionUnavailable ? kVisionCodeBase + EnumCode(vision_reason)
                                                   : EnumCode(state);
}

std::map<int, std::string> AvailabilityCodeLegend() {
  std::map<int, std::string> legend = EnumCodeLegend<Availability>();
  legend.erase(EnumCode(Availability::kVisionUnavailable));
  for (const auto& [code, name] : EnumCodeLegend<cam::UnavailableReason>())
    legend[kVisionCodeBase + code] = name;
  return legend;
}

MeasurementGate::MeasurementGate(const Scenario& scenario, std::vector<CameraRig*> rigs,
                                 bool reads_truth)
    : sc_(scenario),
      rigs_(std::move(rigs)),
      reads_truth_(reads_truth),
      camera_latest_(rigs_.size()),
      contributions_(rigs_.size(), 0) {
  if (rigs_.size() < 2) return;
  std::vector<const CameraSetup*> cameras;
  for (const CameraRig* r : rigs_) cameras.push_back(&r->setup());
  fusion_ = std::make_unique<PoseFusion>(cameras, scenario.estimation.vision.value);
}

MeasurementGate::~MeasurementGate() = default;

// The measurement released at t: the one camera's, or the fusion of those released now.
std::optional<CameraMeasurement> MeasurementGate::Released(TimeUs t) {
  if (!fusion_) {
    std::optional<CameraMeasurement> m = rigs_.front()->TakeReleased(t);
    if (m) camera_latest_[0] = m;
    return m;
  }
  std::vector<std::optional<CameraMeasurement>> released(rigs_.size());
  bool any = false;
  for (std::size_t i = 0; i < rigs_.size(); ++i) {
    released[i] = rigs_[i]->TakeReleased(t);
    if (released[i]) camera_latest_[i] = released[i], any = true;
  }
  if (!any) return std::nullopt;
  CameraMeasurement fused = fusion_->Fuse(released);
  for (std::size_t i = 0; i < rigs_.size(); ++i)
    if (!fused.contributions[i].tag_ids.empty()) ++contributions_[i];
  return fused;
}

std::optional<control::PoseMeasurement> MeasurementGate::At(TimeUs t, const sim::ObjectState& truth,
                                                            const model::KinematicsData& kin) {
  if (sc_.estimation.propagate_with_fingertips) Remember(t, kin);
  if (reads_truth_) {
    availability_.state = Availability::kAvailable;
    return control::PoseMeasurement{truth.X_WO.translation(), truth.X_WO.linear()};
  }
  if (std::optional<CameraMeasurement> m = Released(t)) {
    consecutive_valid_ = m->valid ? consecutive_valid_ + 1 : 0;
    latest_ = std::move(m);
  }
  Classify(t);
  if (!available_) return std::nullopt;
  control::PoseMeasurement m{latest_->X_WO.translation(), latest_->X_WO.linear()};
  if (sc_.estimation.propagate_with_fingertips) Propagate(latest_->t_capture_us, kin, &m);
  return m;
}

// Availability of the newest measurement at t (a recovering pose keeps the previous verdict).
void MeasurementGate::Classify(TimeUs t) {
  PoseAvailability& a = availability_;
  if (!latest_) {
    a.state = Availability::kNoMeasurementYet;
    available_ = false;
  } else if (!latest_->valid) {
    a.state = Availability::kVisionUnavailable;
    a.vision_reason = latest_->reason;
    available_ = false;
  } else if (UsToSeconds(t - latest_->t_capture_us) > sc_.estimation.max_measurement_age_s) {
    a.state = Availability::kStale;
    available_ = false;
  } else if (!available_ && consecutive_valid_ < sc_.estimation.recovery_frames) {
    a.state = Availability::kRecovering;
  } else {
    a.state = Availability::kAvailable;
    available_ = true;
  }
}

// Fingertip frames at each control update, kept as long as a measurement may be used.
void MeasurementGate::Remember(TimeUs t, const model::KinematicsData& kin) {
  history_.push_back({t, {kin.X_WT}});
  const TimeUs keep = SecondsToUs(sc_.estimation.max_measurement_age_s) + 100000;
  while (!history_.empty() && history_.front().first < t - keep) history_.pop_front();
}

// Carries a measurement from its capture time to now with the virtual frame's motion since.
void MeasurementGate::Propagate(TimeUs t_capture, const model::KinematicsData& kin,
                                control::PoseMeasurement* m) const {
  const control::FingertipSnapshot* then = nullptr;
  for (const auto& [t, snapshot] : history_) {
    if (t > t_capture) break;
    then = &snapshot;
  }
  if (!then) return;
  Eigen::Vector3d d;
  Eigen::Matrix3d dR;
  control::VirtualFrameMotion(sc_.controller.virtual_frame, *then, kin.X_WT, &d, &dR);
  m->x += d;
  m->R = dR * m->R;
}

}  // namespace vfg::cosim
