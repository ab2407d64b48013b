#include "cosim/camera_setup.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

namespace vfg::cosim {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxCameras = 8;

bool IsCameraName(const std::string& name) {
  return !name.empty() && name.size() <= 32 && std::all_of(name.begin(), name.end(), [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_';
  });
}

std::string TagsName(const CameraSetup& c) {
  return c.no_tags ? "none" : c.auto_tags ? "auto" : c.tags_file.string();
}

bool SameTags(const CameraSetup& a, const CameraSetup& b) {
  if (a.no_tags || b.no_tags) return a.no_tags == b.no_tags;
  if (a.auto_tags || b.auto_tags) return a.auto_tags == b.auto_tags;
  std::error_code ec;
  return fs::equivalent(a.tags_file, b.tags_file, ec);
}

// `tags`: a layout file, `auto`, `{auto: {options}}` (placed once the object is known) or `none`.
void ReadTags(const vfg::ConfigNode& node, CameraSetup& s) {
  node.Require(node.Has("tags"), "tags",
               "is required: a tag layout file, auto, {auto: {...}} or none");
  s.tags_place = node.Place("tags");
  const YAML::Node raw = node.GetRaw("tags");
  if (raw.IsScalar() && raw.Scalar() == "none") {
    node.Skip("tags");
    s.no_tags = true;
  } else if (raw.IsScalar() && raw.Scalar() == "auto") {
    node.Skip("tags");
    s.auto_tags = cam::AutoTagOptions{};
  } else if (raw.IsMap()) {
    const vfg::ConfigNode tags = node.Child("tags");
    tags.Require(tags.Has("auto"), "auto", "a tags mapping is {auto: {options}}");
    s.auto_tags = cam::AutoTagOptions{};
    ReadFields(tags.Child("auto"), *s.auto_tags);
    tags.Finish();
  } else {
    s.tags_file = node.GetExistingFile("tags");
    s.tags = cam::LoadTagLayout(s.tags_file);
  }
}

// The list under `key` of `node` (a scenario, or a rig file).
std::vector<CameraSetup> ParseCameraList(const vfg::ConfigNode& node) {
  std::vector<CameraSetup> cameras;
  for (const vfg::ConfigNode& c : node.Children("cameras")) {
    c.Require(c.Has("name"), "name", "each camera of a rig needs a name");
    cameras.push_back(ParseCameraSetup(c));
  }
  node.Require(!cameras.empty() && cameras.size() <= kMaxCameras, "cameras",
               fmt::format("a rig holds 1 to {} cameras", kMaxCameras));
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j)
      node.Require(cameras[j].name != cameras[i].name, "cameras",
                   fmt::format("two cameras are named '{}'", cameras[i].name));
    node.Require(
        SameTags(cameras[i], cameras[0]), "cameras",
        fmt::format("camera '{}' names tags {}, camera '{}' {}: every camera of a rig "
                    "sees the same tagged object",
                    cameras[i].name, TagsName(cameras[i]), cameras[0].name, TagsName(cameras[0])));
  }
  node.Require(std::any_of(cameras.begin(), cameras.end(),
                           [](const CameraSetup& c) { return c.role == CameraRole::kEstimate; }),
               "cameras", "a rig needs at least one camera with role: estimate");
  return cameras;
}

}  // namespace

std::vector<CameraSetup> ParseCameras(const vfg::ConfigNode& root) {
  if (root.Has("camera") && root.Has("cameras")) {
    // A sweep or --set picking a rig for a scenario written with one camera.
    root.Require(root.SetByOverride("cameras") && !root.SetByOverride("camera"), "cameras",
                 "give camera: (one camera) or cameras: (a rig), not both (an override of "
                 "cameras replaces the file's camera:, unless camera is overridden too)");
    root.Skip("camera");
  } else if (auto one = root.MaybeChild("camera")) {
    std::vector<CameraSetup> cameras = {ParseCameraSetup(*one)};
    one->Require(cameras[0].role == CameraRole::kEstimate, "role",
                 "the only camera must estimate (role: estimate)");
    return cameras;
  }
  if (!root.Has("cameras")) return {};
  if (!root.GetRaw("cameras").IsScalar()) return ParseCameraList(root);
  const vfg::ConfigNode rig = vfg::ConfigNode::LoadFile(root.GetExistingFile("cameras"));
  std::vector<CameraSetup> cameras = ParseCameraList(rig);
  rig.Finish();
  return cameras;
}

