#include "camera/tag_layout.h"

#include <fmt/format.h>

#include <cmath>
#include <set>

#include "core/config_node.h"

namespace vfg::cam {

bool ObjectFace::Contains(const Eigen::Vector2d& uv, double tolerance) const {
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const Eigen::Vector2d a = outline[i], b = outline[(i + 1) % outline.size()];
    const Eigen::Vector2d edge = b - a;
    // Inside a CCW polygon: left of every edge.
    const double cross = edge.x() * (uv - a).y() - edge.y() * (uv - a).x();
    if (cross < -tolerance * edge.norm()) return false;
  }
  return !outline.empty();
}

const TagPlacement* TagLayout::FindTag(int id) const {
  for (const auto& t : tags)
    if (t.id == id) return &t;
  return nullptr;
}

const ObjectFace* TagLayout::FindFace(const std::string& name) const {
  for (const auto& f : faces)
    if (f.name == name) return &f;
  return nullptr;
}

std::array<Eigen::Vector3d, 4> TagCornersInTag(double size_m) {
  const double h = 0.5 * size_m;
  return {Eigen::Vector3d(-h, h, 0), Eigen::Vector3d(h, h, 0), Eigen::Vector3d(h, -h, 0),
          Eigen::Vector3d(-h, -h, 0)};
}

std::array<Eigen::Vector3d, 4> TagCornersInObject(const TagPlacement& tag) {
  std::array<Eigen::Vector3d, 4> corners = TagCornersInTag(tag.size_m);
  for (auto& c : corners) c = tag.X_OT * c;
  return corners;
}

namespace {

Eigen::Isometry3d TagPose(const ObjectFace& face, const TagPlacement& tag, double offset) {
  const Eigen::Vector3d v = face.v_axis();
  const double c = std::cos(tag.rotation_rad), s = std::sin(tag.rotation_rad);
  const Eigen::Vector3d x_T = c * face.u_axis + s * v;
  const Eigen::Vector3d z_T = -face.normal;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x_T;
  X.linear().col(1) = z_T.cross(x_T);
  X.linear().col(2) = z_T;
  X.translation() =
      face.origin + tag.position.x() * face.u_axis + tag.position.y() * v + offset * face.normal;
  return X;
}

}  // namespace

TagLayout LoadTagLayout(const std::filesystem::path& file) {
  const vfg::ConfigNode root = vfg::ConfigNode::LoadFile(file);
  TagLayout layout;
  layout.family = root.Get<std::string>("family");
  root.Require(layout.family == "tag36h11", "family", "only 'tag36h11' is supported");
  layout.surface_offset_m = root.Get<double>("surface_offset_m", 0.0);
  root.Require(layout.surface_offset_m >= 0.0 && layout.surface_offset_m < 0.01, "surface_offset_m",
               "must be in [0, 0.01) m");

  for (const vfg::ConfigNode& f : root.Children("faces")) {
    ObjectFace face;
    face.name = f.Get<std::string>("name");
    face.origin = f.Get<Eigen::Vector3d>("origin");
    face.normal = f.Get<Eigen::Vector3d>("normal");
    face.u_axis = f.Get<Eigen::Vector3d>("u_axis");
    f.Require(std::abs(face.normal.norm() - 1.0) < 1e-6, "normal", "must be a unit vector");
    f.Require(std::abs(face.u_axis.norm() - 1.0) < 1e-6, "u_axis", "must be a unit vector");
    f.Require(std::abs(face.normal.dot(face.u_axis)) < 1e-6, "u_axis",
              "must be orthogonal to the normal");
    // Files give 8 digits: re-orthonormalise so that derived tag frames are exact rotations.
    face.normal.normalize();
    face.u_axis = (face.u_axis - face.u_axis.dot(face.normal) * face.normal).normalized();
    if (f.Has("polygon")) {
      f.Require(!f.Has("u_range") && !f.Has("v_range"), "polygon",
                "give either 'polygon' or 'u_range' and 'v_range'");
      for (const vfg::ConfigNode& p : f.Children("polygon")) {
        face.outline.emplace_back(p.Get<double>("u"), p.Get<double>("v"));
        p.Finish();
      }
      f.Require(face.outline.size() >= 3, "polygon", "needs at least 3 vertices");
      for (std::size_t i = 0; i < face.outline.size(); ++i) {
        const Eigen::Vector2d a = face.outline[i], b = face.outline[(i + 1) % face.outline.size()],
                              c = face.outline[(i + 2) % face.outline.size()];
        const Eigen::Vector2d e1 = b - a, e2 = c - b;
        f.Require(e1.x() * e2.y() - e1.y() * e2.x() > 0.0, "polygon",
                  "must be convex and counter-clockwise in (u, v)");
      }
    } else {
      const std::vector<double> ur = f.Get<std::vector<double>>("u_range");
      const std::vector<double> vr = f.Get<std::vector<double>>("v_range");
      f.Require(ur.size() == 2 && ur[0] < ur[1], "u_range", "must be [min, max] with min < max");
      f.Require(vr.size() == 2 && vr[0] < vr[1], "v_range", "must be [min, max] with min < max");
      face.u_range = {ur[0], ur[1]};
      face.v_range = {vr[0], vr[1]};
      face.outline = {{ur[0], vr[0]}, {ur[1], vr[0]}, {ur[1], vr[1]}, {ur[0], vr[1]}};
    }
    f.Require(layout.FindFace(face.name) == nullptr, "name",
              fmt::format("face '{}' is defined twice", face.name));
    f.Finish();
    layout.faces.push_back(face);
  }

  std::set<int> ids;
  for (const vfg::ConfigNode& t : root.Children("tags")) {
    TagPlacement tag;
    tag.id = t.Get<int>("id");
    t.Require(tag.id >= 0 && tag.id < 587, "id", "tag36h11 ids are 0..586");
    t.Require(ids.insert(tag.id).second, "id", fmt::format("tag id {} is used twice", tag.id));
    tag.face = t.Get<std::string>("face");
    const ObjectFace* face = layout.FindFace(tag.face);
    t.Require(face != nullptr, "face", fmt::format("no face named '{}'", tag.face));
    tag.size_m = t.Get<double>("size");
    t.Require(tag.size_m > 0.0 && tag.size_m < 1.0, "size", "must be in (0, 1) m");
    const std::vector<double> p = t.Get<std::vector<double>>("position");
    t.Require(p.size() == 2, "position", "must be [u, v] on the face");
    tag.position = {p[0], p[1]};
    tag.rotation_rad = t.Get<double>("rotation_deg", 0.0) * M_PI / 180.0;
    t.Finish();
    tag.X_OT = TagPose(*face, tag, layout.surface_offset_m);
    // The tag with its white quiet zone (1/8 of the black edge on each side) must fit the face.
    const double half = 0.5 * tag.size_m * 10.0 / 8.0;
    for (const Eigen::Vector3d& corner :
         {Eigen::Vector3d(-half, -half, 0), Eigen::Vector3d(half, -half, 0),
          Eigen::Vector3d(half, half, 0), Eigen::Vector3d(-half, half, 0)}) {
      const Eigen::Vector3d d = tag.X_OT * corner - face->origin;
      t.Require(face->Contains(Eigen::Vector2d(d.dot(face->u_axis), d.dot(face->v_axis()))),
                "position",
                fmt::format("tag {} (with its white border) does not fit on face '{}'", tag.id,
                            tag.face));
    }
    layout.tags.push_back(tag);
  }
  root.Require(!layout.tags.empty(), "tags", "at least one tag is needed");
  root.Finish();
  return layout;
}

}  // namespace vfg::cam
