#include "dataset/randomization.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vfg::dataset {
namespace {

// Block numbers of the generators (part of each generator's seed: never renumber them).
enum Block : int {
  kEpisodeSeed = 0,
  kTarget = 1,
  kCamera = 2,
  kLight = 3,
  kBackground = 4,
  kBackdrop = 5,
  kOccluders = 6,
  kNoise = 7,
  kBlur = 8,
};

// Two unit vectors completing `n` (unit) to an orthonormal basis.
void NormalBasis(const Eigen::Vector3d& n, Eigen::Vector3d* a, Eigen::Vector3d* b) {
  const Eigen::Vector3d e =
      std::abs(n.x()) < 0.6 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  *a = n.cross(e).normalized();
  *b = n.cross(*a);
}

std::string YamlColour(const Eigen::Vector3d& c) { return YamlVector(c); }

Eigen::Vector3d UniformColour(BlockRandom* r, const ColourRange& range) {
  Eigen::Vector3d c;
  for (int i = 0; i < 3; ++i) c[i] = r->Uniform(range.color_min[i], range.color_max[i]);
  return c;
}

}  // namespace

BlockRandom::BlockRandom(std::uint64_t seed, int episode, int block) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed & 0xffffffffu),
                    static_cast<std::uint32_t>(seed >> 32), static_cast<std::uint32_t>(episode),
                    static_cast<std::uint32_t>(block)};
  rng_.seed(seq);
}

double BlockRandom::Unit() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

int BlockRandom::Integer(int lo, int hi) {
  const int n = hi - lo + 1;
  return lo + std::min(n - 1, static_cast<int>(Unit() * n));
}

Eigen::Vector3d BlockRandom::Direction() {
  const double z = 2.0 * Unit() - 1.0;
  const double phi = 2.0 * std::numbers::pi * Unit();
  const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
  return Eigen::Vector3d(s * std::cos(phi), s * std::sin(phi), z);
}

Eigen::Vector3d BlockRandom::Offset(const Eigen::Vector3d& a) {
  Eigen::Vector3d d;
  for (int i = 0; i < 3; ++i) d[i] = Uniform(-a[i], a[i]);
  return d;
}

