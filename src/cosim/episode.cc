#include "cosim/episode.h"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>

#include "control/switching_controller.h"
#include "core/error.h"
#include "core/rotation.h"
#include "cosim/camera_video.h"
#include "cosim/scene_builder.h"
#include "model/kinematics.h"
#include "sim/simulation.h"

namespace vfg::cosim {

const char* ToString(RunStatus s) {
  switch (s) {
    case RunStatus::kOk:
      return "ok";
    case RunStatus::kDiverged:
      return "diverged";
    case RunStatus::kDropped:
      return "dropped";
    case RunStatus::kError:
      return "error";
  }
  return "?";
}

std::map<int, std::string> ReasonCodeLegend() {
  std::map<int, std::string> legend = {{reason_code::kAvailable, "available"},
                                       {reason_code::kNoMeasurementYet, "no_measurement_yet"},
                                       {reason_code::kStale, "stale"},
                                       {reason_code::kRecovering, "recovering"}};
  for (int r = 0; r <= static_cast<int>(cam::UnavailableReason::kInconsistentJump); ++r)
    legend[reason_code::kVisionBase + r] = cam::ToString(static_cast<cam::UnavailableReason>(r));
  return legend;
}

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kMaxAllowedDr = 0.03;  // grasp_kept needs 0 < dr < 3 cm throughout
const double kNaN = std::numeric_limits<double>::quiet_NaN();

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

int VisionReasonCode(const std::string& name) {
  for (int r = 0; r <= static_cast<int>(cam::UnavailableReason::kInconsistentJump); ++r)
    if (name == cam::ToString(static_cast<cam::UnavailableReason>(r)))
      return reason_code::kVisionBase + r;
  return reason_code::kVisionBase;
}

// Why the state has blown up (speeds beyond the termination limits), or "" if it has not.
std::string BlownUp(const Termination& limits, const sim::ObjectState& o,
                    const Eigen::VectorXd& qd) {
  if (o.v_WO.norm() > limits.max_object_speed_m_s)
    return fmt::format("object speed {:.3g} m/s exceeds termination.max_object_speed_m_s = {:g}",
                       o.v_WO.norm(), limits.max_object_speed_m_s);
  const double joint = qd.cwiseAbs().maxCoeff();
  if (joint > limits.max_joint_speed_rad_s)
    return fmt::format("joint speed {:.3g} rad/s exceeds termination.max_joint_speed_rad_s = {:g}",
                       joint, limits.max_joint_speed_rad_s);
  return "";
}

// Potential and kinetic energy terms of the closed loop (shared model.md section 4.3).
struct EnergyTerms {
  double kinetic = 0, elastic = 0, grasp = 0, position = 0, attitude = 0;
  double total() const { return kinetic + elastic + grasp + position + attitude; }
};

EnergyTerms ComputeEnergy(const model::HandArmModel& hand, const model::RigidObjectModel& object,
                          const model::KinematicsData& kin, const sim::Simulation& sim,
                          const control::GraspGains& gains, const control::ControlTarget& target,
                          const Eigen::Vector3d& x_c) {
  EnergyTerms e;
  const sim::ObjectState& o = sim.object();
  const Eigen::Matrix3d& R = o.X_WO.linear();
  const Eigen::Vector3d w_O = R.transpose() * o.w_WO;
  e.kinetic = model::KineticEnergy(hand, kin, sim.qd()) + 0.5 * object.mass * o.v_WO.squaredNorm() +
              0.5 * w_O.dot(object.inertia_diag.cwiseProduct(w_O));
  const double n = static_cast<double>(kin.X_WT.size());
  double sum_r = 0;
  for (double r : gains.radii) sum_r += r;
  for (std::size_t i = 0; i < kin.X_WT.size(); ++i) {
    e.elastic += sim::ContactElasticEnergy(sim.config().contact, sim.contacts()[i].dr);
    e.grasp += 0.5 * gains.f_d / sum_r * (kin.X_WT[i].translation() - x_c).squaredNorm();
  }
  e.position = 0.5 * gains.K_p * n * (target.goal_position - target.position).squaredNorm();
  e.attitude = gains.K_o * n * (3.0 - (target.goal_attitude.transpose() * target.attitude).trace());
  return e;
}

EquilibriumCheck CheckEquilibrium(const sim::Simulation& sim) {
  EquilibriumCheck eq;
  const auto& contacts = sim.contacts();
  const double k = sim.config().contact.stiffness_k;
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  double total = 0;
  for (std::size_t i = 0; i < contacts.size() && i < 3; ++i) {
    const sim::ContactState& c = contacts[i];
    eq.normal_force_N.push_back(c.normal_force);
    eq.k_dr2_N.push_back(c.dr > 0 ? k * c.dr * c.dr : 0.0);
    eq.tangential_over_normal.push_back(
        c.normal_force > 0 ? c.tangential_force_W.norm() / c.normal_force : kNaN);
    N.col(static_cast<Eigen::Index>(i)) = c.normal_W;
    total += c.normal_force;
    if (c.normal_force > 0)
      eq.max_law_error =
          std::max(eq.max_law_error, std::abs(c.normal_force - eq.k_dr2_N.back()) / c.normal_force);
  }
  // Pure-normal balance: sum f_i n_i = 0 has the null vector of N = [n_1 n_2 n_3] as solution.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(N, Eigen::ComputeFullV);
  Eigen::Vector3d f = svd.matrixV().col(2);
  if (f.sum() < 0) f = -f;
  f *= total / f.sum();
  for (int i = 0; i < 3 && i < static_cast<int>(contacts.size()); ++i) {
    eq.balance_force_N.push_back(f[i]);
    eq.max_balance_error =
        std::max(eq.max_balance_error, std::abs(eq.normal_force_N[i] - f[i]) / std::abs(f[i]));
  }
  return eq;
}

// Where the controller's object pose comes from, and whether it counts as available.
class PoseSource {
 public:
  PoseSource(const Scenario& sc, CameraRig* rig) : sc_(sc), rig_(rig) {}

