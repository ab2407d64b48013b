#include "cosim/scenario.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>

#include "control/controller_registry.h"
#include "core/time.h"
#include "cosim/estimator.h"

namespace vfg::cosim {

const std::vector<std::string>& PaperJointOrder() {
  static const std::vector<std::string> order = {"a1",  "a2",  "a3",  "a4",  "a5",  "j11",
                                                 "j12", "j13", "j14", "j15", "j21", "j22",
                                                 "j23", "j24", "j31", "j32", "j33", "j34"};
  return order;
}

namespace {

// Farthest an initial object position may be from the hand-arm's base [m] (its reach is ~2 m).
constexpr double kMaxWorkspaceRadiusM = 100.0;

ModelFiles ParseModel(const vfg::ConfigNode& m) {
  ModelFiles f;
  f.hand_arm_urdf = m.GetExistingFile("hand_arm");
  f.object_urdf = m.GetExistingFile("object");
  f.joint_order = m.Get<std::vector<std::string>>("joint_order", PaperJointOrder());
  f.fingertip_links =
      m.Get<std::vector<std::string>>("fingertips", {"thumb_tip", "finger2_tip", "finger3_tip"});
  m.Require(f.fingertip_links.size() == 3, "fingertips",
            "the paper's controller needs exactly three fingertips");
  m.Finish();
  return f;
}

InitialState ParseInitial(const vfg::ConfigNode& s, int num_dofs) {
  InitialState init;
  init.q = Eigen::VectorXd::Zero(num_dofs);
  const struct {
    const char* key;
    int offset, size;
  } groups[] = {{"q_arm", 0, 5}, {"q_thumb", 5, 5}, {"q_finger2", 10, 4}, {"q_finger3", 14, 4}};
  for (const auto& g : groups) {
    const std::vector<double> v = s.Get<std::vector<double>>(g.key);
    s.Require(static_cast<int>(v.size()) == g.size, g.key,
              fmt::format("needs {} joint angles, got {}", g.size, v.size()));
    for (int i = 0; i < g.size; ++i) init.q[g.offset + i] = v[i];
  }
  init.object_position = s.Get<Eigen::Vector3d>("object_position");
  s.Require(init.object_position.norm() <= kMaxWorkspaceRadiusM, "object_position",
            fmt::format("must be within {} m of the world origin (the hand-arm's base)",
                        kMaxWorkspaceRadiusM));
  init.object_rotation = s.Get<Eigen::Matrix3d>("object_rotation", init.object_rotation);
  const Eigen::Matrix3d& R = init.object_rotation;
  s.Require(
      (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-9 && R.determinant() > 0.0,
      "object_rotation", "must be a rotation matrix");
  s.Finish();
  return init;
}

}  // namespace

bool ControllerReadsTruth(const Scenario& sc) {
  const control::ControllerEntry* entry = control::FindController(sc.controller.variant);
  return entry && entry->pose_source == control::PoseSource::kTruth;
}

Scenario ParseScenario(const vfg::ConfigNode& root) {
  Scenario sc;
  sc.file = root.file();
  sc.name = root.Get<std::string>("name");
  root.Require(!sc.name.empty() && sc.name.find('/') == std::string::npos, "name",
               "must be a non-empty name without '/' (it names the output folder)");
  sc.description = root.Get<std::string>("description", "");
  sc.duration_s = root.GetSeconds("duration_s");
  root.Require(sc.duration_s > 0.0 && sc.duration_s <= 1e5, "duration_s", "must be in (0, 1e5] s");
  sc.seed = static_cast<std::uint64_t>(root.Get<std::int64_t>("seed", 1));

  sc.model = ParseModel(root.Child("model"));
  const int num_dofs = static_cast<int>(sc.model.joint_order.size());
  root.Require(num_dofs == 18, "model",
               fmt::format("joint_order must list the paper's 18 joints, got {}", num_dofs));
  sc.initial = ParseInitial(root.Child("initial_state"), num_dofs);

  const auto physics = root.MaybeChild("physics");
  const auto contact = root.MaybeChild("contact");
  sc.physics =
      sim::ParsePhysicsConfig(physics ? &*physics : nullptr, contact ? &*contact : nullptr);

  if (auto c = root.MaybeChild("controller")) {
    sc.controller = control::ParseControllerConfig(*c, num_dofs);
  } else {
    sc.controller = control::PaperTable2();
  }
  const double control_period = 1.0 / sc.controller.rate_hz;
  const double ratio = control_period / sc.physics.dt_s;
  root.Require(std::abs(ratio - std::round(ratio)) < 1e-6 && ratio >= 1.0 - 1e-9, "controller",
               fmt::format("the control period ({} s) must be a whole multiple of physics.dt_s "
                           "({} s)",
                           FormatNumber(control_period), FormatNumber(sc.physics.dt_s)));

  if (auto t = root.MaybeChild("termination")) {
    Termination& term = sc.termination;
    term.contact_loss_timeout_s =
        t->GetSeconds("contact_loss_timeout_s", term.contact_loss_timeout_s, 0.0);
    t->Require(term.contact_loss_timeout_s >= 0.0, "contact_loss_timeout_s", "must be >= 0 s");
    term.position_tolerance_m = t->Get<double>("position_tolerance_m", term.position_tolerance_m);
    t->Require(term.position_tolerance_m > 0.0, "position_tolerance_m", "must be > 0 m");
    term.attitude_tolerance_deg =
        t->Get<double>("attitude_tolerance_deg", term.attitude_tolerance_deg);
    t->Require(term.attitude_tolerance_deg > 0.0, "attitude_tolerance_deg", "must be > 0 deg");
    term.max_object_speed_m_s = t->Get<double>("max_object_speed_m_s", term.max_object_speed_m_s);
    t->Require(term.max_object_speed_m_s > 0.0, "max_object_speed_m_s", "must be > 0 m/s");
    term.max_joint_speed_rad_s =
        t->Get<double>("max_joint_speed_rad_s", term.max_joint_speed_rad_s);
    t->Require(term.max_joint_speed_rad_s > 0.0, "max_joint_speed_rad_s", "must be > 0 rad/s");
    t->Finish();
  }
  if (auto o = root.MaybeChild("output")) {
    sc.output.trace_rate_hz = o->Get<double>("trace_rate_hz", sc.output.trace_rate_hz);
    o->Require(sc.output.trace_rate_hz > 0.0 && sc.output.trace_rate_hz <= sc.controller.rate_hz,
               "trace_rate_hz", "must be in (0, controller.rate_hz]");
    sc.output.plot = o->Get<bool>("plot", sc.output.plot);
    sc.output.video = o->Get<bool>("video", sc.output.video);
    o->Finish();
  }
  if (auto cam_node = root.MaybeChild("camera")) sc.camera = ParseCameraSetup(*cam_node);
  if (auto look = root.MaybeChild("scene")) sc.look = ParseSceneLook(*look);
  sc.occluders = ParseOccluders(root);
  root.Require(sc.occluders.empty() || sc.camera, "occluders", "occluders need a camera");
  if (auto e = root.MaybeChild("estimation")) {
    EstimationOptions& est = sc.estimation;
    est.estimator = e->Get<std::string>("estimator", est.estimator);
    e->Require(FindEstimator(est.estimator) != nullptr, "estimator",
               fmt::format("must be a registered estimator ({}), got '{}'",
                           fmt::join(EstimatorNames(), " | "), est.estimator));
    if (e->Has("vision")) {
      est.vision_file = e->GetExistingFile("vision");
      est.vision = cam::LoadVisionConfig(est.vision_file);
    }
    est.max_measurement_age_s =
        e->GetSeconds("max_measurement_age_s", est.max_measurement_age_s, 0.0);
    e->Require(est.max_measurement_age_s > 0.0, "max_measurement_age_s", "must be > 0 s");
    est.recovery_frames = e->Get<int>("recovery_frames", est.recovery_frames);
    e->Require(est.recovery_frames >= 1 && est.recovery_frames <= 1000, "recovery_frames",
               "must be in [1, 1000]");
    est.propagate_with_fingertips =
        e->Get<bool>("propagate_with_fingertips", est.propagate_with_fingertips);
    e->Finish();
  }
  // Without a camera only the oracle can know the pose; with one, the paper's scheme is default.
  if (!sc.controller.variant_given) sc.controller.variant = sc.camera ? "paper" : "oracle";
  root.Require(sc.camera || ControllerReadsTruth(sc), "controller",
               fmt::format("variant '{}' needs the pose from a camera: add a camera: section",
                           sc.controller.variant));
  root.Finish();
  return sc;
}

Scenario LoadScenario(const std::filesystem::path& file,
                      const std::vector<vfg::ConfigOverride>& overrides) {
  return ParseScenario(vfg::ConfigNode::LoadFile(file, overrides));
}

Scenario LoadScenario(const std::filesystem::path& file,
                      const std::vector<std::string>& overrides) {
  return ParseScenario(vfg::ConfigNode::LoadFile(file, overrides));
}

}  // namespace vfg::cosim
