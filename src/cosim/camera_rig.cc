#include "cosim/camera_rig.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>

#include "camera/auto_exposure.h"
#include "camera/image_noise.h"
#include "core/error.h"

namespace vfg::cosim {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Auto-exposure metering: the mean grey of the tags the pose used, or without a pose of every
// detected tag of the layout (rejected by a gate: too dark to decode firmly, say); detections
// are in the whole image's coordinates, the image may be a region.
std::optional<double> MeterTags(const CapturedFrame& frame, const cam::TagLayout& layout) {
  const cam::ObjectPoseMeasurement* pose = cam::Measurement(frame.result);
  std::vector<std::array<cv::Point2d, 4>> quads;
  for (const cam::TagDetection& d : frame.detections)
    if (pose ? std::find(pose->tag_ids.begin(), pose->tag_ids.end(), d.id) != pose->tag_ids.end()
             : layout.FindTag(d.id) != nullptr)
      quads.push_back(d.corners);
  return cam::MeanGreyInside(frame.image.rgb, frame.image.region.tl(), quads);
}

}  // namespace

CameraRig::CameraRig(const CameraViewpoint& viewpoint, std::unique_ptr<Estimator> estimator,
                     const CameraRigOptions& options)
    : viewpoint_(viewpoint),
      camera_(options.camera),
      keep_depth_mask_(options.keep_depth_mask),
      renderer_(viewpoint.setup.camera),
      estimator_(std::move(estimator)),
      kin_(viewpoint.scenes.hand()),
      roi_(options.roi, viewpoint.setup.camera, viewpoint.setup.tags,
           estimator_ && !options.keep_depth_mask && !options.whole_images &&
               estimator_->RegionGridPx().has_value(),
           estimator_ ? estimator_->RegionGridPx().value_or(1) : 1),
      overlap_(options.overlap && estimator_ && viewpoint.setup.camera.timing.latency_us > 0) {
  StartCapture();
}

CameraRig::~CameraRig() {
  // A capture still developing uses the renderer and the estimator: let it finish first.
  if (pending_.valid()) pending_.wait();
}

void CameraRig::StartCapture() {
  const cam::CameraTiming& timing = setup().camera.timing;
  capture_.index = capture_index_;
  capture_.t_capture_us = timing.CaptureTime(capture_index_);
  capture_.times = cam::ExposureSubframeTimes(capture_.t_capture_us, timing.exposure_us,
                                              setup().camera.realism.blur_subframes);
  const std::size_t n = capture_.times.size();
  capture_.scenes.resize(n);
  capture_.X_WC.resize(n);
  capture_.X_WO.resize(n);
  capture_.X_WT.resize(n);
  capture_.taken = 0;
}

bool CameraRig::Observe(TimeUs t_us, const Eigen::VectorXd& q, const Eigen::Isometry3d& X_WO,
                        const std::vector<OccluderSpec>& occluders) {
  bool completed = false;
  // Several sub-frames (or even captures) may fall inside one physics step: take each at the
  // first physics time at or after it.
  while (capture_.taken < capture_.times.size() && t_us >= capture_.times[capture_.taken]) {
    // A capture still developing is collected before the next begins: the next one's region of
    // interest is planned from its result.
    if (capture_.taken == 0 && pending_.valid()) {
      Collect();
      completed = true;
    }
    TakeSubframe(t_us, q, X_WO, occluders);
    if (capture_.taken < capture_.times.size()) continue;
    capture_.plan = roi_.Plan();
    capture_.gain = gain_;
    if (overlap_) {
      std::swap(capture_, developing_);
      pending_ = std::async(std::launch::async,
                            [this] { return Develop(developing_, &developing_frame_); });
    } else {
      Complete(Develop(capture_, &frame_), capture_);
      completed = true;
    }
    ++capture_index_;
    StartCapture();
  }
  // And when its measurement is due.
  if (pending_.valid() && t_us >= ReleaseTime(developing_)) {
    Collect();
    completed = true;
  }
  return completed;
}

TimeUs CameraRig::ReleaseTime(const Capture& c) const {
  return c.t_capture_us + setup().camera.timing.exposure_us + setup().camera.timing.latency_us;
}

