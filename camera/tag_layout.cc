#include "camera/tag_layout.h"

#include <fmt/format.h>

#include <cmath>
#include <set>

#include "core/config_file_cache.h"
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
  const double rotation_rad = tag.rotation_deg * M_PI / 180.0;
  const double c = std::cos(rotation_rad), s = std::sin(rotation_rad);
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

// True if the tag with its white quiet zone (1/8 of the black edge on each side) fits its face.
bool FitsOnFace(const TagPlacement& tag, const ObjectFace& face) {
  const double half = 0.5 * tag.size_m * 10.0 / 8.0;
  for (const Eigen::Vector3d& corner :
       {Eigen::Vector3d(-half, -half, 0), Eigen::Vector3d(half, -half, 0),
        Eigen::Vector3d(half, half, 0), Eigen::Vector3d(-half, half, 0)}) {
    const Eigen::Vector3d d = tag.X_OT * corner - face.origin;
    if (!face.Contains(Eigen::Vector2d(d.dot(face.u_axis), d.dot(face.v_axis())))) return false;
  }
  return true;
}

bool IsConvexCounterClockwise(const std::vector<FaceVertex>& polygon) {
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const FaceVertex &a = polygon[i], &b = polygon[(i + 1) % polygon.size()],
                     &c = polygon[(i + 2) % polygon.size()];
    const double e1u = b.u - a.u, e1v = b.v - a.v, e2u = c.u - b.u, e2v = c.v - b.v;
    if (e1u * e2v - e1v * e2u <= 0.0) return false;
  }
  return true;
}

// Faces given without an origin are named by their normal: their region in the mesh gives the
// rest (origin and u_axis come together or not at all).
void MarkMeshFaces(const vfg::ConfigNode& root, TagLayout& layout) {
  const std::vector<vfg::ConfigNode> nodes = root.Children("faces");
  for (std::size_t i = 0; i < nodes.size() && i < layout.faces.size(); ++i) {
    nodes[i].Require(nodes[i].Has("origin") == nodes[i].Has("u_axis"),
                     nodes[i].Has("origin") ? "origin" : "u_axis",
                     "give 'origin' and 'u_axis' together, or neither (the face is then named "
                     "by its normal and placed from the mesh)");
    layout.faces[i].from_mesh = !nodes[i].Has("origin");
  }
}

// Reports a checker's findings with keys under `prefix` ("faces[2].").
class PrefixedChecker final : public FieldChecker {
 public:
  PrefixedChecker(FieldChecker& inner, std::string prefix)
      : inner_(inner), prefix_(std::move(prefix)) {}
  void Require(bool condition, std::string_view key, const std::string& reason) override {
    inner_.Require(condition, prefix_ + std::string(key), reason);
  }

 private:
  FieldChecker& inner_;
  std::string prefix_;
};

}  // namespace

void ObjectFace::Check(FieldChecker& c) const {
  c.Require(std::abs(normal.norm() - 1.0) < 1e-6, "normal", "must be a unit vector");
}

void ObjectFace::CheckGeometry(FieldChecker& c) const {
  if (from_mesh) {
    c.Require(!u_range && !v_range && polygon.empty(), "normal",
              "a face named by its normal alone takes its origin, u_axis and outline from the "
              "mesh: give 'origin' and 'u_axis' with 'u_range'/'v_range' or 'polygon', or none");
    return;
  }
  c.Require(std::abs(u_axis.norm() - 1.0) < 1e-6, "u_axis", "must be a unit vector");
  c.Require(std::abs(normal.dot(u_axis)) < 1e-6, "u_axis", "must be orthogonal to the normal");
  if (!polygon.empty()) {
    c.Require(!u_range && !v_range, "polygon", "give either 'polygon' or 'u_range' and 'v_range'");
    c.Require(polygon.size() >= 3, "polygon", "needs at least 3 vertices");
    c.Require(IsConvexCounterClockwise(polygon), "polygon",
              "must be convex and counter-clockwise in (u, v)");
    return;
  }
  for (const auto& [key, range] :
       {std::pair{"u_range", &u_range}, std::pair{"v_range", &v_range}}) {
    c.Require(range->has_value(), key, "a face needs 'u_range' and 'v_range' or 'polygon'");
    if (*range) c.Require((**range)[0] < (**range)[1], key, "must be [min, max] with min < max");
  }
}

void TagLayout::Derive() {
  for (ObjectFace& face : faces) {
    if (face.from_mesh && !face.u_range) continue;  // not resolved yet
    // Files give 8 digits: re-orthonormalise so that derived tag frames are exact rotations.
    face.normal.normalize();
    face.u_axis = (face.u_axis - face.u_axis.dot(face.normal) * face.normal).normalized();
    face.outline.clear();
    for (const FaceVertex& p : face.polygon) face.outline.emplace_back(p.u, p.v);
    if (face.polygon.empty() && face.u_range && face.v_range) {
      const Eigen::Vector2d u = *face.u_range, v = *face.v_range;
      face.outline = {{u[0], v[0]}, {u[1], v[0]}, {u[1], v[1]}, {u[0], v[1]}};
    }
  }
  for (TagPlacement& tag : tags)
    if (const ObjectFace* face = FindFace(tag.face))
      tag.X_OT = TagPose(*face, tag, surface_offset_m);
}

void TagLayout::Check(FieldChecker& c) const {
  c.Require(family == "tag36h11", "family", "only 'tag36h11' is supported");
  std::set<std::string> names;
  for (std::size_t i = 0; i < faces.size(); ++i) {
    c.Require(names.insert(faces[i].name).second, fmt::format("faces[{}].name", i),
              fmt::format("face '{}' is defined twice", faces[i].name));
    PrefixedChecker at_face(c, fmt::format("faces[{}].", i));
    faces[i].CheckGeometry(at_face);
  }
  std::set<int> ids;
  for (std::size_t i = 0; i < tags.size(); ++i) {
    const TagPlacement& tag = tags[i];
    c.Require(ids.insert(tag.id).second, fmt::format("tags[{}].id", i),
              fmt::format("tag id {} is used twice", tag.id));
    const ObjectFace* face = FindFace(tag.face);
    c.Require(face != nullptr, fmt::format("tags[{}].face", i),
              fmt::format("no face named '{}'", tag.face));
    if (face == nullptr || face->unresolved()) continue;
    c.Require(
        FitsOnFace(tag, *face), fmt::format("tags[{}].position", i),
        fmt::format("tag {} (with its white border) does not fit on face '{}'", tag.id, tag.face));
  }
  c.Require(!tags.empty(), "tags", "at least one tag is needed");
}

void TagLayout::Validate() const {
  TagLayout derived = *this;
  derived.Derive();
  ValidateFields(derived, "tag_layout");
}

TagLayout LoadTagLayout(const std::filesystem::path& file) {
  return vfg::ConfigFileCache::Memo<TagLayout>(file, [](const std::filesystem::path& f) {
    const vfg::ConfigNode root = vfg::ConfigNode::LoadFile(f);
    TagLayout layout;
    ReadListedFields(root, layout);
    MarkMeshFaces(root, layout);
    layout.Derive();
    CheckFieldsAt(root, layout);
    root.Finish();
    return layout;
  });
}

}  // namespace vfg::cam
