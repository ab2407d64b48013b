#pragma once
// A scenario: one YAML file that describes one run completely (model, initial state, physics,
// contact, controller, termination, outputs). Unknown keys and impossible values are errors
// naming the file, line and key.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "camera/vision/vision_pipeline.h"
#include "control/controller_config.h"
#include "control/controller_registry.h"
#include "core/config_node.h"
#include "core/field_list.h"
#include "cosim/camera_setup.h"
#include "cosim/roi_planner.h"
#include "sim/physics_config.h"

namespace vfg::cosim {

/// The joint order of the paper: q_a1..q_a5, q_11..q_15, q_21..q_24, q_31..q_34.
const std::vector<std::string>& PaperJointOrder();

struct ModelFiles {
  std::filesystem::path hand_arm_urdf;
  std::filesystem::path object_urdf;
  std::vector<std::string> joint_order = PaperJointOrder();
  std::vector<std::string> fingertip_links = {"thumb_tip", "finger2_tip", "finger3_tip"};

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("hand_arm", s.hand_arm_urdf, NoRule().Required());
    v("object", s.object_urdf, NoRule().Required());
    v("joint_order", s.joint_order);
    v("fingertips", s.fingertip_links);
  }
  void Check(FieldChecker& c) const;
};

/// The state at t = 0. The file gives q per joint group (`q_arm`, `q_thumb`, `q_finger2`,
/// `q_finger3`: model/joint_groups.h), read beside the field list.
struct InitialState {
  Eigen::VectorXd q;  ///< joint angles in joint order [rad]; velocities start at zero (Table 3)
  Eigen::Vector3d object_position = Eigen::Vector3d::Zero();      ///< x(0) [m]
  Eigen::Matrix3d object_rotation = Eigen::Matrix3d::Identity();  ///< R(0)

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("object_position", s.object_position, NoRule().Required());
    v("object_rotation", s.object_rotation);
  }
  void Check(FieldChecker& c) const;
};

/// When a run stops early.
struct Termination {
  /// A fingertip out of contact longer than this ends the run as "dropped" [s].
  double contact_loss_timeout_s = 0.05;
  /// Convergence thresholds used for the summary's time-to-converge [m], [deg].
  double position_tolerance_m = 0.005;
  double attitude_tolerance_deg = 2.0;
  /// A state moving faster than this has blown up: the run ends as "diverged" [m/s], [rad/s]
  /// (the prism moves at cm/s and the joints at a few rad/s in every shipped scenario).
  double max_object_speed_m_s = 50.0;
  double max_joint_speed_rad_s = 500.0;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("contact_loss_timeout_s", s.contact_loss_timeout_s, AtLeast(0, "s").Seconds());
    v("position_tolerance_m", s.position_tolerance_m, Above(0, "m"));
    v("attitude_tolerance_deg", s.attitude_tolerance_deg, Above(0, "deg"));
    v("max_object_speed_m_s", s.max_object_speed_m_s, Above(0, "m/s"));
    v("max_joint_speed_rad_s", s.max_joint_speed_rad_s, Above(0, "rad/s"));
  }
};

struct OutputOptions {
  double trace_rate_hz = 100.0;  ///< rows per simulated second in trace.csv
  bool plot =
      true;  ///< write plot.png (and timeline.png with a camera; /usr/bin/python3 + matplotlib)
  bool video = true;  ///< write camera.mp4 when there is a camera

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("trace_rate_hz", s.trace_rate_hz, Above(0, "Hz"));  // and <= controller.rate_hz
    v("plot", s.plot);
    v("video", s.video);
  }
};