  // Pose for the control update at t, or nullopt when unavailable (`code` says why). `kin`
  // holds the hand's kinematics at t (for carrying a measurement to t along the fingertips).
  std::optional<control::PoseMeasurement> At(TimeUs t, const sim::ObjectState& truth,
                                             const model::KinematicsData& kin, int* code) {
    if (sc_.estimation.propagate_with_fingertips) Remember(t, kin);
    if (sc_.controller.switching.variant == control::ControllerVariant::kOracle) {
      *code = reason_code::kAvailable;
      return control::PoseMeasurement{truth.X_WO.translation(), truth.X_WO.linear()};
    }
    if (std::optional<CameraMeasurement> m = rig_->TakeReleased(t)) {
      consecutive_valid_ = m->valid ? consecutive_valid_ + 1 : 0;
      latest_ = std::move(m);
    }
    if (!latest_) {
      *code = reason_code::kNoMeasurementYet;
      available_ = false;
    } else if (!latest_->valid) {
      *code = VisionReasonCode(latest_->reason);
      available_ = false;
    } else if (UsToSeconds(t - latest_->t_capture_us) > sc_.estimation.max_measurement_age_s) {
      *code = reason_code::kStale;
      available_ = false;
    } else if (!available_ && consecutive_valid_ < sc_.estimation.recovery_frames) {
      *code = reason_code::kRecovering;
    } else {
      *code = reason_code::kAvailable;
      available_ = true;
    }
    if (!available_) return std::nullopt;
    control::PoseMeasurement m{latest_->X_WO.translation(), latest_->X_WO.linear()};
    if (sc_.estimation.propagate_with_fingertips) Propagate(latest_->t_capture_us, kin, &m);
    return m;
  }

  // The newest released measurement (valid or not), for logging.
  const std::optional<CameraMeasurement>& latest() const { return latest_; }

