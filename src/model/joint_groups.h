#pragma once
// The paper's joint groups in joint order (q_a1..q_a5, q_11..q_15, q_21..q_24, q_31..q_34): the
// one place that says which joints are the arm's, the thumb's and each finger's. Scenarios give
// initial angles (`q_<group>`) and the controller's damping (`damping: {<group>: ...}`) per group,
// each a field of their structs' field lists (JointGroupFields below).

#include <array>
#include <string>
#include <type_traits>

#include "core/field_list.h"

namespace vfg::model {

struct JointGroup {
  const char* name;  ///< "arm", "thumb", "finger2", "finger3"
  int offset;        ///< first joint of the group in joint order
  int size;          ///< number of joints
};

inline constexpr std::array<JointGroup, 4> kPaperJointGroups = {
    {{"arm", 0, 5}, {"thumb", 5, 5}, {"finger2", 10, 4}, {"finger3", 14, 4}}};

/// Joints in all groups (the paper's 18).
inline constexpr int kPaperJointCount = 18;

/// The arm's group (the joints before the hand).
inline constexpr const JointGroup& kArmGroup = kPaperJointGroups[0];

/// Lists `per_joint` (joint order) to a field visitor (core/field_list.h) as one field per group,
/// named `prefix` + the group's name, each a list of the group's size with `rule` on its entries.
template <class Vector, class Visitor>
void JointGroupFields(Vector& per_joint, const char* prefix, Visitor& v, const FieldRule& rule) {
  for (const JointGroup& g : kPaperJointGroups) {
    auto segment = SegmentOf(per_joint, g.offset, g.size);
    v((std::string(prefix) + g.name).c_str(), segment, rule);
  }
}

/// Per-joint values as a section of one list per group (`damping: {arm: [..5], ...}`); a group
/// not given keeps its values. `Vector` is Eigen::VectorXd or const Eigen::VectorXd.
template <class Vector>
struct JointGroupSection {
  Vector& per_joint;
  FieldRule rule;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    JointGroupFields(s.per_joint, "", v, s.rule);
  }
};
template <class Vector>
JointGroupSection<Vector> GroupSectionOf(Vector& per_joint, const FieldRule& rule) {
  return {per_joint, rule};
}

}  // namespace vfg::model
