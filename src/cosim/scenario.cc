#include "cosim/scenario.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string_view>

#include "control/controller_registry.h"
#include "core/config_file_cache.h"
#include "core/error.h"
#include "core/path_name.h"
#include "core/rotation.h"
#include "core/time.h"
#include "cosim/estimator.h"
#include "cosim/object_tags.h"
#include "model/joint_groups.h"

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

// A scenario is read in parts, each from its own top-level keys and into its own members: the
// listed fields first (the rest of the keys), then the sections read by hand.
struct ScenarioPart {
  const char* name;
  std::vector<std::string> keys;  // the top-level keys it reads (none: every key no other reads)
  void (*read)(const vfg::ConfigNode& root, Scenario* sc);
  void (*copy)(const Scenario& from, Scenario* to);  // its members
};

const std::vector<ScenarioPart>& ScenarioParts() {
  static const std::vector<ScenarioPart> parts = {
      {"listed",
       {},
       [](const vfg::ConfigNode& root, Scenario* sc) {
         sc->file = root.file();
         ReadListedFields(root, *sc);
       },
       [](const Scenario& from, Scenario* to) { *to = from; }},
      {"initial_state",
       {"initial_state"},
       [](const vfg::ConfigNode& root, Scenario* sc) {
         ReadFields(root.Child("initial_state"), sc->initial);
       },
       [](const Scenario& from, Scenario* to) { to->initial = from.initial; }},
      {"controller",
       {"controller"},
       [](const vfg::ConfigNode& root, Scenario* sc) {
         if (auto c = root.MaybeChild("controller"))
           sc->controller = control::ParseControllerConfig(*c, model::kPaperJointCount);
         else
           sc->controller = control::PaperTable2();
       },
       [](const Scenario& from, Scenario* to) { to->controller = from.controller; }},
      {"cameras",
       {"camera", "cameras"},
       [](const vfg::ConfigNode& root, Scenario* sc) { sc->cameras = ParseCameras(root); },
       [](const Scenario& from, Scenario* to) { to->cameras = from.cameras; }},
      {"scene",
       {"scene"},
       [](const vfg::ConfigNode& root, Scenario* sc) {
         if (auto look = root.MaybeChild("scene")) ReadFields(*look, sc->look);
       },
       [](const Scenario& from, Scenario* to) { to->look = from.look; }},
      {"occluders",
       {"occluders"},
       [](const vfg::ConfigNode& root, Scenario* sc) { sc->occluders = ReadOccluders(root); },
       [](const Scenario& from, Scenario* to) { to->occluders = from.occluders; }},
  };
  return parts;
}

// The part that reads the top-level key `key`.
const ScenarioPart& PartOf(std::string_view key) {
  const std::vector<ScenarioPart>& parts = ScenarioParts();
  for (const ScenarioPart& p : parts)
    if (std::find(p.keys.begin(), p.keys.end(), key) != p.keys.end()) return p;
  return parts.front();
}

// What follows the parts: the controller's default, which needs the cameras.
void FinishScenario(const vfg::ConfigNode& root, Scenario* sc) {
  // Without a camera only the oracle can know the pose; with one, the paper's scheme is default.
  if (!sc->controller.variant_given) sc->controller.variant = sc->has_camera() ? "paper" : "oracle";
  // The cameras' tags on the object's mesh: placed (tags: auto) or checked to lie on it.
  ResolveCameraTags(sc->model.object_urdf, sc->cameras);
  CheckTagsForEstimator(sc->cameras, sc->estimation.estimator);
  CheckFieldsAt(root, *sc);
}

// While a ConfigFileCache lives (a sweep checking its episodes), each part of a scenario is read
// once per distinct list of the overrides that reach its keys: its content depends on the file
// and those alone. A part read is remembered only once the whole scenario has been accepted, so
// a remembered part has passed every check, the unknown-key check included. A scenario whose
// parts are all remembered is assembled without building its tree.
Scenario LoadScenarioWithCache(vfg::ConfigFileCache& cache, const std::filesystem::path& file,
                               const std::vector<vfg::ConfigOverride>& overrides) {
  const std::vector<ScenarioPart>& parts = ScenarioParts();
  std::vector<std::string> keys(parts.size());
  for (std::size_t i = 0; i < parts.size(); ++i)
    keys[i] = fmt::format("scenario part\n{}\n{}", file.string(), parts[i].name);
  for (const vfg::ConfigOverride& o : overrides) {
    const std::string top = o.assignment.substr(0, o.assignment.find_first_of(".[="));
    keys[&PartOf(top) - parts.data()] += '\0' + o.assignment;
  }
  std::vector<std::shared_ptr<const void>> known(parts.size());
  bool all_known = true;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    known[i] = cache.FindResult(keys[i]);
    all_known = all_known && known[i];
  }
  const vfg::ConfigNode root = all_known ? vfg::ConfigNode::LoadFile(file)  // for Check's places
                                         : vfg::ConfigNode::LoadFile(file, overrides);
  Scenario sc;
  std::vector<std::shared_ptr<const Scenario>> read(parts.size());
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (known[i]) {
      parts[i].copy(*std::static_pointer_cast<const Scenario>(known[i]), &sc);
      for (const std::string& k : root.Keys())
        if (&PartOf(k) == &parts[i]) root.Skip(k);
      continue;
    }
    auto part = std::make_shared<Scenario>();
    parts[i].read(root, part.get());
    parts[i].copy(*part, &sc);
    read[i] = part;
  }
  FinishScenario(root, &sc);
  root.Finish();
  for (std::size_t i = 0; i < parts.size(); ++i)
    if (read[i]) cache.RememberResult(keys[i], read[i]);
  return sc;
}

}  // namespace