 private:
  // Fingertip frames at each control update, kept as long as a measurement may be used.
  void Remember(TimeUs t, const model::KinematicsData& kin) {
    history_.push_back({t, {kin.X_WT}});
    const TimeUs keep = SecondsToUs(sc_.estimation.max_measurement_age_s) + 100000;
    while (!history_.empty() && history_.front().first < t - keep) history_.pop_front();
  }
  // Carries a measurement from its capture time to now with the virtual frame's motion since.
  void Propagate(TimeUs t_capture, const model::KinematicsData& kin, control::PoseMeasurement* m) {
    const control::FingertipSnapshot* then = nullptr;
    for (const auto& [t, snapshot] : history_) {
      if (t > t_capture) break;
      then = &snapshot;
    }
    if (!then) return;
    Eigen::Vector3d d;
    Eigen::Matrix3d dR;
    control::VirtualFrameMotion(sc_.controller.switching.virtual_frame, *then, kin.X_WT, &d, &dR);
    m->x += d;
    m->R = dR * m->R;
  }

  const Scenario& sc_;
  CameraRig* rig_;
  std::optional<CameraMeasurement> latest_;
  std::deque<std::pair<TimeUs, control::FingertipSnapshot>> history_;
  int consecutive_valid_ = 0;
  bool available_ = false;
};

}  // namespace

std::vector<std::string> Episode::TraceColumns() {
  std::vector<std::string> c = {"t",
                                "x",
                                "y",
                                "z",
                                "qw",
                                "qx",
                                "qy",
                                "qz",
                                "rx_x",
                                "rx_y",
                                "rx_z",
                                "position_error_m",
                                "attitude_error_deg",
                                "xc_x",
                                "xc_y",
                                "xc_z"};
  for (int i = 1; i <= 3; ++i) c.push_back(fmt::format("dr_{}", i));
  for (int i = 1; i <= 3; ++i) c.push_back(fmt::format("fn_{}", i));
  for (int i = 1; i <= 3; ++i) c.push_back(fmt::format("ft_{}", i));
  for (const char* s :
       {"u_s_norm", "u_p_norm", "u_o_norm", "u_norm", "E_kinetic", "P_elastic", "V_grasp",
        "V_position", "V_attitude", "E_total",
        // The pose-availability side.
        "available", "mode", "unavailable_reason", "measurement_age_s", "est_x", "est_y", "est_z",
        "est_qw", "est_qx", "est_qy", "est_qz", "est_rx_x", "est_rx_y", "est_rx_z", "rvir_x_x",
        "rvir_x_y", "rvir_x_z", "xdvir_x", "xdvir_y", "xdvir_z", "rdvir_x_x", "rdvir_x_y",
        "rdvir_x_z", "target_x", "target_y", "target_z"})
    c.push_back(s);
  return c;
}

Episode::Episode(const Scenario& scenario)
    : scenario_(scenario),
      hand_(model::LoadHandArmUrdf(scenario.model.hand_arm_urdf, scenario.model.joint_order,
                                   scenario.model.fingertip_links)),
      object_(model::LoadObjectUrdf(scenario.model.object_urdf)),
      sim_(std::make_unique<sim::Simulation>(hand_, object_, scenario.physics)) {
  if (scenario.camera && !scenario.camera->camera.mount.link.empty()) {
    const std::string& link = scenario.camera->camera.mount.link;
    camera_mount_body_ = hand_.BodyIndex(link);
    if (camera_mount_body_ < 0)
      throw vfg::Error(fmt::format("{}: camera mount link '{}' is not a moving link of {}",
                                   scenario.camera->model_file.string(), link,
                                   scenario.model.hand_arm_urdf.string()));
  }
}

Episode::~Episode() = default;