/// How camera measurements become "available" to the controller.
struct EstimationOptions {
  /// The registered estimator (cosim/estimator.h) that turns frames into measurements.
  std::string estimator = "apriltag";
  std::filesystem::path vision_file;  ///< detector and gates (empty: built-in defaults)
  cam::VisionConfig vision;
  /// A valid measurement older than this (since its capture) no longer counts as available [s].
  double max_measurement_age_s = 0.1;
  /// After a loss, this many consecutive valid measurements are needed before switching back.
  int recovery_frames = 1;
  /// Carry each measurement from its capture time to the present with the virtual frame's motion
  /// since (x + dx_c, dR_vir R). Not in the paper: it removes the camera's sample-and-hold delay
  /// that makes the printed gains ring at 30 fps (experiments/README.md, "Choices made by
  /// experiment").
  bool propagate_with_fingertips = false;
  /// Region of interest: render and detect only around the predicted tags (cosim/roi_planner.h).
  RoiOptions roi;
  /// With camera latency, develop each capture on a second thread while physics goes on
  /// (cosim/camera_rig.h); results are identical either way.
  bool overlap_camera = false;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("estimator", s.estimator);
    v("vision", s.vision_file);  // then read into `vision`
    v("max_measurement_age_s", s.max_measurement_age_s, Above(0, "s").Seconds());
    v("recovery_frames", s.recovery_frames, Between(1, 1000));
    v("propagate_with_fingertips", s.propagate_with_fingertips);
    v("overlap_camera", s.overlap_camera);
    v.Section("roi", s.roi);
  }
  void Check(FieldChecker& c) const;
};

struct Scenario {
  std::filesystem::path file;  ///< where it was read from
  std::string name;
  std::string description;
  double duration_s = 10.0;
  std::uint64_t seed = 1;
  ModelFiles model;
  InitialState initial;
  sim::PhysicsConfig physics;
  control::ControllerConfig controller;
  Termination termination;
  OutputOptions output;
  /// The virtual cameras (a rig: `cameras:`, or `camera:` for one) and their tags (empty: no
  /// camera in this scenario), and the scene's looks.
  std::vector<CameraSetup> cameras;
  SceneLook look;
  std::vector<OccluderSpec> occluders;
  EstimationOptions estimation;

  /// The top-level keys read here; initial_state, controller, camera(s), scene and occluders
  /// are read in parts of their own (ScenarioParts, scenario.cc), each from its own field list
  /// but for the joint-group keys of initial_state and controller and controller.R_d.
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("name", s.name, NoRule().Required());
    v("description", s.description);
    v("duration_s", s.duration_s, AboveUpTo(0, 1e5, "s").Seconds().Required());
    v("seed", s.seed);
    v.Section("model", s.model, true);
    v.Section("physics", s.physics);
    v.Section("contact", s.physics.contact);
    v.Section("termination", s.termination);
    v.Section("output", s.output);
    v.Section("estimation", s.estimation);
  }
  bool has_camera() const { return !cameras.empty(); }
  /// The first camera of the rig (the one single-camera tools use: render, bench render,
  /// datasets' shared camera); throws vfg::Error naming the file when there is none.
  const CameraSetup& main_camera() const;
  /// The cameras with role estimate, in rig order.
  std::vector<const CameraSetup*> estimating_cameras() const;

  /// Rules across sections (control period vs dt, trace rate vs control rate, a camera for a
  /// controller that needs one, ...).
  void Check(FieldChecker& c) const;
  /// Checks a scenario built or changed in code as the parser checks a file; throws vfg::Error
  /// naming the key path and the reason.
  void Validate() const;
};

/// Loads and validates a scenario file, after applying "key.path=value" overrides (as given to
/// `vfgrasp run --set`). Throws ConfigError (file, line, key, reason).
Scenario LoadScenario(const std::filesystem::path& file,
                      const std::vector<std::string>& overrides = {});
/// The same with overrides that carry their origin (named in error messages).
Scenario LoadScenario(const std::filesystem::path& file,
                      const std::vector<vfg::ConfigOverride>& overrides);

/// True when the scenario's controller reads the simulation's true pose (the oracle): it needs no
/// camera and its pose is always available.
bool ControllerReadsTruth(const Scenario& scenario);
/// Why the controller `controller`, reading its pose from `source`, cannot run in `scenario` (it
/// needs an estimating camera and the scenario has none), or "" when it can. Scenario::Check
/// asks it of the variant, Episode of a controller given in code (EpisodePlugins).
std::string PoseSourceProblem(const Scenario& scenario, const std::string& controller,
                              control::PoseSource source);

/// Parses an already loaded scenario node (tests, sweeps).
Scenario ParseScenario(const vfg::ConfigNode& root);

}  // namespace vfg::cosim
