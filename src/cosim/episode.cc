#include "cosim/episode.h"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <chrono>
#include <cmath>
#include <limits>

#include "control/grasp_controller.h"
#include "core/error.h"
#include "core/rotation.h"
#include "model/kinematics.h"
#include "sim/simulation.h"

namespace vfg::cosim {

const char* ToString(RunStatus s) {
  switch (s) {
    case RunStatus::kOk: return "ok";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kDropped: return "dropped";
    case RunStatus::kError: return "error";
  }
  return "?";
}

namespace {

constexpr double kMaxAllowedDr = 0.03;  // grasp_kept needs 0 < dr < 3 cm throughout
const double kNaN = std::numeric_limits<double>::quiet_NaN();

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
      eq.max_law_error = std::max(eq.max_law_error, std::abs(c.normal_force - eq.k_dr2_N.back()) /
                                                        c.normal_force);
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

}  // namespace

std::vector<std::string> Episode::TraceColumns() {
  std::vector<std::string> c = {"t", "x", "y", "z", "qw", "qx", "qy", "qz", "rx_x", "rx_y",
                                "rx_z", "position_error_m", "attitude_error_deg", "xc_x", "xc_y",
                                "xc_z"};
  for (int i = 1; i <= 3; ++i) c.push_back(fmt::format("dr_{}", i));
  for (int i = 1; i <= 3; ++i) c.push_back(fmt::format("fn_{}", i));
  for (int i = 1; i <= 3; ++i) c.push_back(fmt::format("ft_{}", i));
  for (const char* s : {"u_s_norm", "u_p_norm", "u_o_norm", "u_norm", "E_kinetic", "P_elastic",
                        "V_grasp", "V_position", "V_attitude", "E_total"})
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

EpisodeSummary Episode::Run(Trace* trace, const ProgressCallback& progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  sim::Simulation& sim = *sim_;
  const Scenario& sc = scenario_;
  sim::ObjectState object0;
  object0.X_WO.linear() = sc.initial.object_rotation;
  object0.X_WO.translation() = sc.initial.object_position;
  sim.Reset(sc.initial.q, Eigen::VectorXd::Zero(hand_.num_dofs()), object0);

  const control::GraspGains gains = sc.controller.Gains(hand_);
  model::KinematicsData kin(hand_);
  control::ControlTorques torques;
  control::ControlTarget target;
  target.goal_position = sc.controller.x_d;
  target.goal_attitude = sc.controller.R_d;

  const int steps_per_control =
      static_cast<int>(std::lround(1.0 / (sc.controller.rate_hz * sc.physics.dt_s)));
  const long long controls_per_trace =
      std::max(1LL, std::llround(sc.controller.rate_hz / sc.output.trace_rate_hz));
  const TimeUs t_end = SecondsToUs(sc.duration_s);
  const TimeUs loss_timeout = SecondsToUs(sc.termination.contact_loss_timeout_s);
  const std::size_t num_tips = hand_.fingertips.size();
  std::vector<TimeUs> lost_since(num_tips, -1);

  EpisodeSummary s;
  s.min_dr_m = std::numeric_limits<double>::infinity();
  s.max_dr_m = -std::numeric_limits<double>::infinity();
  double last_out_of_tolerance = 0.0;
  TimeUs last_logged_us = -1;
  auto last_progress = wall_start;

  const auto log_row = [&]() {
    const sim::ObjectState& o = sim.object();
    const Eigen::Quaterniond quat(o.X_WO.linear());
    const Eigen::Vector3d x = o.X_WO.translation();
    const EnergyTerms e = ComputeEnergy(hand_, object_, kin, sim, gains, target, torques.x_c);
    std::vector<double> row = {UsToSeconds(sim.time_us()), x.x(), x.y(), x.z(), quat.w(), quat.x(),
                               quat.y(), quat.z(), o.X_WO(0, 0), o.X_WO(1, 0), o.X_WO(2, 0),
                               (x - sc.controller.x_d).norm(),
                               Degrees(RotationDistance(o.X_WO.linear(), sc.controller.R_d)),
                               torques.x_c.x(), torques.x_c.y(), torques.x_c.z()};
    for (const auto& c : sim.contacts()) row.push_back(c.dr);
    for (const auto& c : sim.contacts()) row.push_back(c.normal_force);
    for (const auto& c : sim.contacts()) row.push_back(c.tangential_force_W.norm());
    for (double v : {torques.u_s.norm(), torques.u_p.norm(), torques.u_o.norm(), torques.u.norm(),
                     e.kinetic, e.elastic, e.grasp, e.position, e.attitude, e.total()})
      row.push_back(v);
    if (trace) trace->AddRow(row);
    last_logged_us = sim.time_us();
  };

  long long step = 0;
  while (true) {
    // Control update at the control rate (zero-order hold between updates).
    if (step % steps_per_control == 0) {
      model::ComputeKinematics(hand_, sim.q(), &kin);
      target.position = sim.object().X_WO.translation();
      target.attitude = sim.object().X_WO.linear();
      control::ComputeGraspTorques(gains, kin, sim.qd(), target, &torques);
      if (s.control_steps % controls_per_trace == 0) log_row();
      ++s.control_steps;
      if (!torques.u.allFinite()) {
        s.status = RunStatus::kDiverged;
        s.status_detail = "control torque is not finite";
        break;
      }
      sim.SetJointTorques(torques.u);
      // Convergence bookkeeping at the control rate.
      const double pe = (target.position - sc.controller.x_d).norm();
      const double ae = Degrees(RotationDistance(target.attitude, sc.controller.R_d));
      if (pe > sc.termination.position_tolerance_m || ae > sc.termination.attitude_tolerance_deg)
        last_out_of_tolerance = UsToSeconds(sim.time_us());
    }
    if (sim.time_us() >= t_end) break;

    sim.Step();
    ++step;

    // Health of the state and of each contact.
    const sim::ObjectState& o = sim.object();
    if (!o.X_WO.matrix().allFinite() || !sim.q().allFinite() || !sim.qd().allFinite()) {
      s.status = RunStatus::kDiverged;
      s.status_detail = fmt::format("state is not finite at t = {:.4f} s", UsToSeconds(sim.time_us()));
      break;
    }
    bool stop = false;
    for (std::size_t i = 0; i < num_tips && !stop; ++i) {
      const sim::ContactState& c = sim.contacts()[i];
      s.min_dr_m = std::min(s.min_dr_m, c.dr);
      s.max_dr_m = std::max(s.max_dr_m, c.dr);
      if (c.dr >= hand_.fingertips[i].radius) {
        s.status = RunStatus::kDiverged;
        s.status_detail = fmt::format("fingertip {} pressed through the object (dr = {:.4f} m >= r)",
                                      i + 1, c.dr);
        stop = true;
      } else if (!c.in_contact) {
        if (lost_since[i] < 0) lost_since[i] = sim.time_us();
        if (sim.time_us() - lost_since[i] > loss_timeout) {
          s.status = RunStatus::kDropped;
          s.status_detail = fmt::format(
              "fingertip {} out of contact for more than {} s (since t = {:.4f} s)", i + 1,
              sc.termination.contact_loss_timeout_s, UsToSeconds(lost_since[i]));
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

    if (progress && step % 4000 == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_progress > std::chrono::milliseconds(200)) {
        progress(UsToSeconds(sim.time_us()));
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
  s.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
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
  if (progress) progress(s.sim_time_s);
  return s;
}

}  // namespace vfg::cosim
