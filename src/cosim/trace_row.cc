#include "cosim/trace_row.h"

#include <fmt/format.h>

#include <initializer_list>
#include <limits>
#include <utility>

#include "core/rotation.h"
#include "cosim/measurement_gate.h"

namespace vfg::cosim {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Columns prefix + x, y, z (NaN unless `known`).
void PutVector(const char* prefix, const Eigen::Vector3d& v, bool known, TraceRowSink* sink) {
  const char* axes[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) sink->Put(prefix, axes[i], known ? v[i] : kNaN);
}

void PutAll(std::initializer_list<std::pair<const char*, double>> columns, TraceRowSink* sink) {
  for (const auto& [name, v] : columns) sink->Put(name, v);
}

// The true pose, its errors, x_c, and per-contact dr, f_n, |f_t|.
void WriteTruth(const TraceSample& s, TraceRowSink* sink) {
  const Eigen::Vector3d x = s.X_WO.translation();
  const Eigen::Quaterniond q(s.X_WO.linear());
  sink->Put("t", UsToSeconds(s.t_us));
  PutVector("", x, true, sink);
  PutAll({{"qw", q.w()}, {"qx", q.x()}, {"qy", q.y()}, {"qz", q.z()}}, sink);
  PutVector("rx_", s.X_WO.linear().col(0), true, sink);
  sink->Put("position_error_m", (x - s.x_d).norm());
  sink->Put("attitude_error_deg", Degrees(RotationDistance(s.X_WO.linear(), s.R_d)));
  PutVector("xc_", s.torques.x_c, true, sink);
  for (int i = 0; i < 3; ++i) sink->Put("dr_", i + 1, s.contacts[i].dr);
  for (int i = 0; i < 3; ++i) sink->Put("fn_", i + 1, s.contacts[i].normal_force);
  for (int i = 0; i < 3; ++i) sink->Put("ft_", i + 1, s.contacts[i].tangential_force_W.norm());
}

// Torque norms and the energy terms.
void WriteEffort(const TraceSample& s, TraceRowSink* sink) {
  const control::ControlTorques& u = s.torques;
  const EnergyTerms& e = s.energy;
  PutAll({{"u_s_norm", u.u_s.norm()},
          {"u_p_norm", u.u_p.norm()},
          {"u_o_norm", u.u_o.norm()},
          {"u_norm", u.u.norm()},
          {"E_kinetic", e.kinetic},
          {"P_elastic", e.elastic},
          {"V_grasp", e.grasp},
          {"V_position", e.position},
          {"V_attitude", e.attitude},
          {"E_total", e.total()}},
         sink);
}

// Availability, mode, the newest measurement (NaN unless valid) and the virtual frame.
void WriteAvailability(const TraceSample& s, TraceRowSink* sink) {
  sink->Put("available", s.available ? 1.0 : 0.0);
  sink->Put("mode", EnumCode(s.mode));
  sink->Put("unavailable_reason", s.availability_code);
  const CameraMeasurement* m = s.latest;
  const bool valid = m && m->valid;
  sink->Put("measurement_age_s", m ? UsToSeconds(s.t_us - m->t_capture_us) : kNaN);
  const Eigen::Isometry3d X = valid ? m->X_WO : Eigen::Isometry3d::Identity();
  const Eigen::Quaterniond q(X.linear());
  PutVector("est_", X.translation(), valid, sink);
  PutAll({{"est_qw", valid ? q.w() : kNaN},
          {"est_qx", valid ? q.x() : kNaN},
          {"est_qy", valid ? q.y() : kNaN},
          {"est_qz", valid ? q.z() : kNaN}},
         sink);
  PutVector("est_rx_", X.linear().col(0), valid, sink);
  PutVector("rvir_x_", s.R_vir.col(0), true, sink);
  PutVector("xdvir_", s.x_d_vir, s.latched, sink);
  PutVector("rdvir_x_", s.R_d_vir.col(0), s.latched, sink);
  PutVector("target_", s.target_position, true, sink);
}

// Per camera of a rig: its own newest measurement in the codes of `unavailable_reason`
// (available, no measurement yet, or its vision reason) and the tags it gave the fused pose.
void WriteCameras(const TraceSample& s, TraceRowSink* sink) {
  for (const CameraTraceSample& c : s.cameras) {
    const std::string prefix = "cam_" + c.name;
    PoseAvailability a;
    a.state = !c.latest         ? Availability::kNoMeasurementYet
              : c.latest->valid ? Availability::kAvailable
                                : Availability::kVisionUnavailable;
    if (c.latest) a.vision_reason = c.latest->reason;
    sink->Put(prefix, "_unavailable_reason", a.TraceCode());
    sink->Put(prefix, "_tags_used", c.tags_used);
  }
}

}  // namespace

void TraceRowSink::Put(std::string_view name, double v) {
  if (names) names->emplace_back(name);
  if (values) values->push_back(v);
}

void TraceRowSink::Put(std::string_view prefix, std::string_view suffix, double v) {
  if (names) names->push_back(fmt::format("{}{}", prefix, suffix));
  if (values) values->push_back(v);
}

void TraceRowSink::Put(std::string_view prefix, int index, double v) {
  if (names) names->push_back(fmt::format("{}{}", prefix, index));
  if (values) values->push_back(v);
}

void WriteTraceRow(const TraceSample& s, TraceRowSink* sink) {
  WriteTruth(s, sink);
  WriteEffort(s, sink);
  WriteAvailability(s, sink);
  WriteCameras(s, sink);
}

std::vector<std::string> TraceColumnNames(const std::vector<std::string>& cameras) {
  std::vector<std::string> names;
  TraceRowSink sink{&names, nullptr};
  TraceSample sample;
  for (const std::string& name : cameras) sample.cameras.push_back({name, nullptr, 0});
  WriteTraceRow(sample, &sink);
  return names;
}

}  // namespace vfg::cosim