void CameraSetup::Check(FieldChecker& c) const {
  camera.Check(c);  // the camera's rules, its file's values with this entry's over them
  c.Require(IsCameraName(name), "name",
            "must be 1 to 32 characters of a-z, 0-9 and _ (it names trace columns)");
  c.Require(look_at_path.empty() || camera.mount.link.empty(), "look_at_path",
            "a look-at path needs a camera fixed in the world");
  CheckKeyframes(c, "look_at_path", look_at_path, false);
}

void CameraSetup::Complete(const vfg::ConfigNode& given) { ReadTags(given, *this); }

CameraSetup ParseCameraSetup(const vfg::ConfigNode& node) {
  // The entry's keys are read over its camera file's camera.
  CameraSetup s;
  s.camera = cam::LoadCameraConfig(node.GetExistingFile("model"));
  ReadFields(node, s);
  const std::optional<vfg::ConfigNode> mount = node.MaybeChild("mount");
  s.mount_link_place = mount && mount->Has("link") ? mount->Place("link") : node.Place("model");
  return s;
}

void OccluderSpec::Check(FieldChecker& c) const { CheckKeyframes(c, "path", path, true); }

void SceneLook::Check(FieldChecker& c) const {
  c.Require(light_direction.norm() > 1e-9, "light_direction", "must not be zero");
  c.Require(fill_light_direction.norm() > 1e-9, "fill_light_direction", "must not be zero");
}

void SceneLook::Complete(const vfg::ConfigNode& given) { table = given.Has("table_top_z_m"); }

void Backdrop::Complete(const vfg::ConfigNode&) { normal.normalize(); }

void Backdrop::Check(FieldChecker& c) const {
  c.Require(normal.norm() > 1e-9, "normal", "must not be zero");
  c.Require(up.cross(normal).norm() > 1e-6 * up.norm() * normal.norm(), "up",
            "must not be zero or parallel to 'normal'");
  c.Require((color_max - color_min).minCoeff() >= 0.0f, "color_max",
            "must be >= color_min in every channel");
}

std::vector<OccluderSpec> ReadOccluders(const vfg::ConfigNode& root) {
  std::vector<OccluderSpec> out;
  if (!root.Has("occluders")) return out;
  for (const vfg::ConfigNode& o : root.Children("occluders")) {
    OccluderSpec s;
    s.name = fmt::format("occluder{}", out.size());
    ReadFields(o, s);
    out.push_back(s);
  }
  root.Require(out.size() <= 50, "occluders", "at most 50 occluders");
  return out;
}

std::vector<OccluderPose> OccludersAt(const std::vector<OccluderSpec>& specs, double t_s) {
  std::vector<OccluderPose> poses;
  for (const OccluderSpec& s : specs) {
    OccluderPose p;
    p.half_extents_m = s.size_m / 2;
    p.rgb = s.rgb;
    p.X_WS.translation() = s.path.At(t_s);
    poses.push_back(p);
  }
  return poses;
}

Eigen::Isometry3d CameraPoseAt(const CameraSetup& setup, int mount_body,
                               const model::KinematicsData& kin, double t_s) {
  Eigen::Isometry3d X_WC = setup.camera.mount.pose;
  if (mount_body >= 0) X_WC = kin.X_WB[mount_body] * setup.camera.mount.pose;
  if (!setup.look_at_path.empty()) {
    // Keep the camera's position and its "up" (image -y) as close to the original as possible.
    const Eigen::Vector3d up = -X_WC.linear().col(1);
    X_WC = cam::LookAt(X_WC.translation(), setup.look_at_path.At(t_s), up);
  }
  return X_WC;
}

}  // namespace vfg::cosim