Eigen::Matrix3d BlockRandom::SmallRotation(double max_deg) {
  const Eigen::Vector3d axis = Direction();
  const double angle = Uniform(0.0, max_deg) * std::numbers::pi / 180.0;
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

std::string YamlNumber(double v) { return fmt::format("{}", v); }

std::string YamlVector(const Eigen::Vector3d& v) {
  return fmt::format("[{}, {}, {}]", YamlNumber(v.x()), YamlNumber(v.y()), YamlNumber(v.z()));
}

std::string YamlMatrix(const Eigen::Matrix3d& m) {
  return fmt::format("[{}, {}, {}]", YamlVector(m.row(0).transpose()),
                     YamlVector(m.row(1).transpose()), YamlVector(m.row(2).transpose()));
}

EpisodePlan PlanEpisode(const DatasetConfig& config, int episode) {
  EpisodePlan plan;
  plan.episode = episode;
  plan.scene_id = config.first_scene_id + episode;
  plan.seed = BlockRandom(config.seed, episode, kEpisodeSeed).Bits() >> 1;  // fits YAML int64
  const cosim::Scenario& base = config.base;
  const cosim::CameraSetup& camera = base.main_camera();
  const Randomization& rz = config.randomize;
  const double duration = config.EpisodeDuration();

  std::vector<std::string>& o = plan.overrides;
  o = config.fixed_overrides;
  if (config.duration_s) o.push_back("duration_s=" + YamlNumber(*config.duration_s));
  o.push_back(fmt::format("seed={}", plan.seed));

  // The controller's goal.
  if (rz.target) {
    BlockRandom r(rz.target->seed.value_or(config.seed), episode, kTarget);
    const Eigen::Vector3d x_d = base.controller.x_d + r.Offset(rz.target->position_offset_m);
    const Eigen::Matrix3d R_d =
        base.controller.R_d.rotation * r.SmallRotation(rz.target->rotation_deg);
    o.push_back("controller.x_d=" + YamlVector(x_d));
    o.push_back("controller.R_d=" + YamlMatrix(R_d));
  }

  // Where the camera is (its mount pose, in the mount's parent frame).
  Eigen::Isometry3d X_PC = camera.camera.mount.pose;
  if (rz.camera) {
    BlockRandom r(rz.camera->seed.value_or(config.seed), episode, kCamera);
    X_PC.translation() += r.Offset(rz.camera->position_offset_m);
    X_PC.linear() = X_PC.linear() * r.SmallRotation(rz.camera->rotation_deg);
    o.push_back(fmt::format("camera.mount={{link: \"{}\", pose: {{position: {}, rotation: {}}}}}",
                            camera.camera.mount.link, YamlVector(X_PC.translation()),
                            YamlMatrix(X_PC.linear())));
  }

  // Light and background colour.
  if (rz.light) {
    BlockRandom r(rz.light->seed.value_or(config.seed), episode, kLight);
    const Eigen::Vector3d d = base.look.light_direction.normalized();
    Eigen::Vector3d a, b;
    NormalBasis(d, &a, &b);
    const double phi = 2.0 * std::numbers::pi * r.Unit();
    const Eigen::Vector3d axis = std::cos(phi) * a + std::sin(phi) * b;
    const double angle = r.Uniform(0.0, rz.light->direction_deg) * std::numbers::pi / 180.0;
    o.push_back("scene.light_direction=" +
                YamlVector(Eigen::AngleAxisd(angle, axis).toRotationMatrix() * d));
    if (rz.light->intensity)
      o.push_back("scene.light_intensity=" + YamlNumber(r.Uniform(*rz.light->intensity)));
    // Drawn last, so that adding it leaves the key light's draws as they were.
    if (rz.light->fill_intensity)
      o.push_back("scene.fill_light_intensity=" + YamlNumber(r.Uniform(*rz.light->fill_intensity)));
  }
  if (rz.background) {
    BlockRandom r(rz.background->seed.value_or(config.seed), episode, kBackground);
    o.push_back("scene.background=" + YamlColour(UniformColour(&r, rz.background->colours)));
  }

  // A tiled wall across the camera's view, beyond the hand-arm.
  if (rz.backdrop) {
    const BackdropRandomization& b = *rz.backdrop;
    BlockRandom r(b.seed.value_or(config.seed), episode, kBackdrop);
    const bool present = r.Chance(b.probability);
    const double distance = r.Uniform(b.distance_m);
    const std::uint64_t tiles_seed = r.Bits() >> 1;
    if (present) {
      const cam::Intrinsics& k = camera.camera.intrinsics;
      const Eigen::Vector3d z = X_PC.linear().col(2), y = X_PC.linear().col(1);
      const double w = distance * k.width / k.fx * b.margin;
      const double h = distance * k.height / k.fy * b.margin;
      o.push_back(fmt::format(
          "scene.backdrop={{center: {}, normal: {}, up: {}, size: [{}, {}], tiles: [{}, {}], "
          "color_min: {}, color_max: {}, colors: {}, seed: {}}}",
          YamlVector(X_PC.translation() + distance * z), YamlVector(-z), YamlVector(-y),
          YamlNumber(w), YamlNumber(h), b.tiles.x(), b.tiles.y(), YamlColour(b.colours.color_min),
          YamlColour(b.colours.color_max), b.colors, tiles_seed));
    }
  }

  // Boxes that cross the line of sight from the camera to the object's start.
  if (rz.occluders) {
    const OccluderRandomization& oc = *rz.occluders;
    BlockRandom r(oc.seed.value_or(config.seed), episode, kOccluders);
    const int count = r.Integer(oc.count.lo, oc.count.hi);
    const Eigen::Vector3d eye = X_PC.translation();
    const Eigen::Vector3d sight = base.initial.object_position - eye;
    Eigen::Vector3d a, b;
    NormalBasis(sight.normalized(), &a, &b);
    std::string list;
    for (int k = 0; k < count; ++k) {
      Eigen::Vector3d size;
      for (int i = 0; i < 3; ++i) size[i] = r.Uniform(oc.size_min[i], oc.size_max[i]);
      const Eigen::Vector3d colour = UniformColour(&r, oc.colours);
      const double speed = r.Uniform(oc.speed_m_s);
      const Eigen::Vector3d crossing = eye + r.Uniform(oc.sight_fraction) * sight;
      const double t_cross = r.Uniform(oc.crossing_fraction) * duration;
      const double phi = 2.0 * std::numbers::pi * r.Unit();
      const Eigen::Vector3d dir = std::cos(phi) * a + std::sin(phi) * b;
      list += fmt::format(
          "{}{{name: occluder{}, size: {}, color: {}, path: [{{t: 0, position: {}}}, "
          "{{t: {}, position: {}}}]}}",
          k == 0 ? "" : ", ", k, YamlVector(size), YamlColour(colour),
          YamlVector(crossing - speed * t_cross * dir), YamlNumber(duration),
          YamlVector(crossing + speed * (duration - t_cross) * dir));
    }
    o.push_back("occluders=[" + list + "]");
  }

  // Image noise and motion blur.
  if (rz.noise) {
    BlockRandom r(rz.noise->seed.value_or(config.seed), episode, kNoise);
    o.push_back("camera.realism.noise_sigma=" + YamlNumber(r.Uniform(rz.noise->sigma)));
    o.push_back(fmt::format("camera.realism.seed={}", plan.seed));
  }
  if (rz.blur) {
    const BlurRandomization& b = *rz.blur;
    BlockRandom r(b.seed.value_or(config.seed), episode, kBlur);
    const bool blurred = r.Chance(b.probability);
    const int subframes = r.Integer(b.subframes.lo, b.subframes.hi);
    const double exposure = r.Uniform(b.exposure_s);
    o.push_back("camera.timing.exposure_s=" + YamlNumber(blurred ? exposure : 0.0));
    o.push_back(fmt::format("camera.realism.blur_subframes={}", blurred ? subframes : 1));
  }
  return plan;
}

}  // namespace vfg::dataset
