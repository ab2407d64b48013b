#include "model/hand_arm_model.h"

#include <fmt/format.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "core/error.h"
#include "model/urdf_util.h"

namespace vfg::model {

int HandArmModel::JointIndex(const std::string& name) const {
  for (int i = 0; i < num_dofs(); ++i)
    if (joints[i].name == name) return i;
  return -1;
}

int HandArmModel::BodyIndex(const std::string& name) const {
  for (const auto& [link, body] : link_to_body)
    if (link == name) return body;
  return -2;
}

namespace {

// Where a URDF link ended up: which body (-1 = base) and its frame in that body's frame.
struct LinkPlacement {
  int body = -1;
  Eigen::Isometry3d X_BL = Eigen::Isometry3d::Identity();
};

}  // namespace

HandArmModel LoadHandArmUrdf(const std::filesystem::path& urdf_file,
                             const std::vector<std::string>& joint_order,
                             const std::vector<std::string>& fingertip_links) {
  const std::string file = urdf_file.string();
  const auto fail = [&](const std::string& why) -> void {
    throw vfg::Error(fmt::format("{}: {}", file, why));
  };
  const urdf::ModelInterfaceSharedPtr urdf = ParseUrdfFile(urdf_file);

  HandArmModel model;
  model.name = urdf->getName();
  model.urdf_file = std::filesystem::absolute(urdf_file);

  // Every movable joint must be listed exactly once in joint_order.
  std::map<std::string, int> order;
  for (std::size_t i = 0; i < joint_order.size(); ++i) {
    if (!order.emplace(joint_order[i], static_cast<int>(i)).second)
      fail(fmt::format("joint '{}' appears twice in joint_order", joint_order[i]));
  }
  for (const auto& [name, joint] : urdf->joints_) {
    if (joint->type == urdf::Joint::FIXED) continue;
    if (joint->type != urdf::Joint::REVOLUTE && joint->type != urdf::Joint::CONTINUOUS)
      fail(fmt::format("joint '{}': only revolute, continuous and fixed joints are supported",
                       name));
    if (!order.count(name)) fail(fmt::format("movable joint '{}' is not in joint_order", name));
  }
  for (const auto& [name, index] : order) {
    const auto it = urdf->joints_.find(name);
    if (it == urdf->joints_.end() || it->second->type == urdf::Joint::FIXED)
      fail(fmt::format("joint_order names '{}', which is not a movable joint of the URDF", name));
  }
  model.joints.resize(joint_order.size());
  model.bodies.resize(joint_order.size());

  // Walk the tree from the root, placing each link in a body (fixed joints merge links).
  std::map<std::string, LinkPlacement> placement;
  const std::function<void(const urdf::LinkConstSharedPtr&, LinkPlacement)> place =
      [&](const urdf::LinkConstSharedPtr& link, LinkPlacement where) {
        placement[link->name] = where;
        for (const urdf::JointSharedPtr& j : link->child_joints) {
          const urdf::LinkConstSharedPtr child = urdf->getLink(j->child_link_name);
          const Eigen::Isometry3d X_LJ = ToIsometry(j->parent_to_joint_origin_transform);
          if (j->type == urdf::Joint::FIXED) {
            place(child, LinkPlacement{where.body, where.X_BL * X_LJ});
            continue;
          }
          const int i = order.at(j->name);
          if (i <= where.body)
            fail(fmt::format("joint_order lists '{}' before its parent joint", j->name));
          Joint& joint = model.joints[i];
          joint.name = j->name;
          joint.parent = where.body;
          joint.X_PJ = where.X_BL * X_LJ;
          const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
          if (axis.norm() < 1e-9) fail(fmt::format("joint '{}' has a zero axis", j->name));
          joint.axis = axis.normalized();
          model.bodies[i].name = child->name;
          place(child, LinkPlacement{i, Eigen::Isometry3d::Identity()});
        }
      };
  const urdf::LinkConstSharedPtr root = urdf->getRoot();
  place(root, LinkPlacement{});
  model.base.name = root->name;

  // Mass properties and visuals of every link, gathered into their bodies.
  for (const auto& [name, where] : placement) {
    const urdf::LinkConstSharedPtr link = urdf->getLink(name);
    Body& body = where.body < 0 ? model.base : model.bodies[where.body];
    model.link_to_body.emplace_back(name, where.body);
    if (link->inertial && link->inertial->mass > 0.0) {
      const bool is_body_link =
          (where.body >= 0 && body.name == name) || (where.body < 0 && name == root->name);
      if (!is_body_link)
        fail(
            fmt::format("link '{}' hangs from a fixed joint and has mass: merging masses is not "
                        "supported; move its inertial into '{}'",
                        name, body.name));
      const MassProperties mp = ReadDiagonalInertial(*link, file);
      body.mass = mp.mass;
      body.com_B = mp.com;
      body.inertia_diag = mp.inertia_diag;
    }
    for (const urdf::VisualSharedPtr& v : link->visual_array)
      body.visuals.push_back(ReadVisual(*v, urdf_file.parent_path(), where.X_BL, file, name));
    const bool is_tip =
        std::find(fingertip_links.begin(), fingertip_links.end(), name) != fingertip_links.end();
    if (!link->collision_array.empty() && !is_tip)
      fail(
          fmt::format("link '{}' has collision geometry, but only the fingertip spheres collide "
                      "in this model (list it under fingertips or remove it)",
                      name));
  }
  std::sort(model.link_to_body.begin(), model.link_to_body.end());

  // Fingertips: one sphere collision each, rigidly attached to a body.
  for (const std::string& name : fingertip_links) {
    const auto it = placement.find(name);
    if (it == placement.end()) fail(fmt::format("fingertip link '{}' does not exist", name));
    const urdf::LinkConstSharedPtr link = urdf->getLink(name);
    if (link->collision_array.size() != 1 ||
        link->collision_array[0]->geometry->type != urdf::Geometry::SPHERE)
      fail(fmt::format("fingertip link '{}' needs exactly one sphere collision", name));
    if (it->second.body < 0) fail(fmt::format("fingertip link '{}' is fixed to the base", name));
    Fingertip tip;
    tip.link_name = name;
    tip.body = it->second.body;
    tip.radius = std::static_pointer_cast<urdf::Sphere>(link->collision_array[0]->geometry)->radius;
    const Eigen::Isometry3d X_LC = ToIsometry(link->collision_array[0]->origin);
    tip.X_BT = it->second.X_BL;
    tip.X_BT.translation() = it->second.X_BL * X_LC.translation();
    for (int b = tip.body; b >= 0; b = model.joints[b].parent) tip.chain.push_back(b);
    std::reverse(tip.chain.begin(), tip.chain.end());
    model.fingertips.push_back(tip);
  }
  return model;
}

}  // namespace vfg::model
