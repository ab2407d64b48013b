#include "dataset/extra_labels.h"

#include "dataset/bop_format.h"

namespace vfg::dataset {
namespace {

nlohmann::json Point(double x, double y) { return {x, y}; }

// `value`, or null when `present` is false.
template <typename T>
nlohmann::json OrNull(bool present, const T& value) {
  return present ? nlohmann::json(value) : nlohmann::json();
}

const char* ResolutionName(cam::AmbiguityResolution r) {
  switch (r) {
    case cam::AmbiguityResolution::kNone:
      return "none";
    case cam::AmbiguityResolution::kPreviousEstimate:
      return "previous_estimate";
    case cam::AmbiguityResolution::kUnresolved:
      return "unresolved";
  }
  return "?";
}

}  // namespace

nlohmann::json TagsJson(const FrameLabels& labels) {
  nlohmann::json tags = nlohmann::json::array();
  for (const TagLabel& t : labels.tags) {
    const cam::TagVisibility& v = t.truth;
    nlohmann::json corners = nlohmann::json::array();
    for (const Eigen::Vector2d& c : v.corners_px) corners.push_back(Point(c.x(), c.y()));
    tags.push_back({{"tag_id", v.id},
                    {"faces_camera", v.faces_camera},
                    {"area_px", v.area_px},
                    {"in_frame_fraction", v.in_frame_fraction},
                    {"visible_fraction", v.visible_fraction},
                    {"visible_fraction_with_quiet_zone", v.visible_fraction_with_quiet_zone},
                    {"corners_px", v.faces_camera ? corners : nlohmann::json()},
                    {"outcome", t.outcome},
                    {"detection", t.detection}});
  }
  nlohmann::json detections = nlohmann::json::array();
  for (const DetectionLabel& d : labels.detections) {
    const cam::TagDetection& det = d.detection;
    nlohmann::json corners = nlohmann::json::array();
    for (const cv::Point2d& c : det.corners) corners.push_back(Point(c.x, c.y));
    const cam::EdgeCheck& e = det.edge;
    detections.push_back(
        {{"tag_id", det.id},
         {"outcome", d.outcome},
         {"on_tag", d.on_tag},
         {"hamming", det.hamming},
         {"decision_margin", det.decision_margin},
         {"corners_px", corners},
         {"centre_px", Point(det.centre.x, det.centre.y)},
         {"corner_rms_error_px", d.corner_rms_error_px},
         {"translation_error_mm", d.translation_error_mm},
         {"rotation_error_deg", d.rotation_error_deg},
         {"used_in_pose", d.used_in_pose},
         {"rejected_reason", OrNull(!d.rejected_reason.empty(), d.rejected_reason)},
         {"rejected_value", OrNull(!d.rejected_reason.empty(), d.rejected_value)},
         {"rejected_measure", OrNull(!d.rejected_reason.empty(), d.rejected_measure)},
         {"edge_check",
          {{"verified", e.verified},
           {"support", e.support},
           {"max_offset_px", e.max_offset_px},
           {"max_residual_px", e.max_residual_px},
           {"residual_sigma_px", e.residual_sigma_px},
           {"contrast", e.contrast},
           {"cell_mismatches", e.cell_mismatches}}}});
  }
  return {{"tags", tags}, {"detections", detections}};
}

nlohmann::json PoseJson(const FrameLabels& labels) {
  const PoseLabel& p = labels.pose;
  nlohmann::json j = {{"outcome", p.outcome},
                      {"available", p.available},
                      {"reason", OrNull(!p.available, p.reason)},
                      {"detail", OrNull(!p.available, p.detail)},
                      {"translation_error_mm", p.translation_error_mm},
                      {"rotation_error_deg", p.rotation_error_deg}};
  if (p.measurement) {
    const cam::ObjectPoseMeasurement& m = *p.measurement;
    nlohmann::json rejected = nlohmann::json::array();
    for (const cam::TagRejection& r : m.rejected)
      rejected.push_back({{"tag_id", r.id},
                          {"reason", EnumName(r.reason)},
                          {"value", r.value},
                          {"measure", r.measure}});
    j["tag_ids"] = m.tag_ids;
    j["decision_margins"] = m.decision_margins;
    j["reprojection_rms_px"] = m.reprojection_rms_px;
    j["translation_sigma_mm"] = 1e3 * m.translation_sigma_m;
    j["rotation_sigma_deg"] = m.rotation_sigma_deg;
    j["ambiguous"] = m.ambiguous;
    j["ambiguity_resolution"] = ResolutionName(m.resolution);
    j["rejected"] = rejected;
    j["est_cam_R_m2c"] = RowMajor(p.X_CM_estimated.linear());
    j["est_cam_t_m2c"] = Vector(1e3 * p.X_CM_estimated.translation());
  }
  return j;
}

nlohmann::json RobotJson(const FrameLabels& labels,
                         const std::vector<std::string>& fingertip_names) {
  nlohmann::json tips = nlohmann::json::array();
  for (std::size_t i = 0; i < labels.contacts.size(); ++i) {
    const sim::ContactState& c = labels.contacts[i];
    tips.push_back({{"name", i < fingertip_names.size() ? fingertip_names[i] : ""},
                    {"in_contact", c.in_contact},
                    {"dr_m", c.dr},
                    {"dr_dot_m_s", c.dr_dot},
                    {"normal_force_N", c.normal_force},
                    {"tangential_force_N", c.tangential_force_W.norm()},
                    {"friction_bound_reached", c.tangential_saturated}});
  }
  return {{"camera", labels.camera},
          {"camera_frame", labels.camera_frame},
          {"t_capture_s", labels.t_capture_s},
          {"mode", EnumName(labels.mode)},
          {"fingertips", tips}};
}

}  // namespace vfg::dataset
