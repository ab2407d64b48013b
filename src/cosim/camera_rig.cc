#include "cosim/camera_rig.h"

#include <chrono>

#include "camera/image_noise.h"
#include "cosim/camera_view.h"

namespace vfg::cosim {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

CameraRig::CameraRig(const CameraSetup& setup, std::unique_ptr<Estimator> estimator,
                     const SceneBuilder& scenes, const model::HandArmModel& hand, int mount_body,
                     bool keep_depth_mask, const RoiOptions& roi, bool whole_images)
    : setup_(setup),
      scenes_(scenes),
      mount_body_(mount_body),
      keep_depth_mask_(keep_depth_mask),
      renderer_(setup.camera),
      estimator_(std::move(estimator)),
      kin_(hand),
      roi_(roi, setup.camera, setup.tags,
           !keep_depth_mask && !whole_images && estimator_->RegionGridPx().has_value(),
           estimator_->RegionGridPx().value_or(1)) {
  StartCapture();
}

CameraRig::~CameraRig() = default;

void CameraRig::StartCapture() {
  const cam::CameraTiming& timing = setup_.camera.timing;
  t_capture_us_ = timing.CaptureTime(capture_index_);
  subframe_times_ = cam::ExposureSubframeTimes(t_capture_us_, timing.exposure_us,
                                               setup_.camera.realism.blur_subframes);
  subframe_scenes_.resize(subframe_times_.size());
  subframe_X_WC_.resize(subframe_times_.size());
  subframe_X_WO_.resize(subframe_times_.size());
  subframe_X_WT_.resize(subframe_times_.size());
  collected_ = 0;
  roi_.BeginCapture(capture_index_);
}

bool CameraRig::Observe(TimeUs t_us, const Eigen::VectorXd& q, const Eigen::Isometry3d& X_WO,
                        const std::vector<OccluderSpec>& occluders) {
  bool completed = false;
  // Several sub-frames (or even captures) may fall inside one physics step: take each at the
  // first physics time at or after it.
  while (collected_ < subframe_times_.size() && t_us >= subframe_times_[collected_]) {
    const auto t0 = std::chrono::steady_clock::now();
    subframe_X_WC_[collected_] =
        BuildCameraView(scenes_, setup_, mount_body_, occluders, q, X_WO, UsToSeconds(t_us), &kin_,
                        &subframe_scenes_[collected_]);
    subframe_X_WO_[collected_] = X_WO;
    subframe_X_WT_[collected_] = kin_.X_WT;
    roi_.AddSubframe(subframe_X_WC_[collected_], kin_.X_WT);
    timings_.scene += SecondsSince(t0);
    if (++collected_ == subframe_times_.size()) {
      Finish();
      completed = true;
    }
  }
  return completed;
}

void CameraRig::Finish() {
  const cam::RenderOutputs outputs =
      keep_depth_mask_ ? cam::RenderOutputs::kRgbDepthMask : cam::RenderOutputs::kRgb;
  auto t0 = std::chrono::steady_clock::now();
  const CapturePlan plan = roi_.Plan();
  renderer_.RenderExposure(subframe_scenes_, subframe_X_WC_, outputs, &frame_.image, plan.region);
  cam::AddCameraNoise(setup_.camera.realism, capture_index_, frame_.image.region,
                      setup_.camera.intrinsics.width, &frame_.image.rgb);
  timings_.render += SecondsSince(t0);

  const std::size_t mid = subframe_scenes_.size() / 2;
  frame_.index = capture_index_;
  frame_.extent = plan.extent;
  frame_.t_capture_us = t_capture_us_;
  frame_.X_WC = subframe_X_WC_[mid];
  frame_.X_WO_true = subframe_X_WO_[mid];
  Estimate estimate = estimator_->Process(frame_);
  frame_.result = std::move(estimate.result);
  frame_.detections = std::move(estimate.detections);
  timings_.detect += estimate.detect_s;
  timings_.pose += estimate.pose_s;
  ++timings_.frames;

  CameraMeasurement m;
  m.frame = capture_index_;
  m.t_capture_us = t_capture_us_;
  m.t_release_us =
      t_capture_us_ + setup_.camera.timing.exposure_us + setup_.camera.timing.latency_us;
  if (const cam::ObjectPoseMeasurement* pose = cam::Measurement(frame_.result)) {
    m.valid = true;
    m.X_WO = pose->X_WO ? *pose->X_WO : frame_.X_WC * pose->X_CO;
    m.tag_ids = pose->tag_ids;
    m.reprojection_rms_px = pose->reprojection_rms_px;
    roi_.Remember(m.X_WO, subframe_X_WT_[mid]);
  } else {
    roi_.Remember(std::nullopt, subframe_X_WT_[mid]);
    const cam::Unavailable& u = std::get<cam::Unavailable>(frame_.result);
    m.reason = u.reason;
    m.detail = u.detail;
  }
  queue_.push_back(std::move(m));
  ++capture_index_;
  StartCapture();
}

std::optional<CameraMeasurement> CameraRig::TakeReleased(TimeUs t_us) {
  std::optional<CameraMeasurement> newest;
  while (!queue_.empty() && queue_.front().t_release_us <= t_us) {
    newest = std::move(queue_.front());
    queue_.pop_front();
  }
  return newest;
}

}  // namespace vfg::cosim
