#include "dataset/dataset_config.h"

#include <fmt/format.h>

#include <cctype>

#include "core/path_name.h"

namespace vfg::dataset {
namespace {

// "key.path=value": an '=' after a non-empty key.
bool IsAssignment(const std::string& o) {
  return o.find('=') != std::string::npos && o.front() != '=';
}

bool IsSplitName(const std::string& split) {
  if (split.empty()) return false;
  for (char ch : split)
    if (!std::islower(static_cast<unsigned char>(ch)) &&
        !std::isdigit(static_cast<unsigned char>(ch)) && ch != '_')
      return false;
  return true;
}

// The randomisation's rules that depend on the base scenario's camera.
void CheckAgainstCamera(const Randomization& r, const cosim::CameraSetup& camera, FieldChecker& c) {
  const bool fixed = camera.camera.mount.link.empty();
  if (r.backdrop) {
    c.Require(fixed, "randomize.backdrop",
              "a backdrop is placed from the camera's pose: it needs a camera fixed in the world");
    const double far = 0.95 * camera.camera.clip.far_m;
    c.Require(
        r.backdrop->distance_m.hi <= far, "randomize.backdrop.distance_m",
        fmt::format("must end before 0.95 x the camera's far plane ({} m)", FormatNumber(far)));
  }
  if (r.occluders)
    c.Require(fixed, "randomize.occluders",
              "occluders are placed across the camera's line of sight: they need a camera fixed "
              "in the world");
  if (r.blur) {
    const double frame_period = 1.0 / camera.camera.timing.fps;
    c.Require(r.blur->exposure_s.hi < frame_period, "randomize.blur.exposure_s",
              fmt::format("must be shorter than the camera's frame period ({} s)",
                          FormatNumber(frame_period)));
  }
}

}  // namespace

void ColourRange::Check(FieldChecker& c) const {
  c.Require((color_max - color_min).minCoeff() >= 0.0, "color_max",
            "must be >= color_min in every entry");
}

void OccluderRandomization::Check(FieldChecker& c) const {
  c.Require((size_max - size_min).minCoeff() >= 0.0, "size_max",
            "must be >= size_min in every entry");
  colours.Check(c);
}

void DatasetConfig::Check(FieldChecker& c) const {
  const std::string name_problem = PathNameProblem(name);
  c.Require(name_problem.empty(), "name", name_problem + " (it names the output folder)");
  for (const std::string& o : fixed_overrides)
    c.Require(IsAssignment(o), "set", fmt::format("'{}' is not key.path=value", o));
  c.Require(first_scene_id + episodes <= 1000000, "first_scene_id",
            "scene ids (first_scene_id + episode) must be in [0, 999999]");
  c.Require(IsSplitName(split), "split",
            "must be lower-case letters, digits and '_' (e.g. train, test)");
  c.Require(base.has_camera(), "base_scenario",
            fmt::format("'{}' has no camera: a dataset needs images", base_scenario.string()));
  if (!base.has_camera()) return;
  for (const cosim::CameraSetup& camera : base.cameras) {
    c.Require(camera.camera.distortion.IsZero(), "base_scenario",
              fmt::format("camera '{}' of '{}' has lens distortion; BOP describes a pinhole "
                          "camera (cam_K) only",
                          camera.name, base_scenario.string()));
    const cam::Intrinsics &k = camera.camera.intrinsics, &k0 = base.main_camera().camera.intrinsics;
    c.Require(k.width == k0.width && k.height == k0.height, "base_scenario",
              fmt::format("camera '{}' of '{}' has another image size than camera '{}': a "
                          "dataset's images have one size (camera.json)",
                          camera.name, base_scenario.string(), base.main_camera().name));
  }
  if (base.cameras.size() > 1)
    for (const auto& [on, key] : {std::pair{randomize.camera.has_value(), "randomize.camera"},
                                  {randomize.noise.has_value(), "randomize.noise"},
                                  {randomize.blur.has_value(), "randomize.blur"}})
      c.Require(!on, key,
                fmt::format("varies the scenario's camera: section; '{}' has a rig of {} cameras",
                            base_scenario.string(), base.cameras.size()));
  c.Require(skip_first_s < EpisodeDuration(), "skip_first_s", "must be shorter than an episode");
  CheckAgainstCamera(randomize, base.main_camera(), c);
}

void DatasetConfig::Validate() const {
  base.Validate();
  ValidateFields(*this, "");
}

DatasetConfig ParseDatasetConfig(const vfg::ConfigNode& root) {
  DatasetConfig c;
  c.file = root.file();
  ReadListedFields(root, c);
  c.base_scenario_text = root.Get<std::string>("base_scenario");
  // The base scenario as every episode starts from it (Check: it must have a pinhole camera).
  std::vector<vfg::ConfigOverride> fixed;
  for (const std::string& o : c.fixed_overrides) {
    root.Require(IsAssignment(o), "set", fmt::format("'{}' is not key.path=value", o));
    fixed.push_back({o, root.Where("set")});
  }
  c.base = cosim::LoadScenario(c.base_scenario, fixed);
  CheckFieldsAt(root, c);
  root.Finish();
  return c;
}

DatasetConfig LoadDatasetConfig(const std::filesystem::path& file,
                                const std::vector<std::string>& overrides) {
  return ParseDatasetConfig(vfg::ConfigNode::LoadFile(file, overrides));
}

}  // namespace vfg::dataset