EpisodeSummary Episode::Run(const EpisodeOutputs& outputs) {
  const auto wall_start = Clock::now();
  sim::Simulation& sim = *sim_;
  const Scenario& sc = scenario_;
  sim::ObjectState object0;
  object0.X_WO.linear() = sc.initial.object_rotation;
  object0.X_WO.translation() = sc.initial.object_position;
  sim.Reset(sc.initial.q, Eigen::VectorXd::Zero(hand_.num_dofs()), object0);

  // The controller and, with a camera, the camera rig and its video.
  const control::GraspGains gains = sc.controller.Gains(hand_);
  const control::SwitchingController controller(gains, sc.controller.switching, sc.controller.x_d,
                                                sc.controller.R_d);
  control::SwitchingState state;
  control::SwitchingOutput out;
  control::ControlTorques torques, alternative;
  std::unique_ptr<SceneBuilder> scenes;
  std::unique_ptr<CameraRig> rig;
  std::unique_ptr<CameraVideo> video;
  // The oracle needs no camera: it runs only if someone wants its frames.
  const bool oracle = sc.controller.switching.variant == control::ControllerVariant::kOracle;
  if (sc.camera && (!oracle || !outputs.video_file.empty() || outputs.on_frame)) {
    scenes = std::make_unique<SceneBuilder>(hand_, object_, sc.camera->tags, sc.look);
    rig = std::make_unique<CameraRig>(*sc.camera, sc.estimation.vision, *scenes, hand_,
                                      camera_mount_body_, outputs.depth_and_mask);
    if (!outputs.video_file.empty())
      video = std::make_unique<CameraVideo>(outputs.video_file, sc.camera->camera);
  }
  PoseSource poses(sc, rig.get());
  model::KinematicsData kin(hand_);

  const int steps_per_control =
      static_cast<int>(std::lround(1.0 / (sc.controller.rate_hz * sc.physics.dt_s)));
  const long long controls_per_trace =
      std::max(1LL, std::llround(sc.controller.rate_hz / sc.output.trace_rate_hz));
  const TimeUs t_end = SecondsToUs(sc.duration_s);
  const TimeUs loss_timeout = SecondsToUs(sc.termination.contact_loss_timeout_s);
  const std::size_t num_tips = hand_.fingertips.size();
  std::vector<TimeUs> lost_since(num_tips, -1);

  EpisodeSummary s;
  s.controller = control::ToString(sc.controller.switching.variant);
  s.min_dr_m = std::numeric_limits<double>::infinity();
  s.max_dr_m = -std::numeric_limits<double>::infinity();
  double last_out_of_tolerance = 0.0;
  TimeUs last_logged_us = -1;
  auto last_progress = wall_start;
  OutageTracker outages;
  int code = reason_code::kNoMeasurementYet;
  bool available = false;

  const auto log_row = [&]() {
    const sim::ObjectState& o = sim.object();
    const Eigen::Quaterniond quat(o.X_WO.linear());
    const Eigen::Vector3d x = o.X_WO.translation();
    const EnergyTerms e = ComputeEnergy(hand_, object_, kin, sim, gains, out.target, torques.x_c);
    std::vector<double> row = {UsToSeconds(sim.time_us()),
                               x.x(),
                               x.y(),
                               x.z(),
                               quat.w(),
                               quat.x(),
                               quat.y(),
                               quat.z(),
                               o.X_WO(0, 0),
                               o.X_WO(1, 0),
                               o.X_WO(2, 0),
                               (x - sc.controller.x_d).norm(),
                               Degrees(RotationDistance(o.X_WO.linear(), sc.controller.R_d)),
                               torques.x_c.x(),
                               torques.x_c.y(),
                               torques.x_c.z()};
    for (const auto& c : sim.contacts()) row.push_back(c.dr);
    for (const auto& c : sim.contacts()) row.push_back(c.normal_force);
    for (const auto& c : sim.contacts()) row.push_back(c.tangential_force_W.norm());
    for (double v : {torques.u_s.norm(), torques.u_p.norm(), torques.u_o.norm(), torques.u.norm(),
                     e.kinetic, e.elastic, e.grasp, e.position, e.attitude, e.total()})
      row.push_back(v);
    row.push_back(available ? 1.0 : 0.0);
    row.push_back(static_cast<double>(out.mode));
    row.push_back(code);
    const auto& latest = poses.latest();
    if (latest && latest->valid) {
      const Eigen::Quaterniond qe(latest->X_WO.linear());
      const Eigen::Vector3d xe = latest->X_WO.translation();
      const Eigen::Matrix3d Re = latest->X_WO.linear();
      for (double v : {UsToSeconds(sim.time_us() - latest->t_capture_us), xe.x(), xe.y(), xe.z(),
                       qe.w(), qe.x(), qe.y(), qe.z(), Re(0, 0), Re(1, 0), Re(2, 0)})
        row.push_back(v);
    } else {
      row.push_back(latest ? UsToSeconds(sim.time_us() - latest->t_capture_us) : kNaN);
      for (int i = 0; i < 10; ++i) row.push_back(kNaN);
    }
    for (int i = 0; i < 3; ++i) row.push_back(out.R_vir(i, 0));
    const bool latched = state.switches > 0 || out.mode == control::ControlMode::kVirtualFrame;
    for (int i = 0; i < 3; ++i) row.push_back(latched ? state.x_d_vir[i] : kNaN);
    for (int i = 0; i < 3; ++i) row.push_back(latched ? state.R_d_vir(i, 0) : kNaN);
    for (int i = 0; i < 3; ++i) row.push_back(out.target.position[i]);
    if (outputs.trace) outputs.trace->AddRow(row);
    last_logged_us = sim.time_us();
  };

  long long step = 0;
  while (true) {
    const TimeUs t = sim.time_us();
    // The camera sees the state at t (renders when an exposure completes).
    if (rig) {
      const auto t0 = Clock::now();
      const bool completed = rig->Observe(t, sim.q(), sim.object().X_WO, sc.occluders);
      if (completed) {
        const CapturedFrame& f = rig->last_frame();
        ++s.camera_frames;
        if (cam::Measurement(f.result))
          ++s.valid_frames;
        else
          ++s.unavailable_reasons[cam::ToString(std::get<cam::Unavailable>(f.result).reason)];
        const auto tv = Clock::now();
        if (video) video->Add(f, control::ToString(state.mode));
        if (outputs.on_frame) outputs.on_frame(f, control::ToString(state.mode));
        s.stage_times.video += Since(tv);
      }
      s.stage_times.scene += Since(t0);  // minus render and vision below
    }
    // Control update at the control rate (zero-order hold between updates).
    if (step % steps_per_control == 0) {
      const auto t0 = Clock::now();
      model::ComputeKinematics(hand_, sim.q(), &kin);
      const std::optional<control::PoseMeasurement> pose = poses.At(t, sim.object(), kin, &code);
      available = pose.has_value();
      const control::SwitchingState before = state;
      controller.Update(kin, sim.qd(), pose, &state, &torques, &out);
      // Torque jump at an object <-> virtual-frame switch: the other mode's torque, same state.
      const bool loss = before.mode == control::ControlMode::kObject &&
                        state.mode == control::ControlMode::kVirtualFrame;
      const bool recovery = before.mode == control::ControlMode::kVirtualFrame &&
                            state.mode == control::ControlMode::kObject;
      if (loss || recovery) {
        control::SwitchingState alt_state = before;
        control::SwitchingOutput alt_out;
        const std::optional<control::PoseMeasurement> old_input =
            loss ? before.last : std::optional<control::PoseMeasurement>();
        controller.Update(kin, sim.qd(), old_input, &alt_state, &alternative, &alt_out);
        outages.RecordSwitch(loss, (torques.u - alternative.u).norm() / alternative.u.norm());
      }
      s.stage_times.control += Since(t0);
      const double pe = (sim.object().X_WO.translation() - sc.controller.x_d).norm();
      const double ae = Degrees(RotationDistance(sim.object().X_WO.linear(), sc.controller.R_d));
      outages.Update(UsToSeconds(t), available, pe);
      if (s.control_steps % controls_per_trace == 0) log_row();
      ++s.control_steps;
      if (!torques.u.allFinite()) {
        s.status = RunStatus::kDiverged;
        s.status_detail = "control torque is not finite";
        break;
      }
      sim.SetJointTorques(torques.u);
      if (pe > sc.termination.position_tolerance_m || ae > sc.termination.attitude_tolerance_deg)
        last_out_of_tolerance = UsToSeconds(t);
    }
    if (t >= t_end) break;

    const auto tp = Clock::now();
    sim.Step();
    s.stage_times.physics += Since(tp);
    ++step;

    // Health of the state and of each contact.
    const sim::ObjectState& o = sim.object();
    if (!o.X_WO.matrix().allFinite() || !sim.q().allFinite() || !sim.qd().allFinite()) {
      s.status = RunStatus::kDiverged;
      s.status_detail =
          fmt::format("state is not finite at t = {:.4f} s", UsToSeconds(sim.time_us()));
      break;
    }
    if (const std::string blown = BlownUp(sc.termination, o, sim.qd()); !blown.empty()) {
      s.status = RunStatus::kDiverged;
      s.status_detail = fmt::format("{} at t = {:.4f} s", blown, UsToSeconds(sim.time_us()));
      break;
    }
    bool stop = false;
    for (std::size_t i = 0; i < num_tips && !stop; ++i) {
      const sim::ContactState& c = sim.contacts()[i];
      s.min_dr_m = std::min(s.min_dr_m, c.dr);
      s.max_dr_m = std::max(s.max_dr_m, c.dr);
      if (c.dr >= hand_.fingertips[i].radius) {
        s.status = RunStatus::kDiverged;
        s.status_detail = fmt::format(
            "fingertip {} pressed through the object (dr = {:.4f} m >= r)", i + 1, c.dr);
        stop = true;
      } else if (!c.in_contact) {
        if (lost_since[i] < 0) lost_since[i] = sim.time_us();
        if (sim.time_us() - lost_since[i] > loss_timeout) {
          s.status = RunStatus::kDropped;
          s.status_detail =
              fmt::format("fingertip {} out of contact for more than {} s (since t = {:.4f} s)",
                          i + 1, sc.termination.contact_loss_timeout_s, UsToSeconds(lost_since[i]));
          stop = true;
        }
      } else {
        lost_since[i] = -1;
        if (c.normal_force > 0)
          s.max_tangential_over_normal =
              std::max(s.max_tangential_over_normal, c.tangential_force_W.norm() / c.normal_force);
      }
    }
    if (stop) break;

    if (outputs.progress && step % 2000 == 0) {
      const auto now = Clock::now();
      if (now - last_progress > std::chrono::milliseconds(200)) {
        outputs.progress(UsToSeconds(sim.time_us()));
        last_progress = now;
      }
    }
  }
  // Final row at the time the run ended.
  if (last_logged_us != sim.time_us()) {
    model::ComputeKinematics(hand_, sim.q(), &kin);
    log_row();
  }

  s.physics_steps = step;
  s.slip_steps = sim.slip_steps();
  s.sim_time_s = UsToSeconds(sim.time_us());
  s.wall_time_s = Since(wall_start);
  s.real_time_factor = s.wall_time_s > 0 ? s.sim_time_s / s.wall_time_s : 0.0;
  const sim::ObjectState& o = sim.object();
  s.final_position_error_m = (o.X_WO.translation() - sc.controller.x_d).norm();
  s.final_attitude_error_deg = Degrees(RotationDistance(o.X_WO.linear(), sc.controller.R_d));
  const bool converged = s.status == RunStatus::kOk &&
                         s.final_position_error_m <= sc.termination.position_tolerance_m &&
                         s.final_attitude_error_deg <= sc.termination.attitude_tolerance_deg;
  s.time_to_converge_s = converged ? last_out_of_tolerance : kNaN;
  s.grasp_kept = s.status == RunStatus::kOk && s.min_dr_m > 0.0 && s.max_dr_m < kMaxAllowedDr;
  s.equilibrium = CheckEquilibrium(sim);
  s.outage = outages.Finish(s.sim_time_s);
  s.switch_count = state.switches;
  if (rig) {
    const CameraTimings& ct = rig->timings();
    s.stage_times.render = ct.render;
    s.stage_times.detect = ct.detect;
    s.stage_times.pose = ct.pose;
    s.stage_times.scene -= ct.render + ct.detect + ct.pose + s.stage_times.video;
  }
  if (outputs.progress) outputs.progress(s.sim_time_s);
  return s;
}

}  // namespace vfg::cosim