void CameraRig::TakeSubframe(TimeUs t_us, const Eigen::VectorXd& q, const Eigen::Isometry3d& X_WO,
                             const std::vector<OccluderSpec>& occluders) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t k = capture_.taken;
  if (k == 0) roi_.BeginCapture(capture_.index);
  capture_.X_WC[k] = BuildCameraView(viewpoint_, {q, X_WO, occluders, UsToSeconds(t_us)}, &kin_,
                                     &capture_.scenes[k]);
  capture_.X_WO[k] = X_WO;
  capture_.X_WT[k] = kin_.X_WT;
  roi_.AddSubframe(capture_.X_WC[k], kin_.X_WT);
  ++capture_.taken;
  timings_.scene += SecondsSince(t0);
}

bool CameraRig::Drain() {
  if (!pending_.valid()) return false;
  Collect();
  return true;
}

void CameraRig::Collect() {
  const auto t0 = std::chrono::steady_clock::now();
  const Developed d = pending_.get();  // rethrows what developing threw
  timings_.wait += SecondsSince(t0);
  ++timings_.overlapped_frames;
  std::swap(frame_, developing_frame_);
  Complete(d, developing_);
}

CameraRig::Developed CameraRig::Develop(const Capture& c, CapturedFrame* frame) {
  const cam::RenderOutputs outputs =
      keep_depth_mask_ ? cam::RenderOutputs::kRgbDepthMask : cam::RenderOutputs::kRgb;
  Developed d;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    renderer_.RenderExposure(c.scenes, c.X_WC, outputs, &frame->image, c.plan.region);
  } catch (const vfg::Error& e) {
    throw vfg::Error(fmt::format("camera '{}': frame {} (t = {} s) cannot be drawn: {}",
                                 setup().name, c.index, UsToSeconds(c.t_capture_us), e.what()));
  }
  if (c.gain != 1.0) cam::ApplyGain(c.gain, &frame->image.rgb);
  frame->gain = c.gain;
  cam::AddCameraNoise(setup().camera.realism, c.index, frame->image.region,
                      setup().camera.intrinsics.width, &frame->image.rgb);
  d.render_s = SecondsSince(t0);

  const std::size_t mid = c.scenes.size() / 2;
  frame->camera = camera_;
  frame->index = c.index;
  frame->extent = c.plan.extent;
  frame->t_capture_us = c.t_capture_us;
  frame->X_WC = c.X_WC[mid];
  frame->X_WO_true = c.X_WO[mid];
  if (!estimator_) {
    frame->result = cam::Unavailable{c.t_capture_us,
                                     cam::UnavailableReason::kNoTag,
                                     "a record-only camera does not estimate",
                                     {}};
    frame->detections.clear();
    return d;
  }
  Estimate estimate = estimator_->Process(*frame);
  frame->result = std::move(estimate.result);
  frame->detections = std::move(estimate.detections);
  d.detect_s = estimate.detect_s;
  d.pose_s = estimate.pose_s;

  if (setup().camera.realism.auto_exposure.enabled)
    d.metered_grey = MeterTags(*frame, setup().tags);
  CameraMeasurement& m = d.measurement;
  m.camera = camera_;
  m.X_WC = frame->X_WC;
  m.detections = frame->detections;
  m.frame = c.index;
  m.t_capture_us = c.t_capture_us;
  m.t_release_us = ReleaseTime(c);
  if (const cam::ObjectPoseMeasurement* pose = cam::Measurement(frame->result)) {
    m.valid = true;
    m.X_WO = pose->X_WO ? *pose->X_WO : frame->X_WC * pose->X_CO;
    m.tag_ids = pose->tag_ids;
    m.reprojection_rms_px = pose->reprojection_rms_px;
  } else {
    const cam::Unavailable& u = std::get<cam::Unavailable>(frame->result);
    m.reason = u.reason;
    m.detail = u.detail;
  }
  return d;
}

void CameraRig::Complete(const Developed& d, const Capture& c) {
  timings_.render += d.render_s;
  timings_.detect += d.detect_s;
  timings_.pose += d.pose_s;
  ++timings_.frames;
  if (!estimator_) return;  // record-only: no measurement, no region to plan
  if (d.metered_grey)
    gain_ = cam::NextGain(setup().camera.realism.auto_exposure, c.gain, *d.metered_grey);
  const std::size_t mid = c.scenes.size() / 2;
  roi_.Remember(d.measurement.valid ? std::optional(d.measurement.X_WO) : std::nullopt,
                c.X_WT[mid]);
  queue_.push_back(d.measurement);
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
