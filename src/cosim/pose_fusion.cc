#include "cosim/pose_fusion.h"

#include <algorithm>

#include "camera/vision/multi_view_pose.h"

namespace vfg::cosim {

PoseFusion::PoseFusion(const std::vector<const CameraSetup*>& cameras,
                       const cam::VisionConfig& vision)
    : config_(vision.pose) {
  for (const CameraSetup* c : cameras) gates_.emplace_back(vision.pose, c->camera, c->tags);
}

CameraMeasurement PoseFusion::Fuse(const std::vector<std::optional<CameraMeasurement>>& released) {
  const bool corners = std::none_of(released.begin(), released.end(), [](const auto& m) {
    return m && m->valid && m->detections.empty();
  });
  return corners ? FuseCorners(released) : FusePoses(released);
}

namespace {

// The fused measurement's stamps: those of the newest capture released.
CameraMeasurement Stamped(const std::vector<std::optional<CameraMeasurement>>& released) {
  const CameraMeasurement* newest = nullptr;
  for (const std::optional<CameraMeasurement>& m : released)
    if (m && (!newest || m->t_capture_us > newest->t_capture_us)) newest = &*m;
  CameraMeasurement out;
  out.camera = newest->camera;
  out.frame = newest->frame;
  out.t_capture_us = newest->t_capture_us;
  out.t_release_us = newest->t_release_us;
  out.X_WC = newest->X_WC;
  out.contributions.resize(released.size());
  for (std::size_t i = 0; i < released.size(); ++i) {
    out.contributions[i].released = released[i].has_value();
    if (released[i] && !released[i]->valid) out.contributions[i].reason = released[i]->reason;
  }
  return out;
}

}  // namespace

CameraMeasurement PoseFusion::FuseCorners(
    const std::vector<std::optional<CameraMeasurement>>& released) {
  CameraMeasurement out = Stamped(released);
  std::vector<cam::PoseView> views;
  std::vector<std::size_t> owner;
  for (std::size_t i = 0; i < released.size(); ++i) {
    if (!released[i]) continue;
    const CameraMeasurement& m = *released[i];
    views.push_back(
        {m.X_WC, gates_[i].intrinsics(), gates_[i].GateTags(m.detections, m.t_capture_us)});
    owner.push_back(i);
  }
  const cam::MultiViewPose fused =
      cam::EstimateMultiView(config_, views, out.t_capture_us, &state_);
  for (std::size_t v = 0; v < views.size(); ++v) {
    CameraContribution& c = out.contributions[owner[v]];
    c.tag_ids = fused.views[v].tag_ids;
    c.reason = fused.views[v].reason;
  }
  if (const cam::ObjectPoseMeasurement* pose = cam::Measurement(fused.result)) {
    out.valid = true;
    out.X_WO = *pose->X_WO;
    out.tag_ids = pose->tag_ids;
    out.reprojection_rms_px = pose->reprojection_rms_px;
  } else {
    const cam::Unavailable& u = std::get<cam::Unavailable>(fused.result);
    out.reason = u.reason;
    out.detail = u.detail;
  }
  return out;
}

CameraMeasurement PoseFusion::FusePoses(
    const std::vector<std::optional<CameraMeasurement>>& released) const {
  CameraMeasurement out = Stamped(released);
  const CameraMeasurement* best = nullptr;
  std::size_t best_index = 0;
  for (std::size_t i = 0; i < released.size(); ++i) {
    const std::optional<CameraMeasurement>& m = released[i];
    if (m && m->valid && (!best || m->tag_ids.size() > best->tag_ids.size()))
      best = &*m, best_index = i;
  }
  out.valid = true;  // Fuse calls this only when a valid measurement is among them
  out.X_WO = best->X_WO;
  out.tag_ids = best->tag_ids;
  out.reprojection_rms_px = best->reprojection_rms_px;
  out.contributions[best_index].tag_ids = best->tag_ids;
  return out;
}

}  // namespace vfg::cosim