bool ControllerReadsTruth(const Scenario& sc) {
  const control::ControllerEntry* entry = control::FindController(sc.controller.variant);
  return entry && entry->pose_source == control::PoseSource::kTruth;
}

std::string PoseSourceProblem(const Scenario& sc, const std::string& controller,
                              control::PoseSource source) {
  if (source == control::PoseSource::kTruth || !sc.estimating_cameras().empty()) return "";
  return fmt::format("variant '{}' needs the pose from a camera: add a camera: section",
                     controller);
}

void ModelFiles::Check(FieldChecker& c) const {
  c.Require(fingertip_links.size() == 3, "fingertips",
            "the paper's controller needs exactly three fingertips");
  c.Require(joint_order.size() == model::kPaperJointCount, "joint_order",
            fmt::format("must list the paper's {} joints, got {}", model::kPaperJointCount,
                        joint_order.size()));
}

void InitialState::Check(FieldChecker& c) const {
  c.Require(q.size() == model::kPaperJointCount, "q_arm",
            fmt::format("q must hold {} joint angles", model::kPaperJointCount));
  c.Require(object_position.norm() <= kMaxWorkspaceRadiusM, "object_position",
            fmt::format("must be within {} m of the world origin (the hand-arm's base)",
                        kMaxWorkspaceRadiusM));
  c.Require(IsRotation(object_rotation, 1e-9), "object_rotation", "must be a rotation matrix");
}

void EstimationOptions::Check(FieldChecker& c) const {
  c.Require(FindEstimator(estimator) != nullptr, "estimator",
            fmt::format("must be a registered estimator ({}), got '{}'",
                        fmt::join(EstimatorNames(), " | "), estimator));
}

void Scenario::Check(FieldChecker& c) const {
  const std::string name_problem = PathNameProblem(name);
  c.Require(name_problem.empty(), "name", name_problem + " (it names the output folder)");
  const double control_period = 1.0 / controller.rate_hz;
  const double ratio = control_period / physics.dt_s;
  c.Require(std::abs(ratio - std::round(ratio)) < 1e-6 && ratio >= 1.0 - 1e-9, "controller",
            fmt::format("the control period ({} s) must be a whole multiple of physics.dt_s "
                        "({} s)",
                        FormatNumber(control_period), FormatNumber(physics.dt_s)));
  c.Require(output.trace_rate_hz <= controller.rate_hz, "output.trace_rate_hz",
            "must be in (0, controller.rate_hz]");
  c.Require(occluders.empty() || has_camera(), "occluders", "need a camera");
  const std::string pose_problem = PoseSourceProblem(
      *this, controller.variant,
      ControllerReadsTruth(*this) ? control::PoseSource::kTruth : control::PoseSource::kEstimator);
  c.Require(pose_problem.empty(), "controller", pose_problem);
}

const CameraSetup& Scenario::main_camera() const {
  if (cameras.empty()) throw vfg::Error(file.string() + ": the scenario has no camera");
  return cameras.front();
}

std::vector<const CameraSetup*> Scenario::estimating_cameras() const {
  std::vector<const CameraSetup*> out;
  for (const CameraSetup& c : cameras)
    if (c.role == CameraRole::kEstimate) out.push_back(&c);
  return out;
}

void Scenario::Validate() const {
  ValidateFields(*this, "");
  ValidateFields(initial, "initial_state");
  controller.Validate();
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    ValidateFields(cameras[i], cameras.size() == 1 ? "camera" : fmt::format("cameras[{}]", i));
    cameras[i].camera.Validate();
  }
  estimation.vision.value.detector.Validate();
  estimation.vision.value.pose.Validate();
  ValidateFields(look, "scene");
  for (std::size_t i = 0; i < occluders.size(); ++i)
    ValidateFields(occluders[i], fmt::format("occluders[{}]", i));
}

Scenario ParseScenario(const vfg::ConfigNode& root) {
  Scenario sc;
  for (const ScenarioPart& part : ScenarioParts()) part.read(root, &sc);
  FinishScenario(root, &sc);
  root.Finish();
  return sc;
}

Scenario LoadScenario(const std::filesystem::path& file,
                      const std::vector<vfg::ConfigOverride>& overrides) {
  if (vfg::ConfigFileCache* cache = vfg::ConfigFileCache::Active())
    return LoadScenarioWithCache(*cache, file, overrides);
  return ParseScenario(vfg::ConfigNode::LoadFile(file, overrides));
}

Scenario LoadScenario(const std::filesystem::path& file,
                      const std::vector<std::string>& overrides) {
  std::vector<vfg::ConfigOverride> given;
  for (const std::string& o : overrides) given.push_back({o, "--set"});
  return LoadScenario(file, given);
}

}  // namespace vfg::cosim
