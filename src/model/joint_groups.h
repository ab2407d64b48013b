#pragma once
// The paper's joint groups in joint order (q_a1..q_a5, q_11..q_15, q_21..q_24, q_31..q_34): the
// one place that says which joints are the arm's, the thumb's and each finger's. Scenarios give
// initial angles (`q_<group>`) and the controller's damping (`damping: {<group>: ...}`) per group.

#include <array>
#include <string>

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

}  // namespace vfg::model
