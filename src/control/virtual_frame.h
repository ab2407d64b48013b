#pragma once
// The virtual frame that replaces the object while its pose is unknown (paper section 4.2,
// Fig. 3 not recovered; src/model/README.md, "The controller and the virtual frame", gives the
// two options implemented here).
//
// Origin: x_c = (1/N) sum_i x_0i (eq. 13).
// Option A (positions only, Tahara/Wimbock style):
//   r_x = (x_02 - x_03)/|.|,  r_y = ((x_03 - x_01) x (x_02 - x_01))/|.|,  r_z = r_x x r_y
// Option B (positions and fingertip attitudes, the paper's wording):
//   R_vir(t) = Proj_SO3( (1/N) sum_i R_0i(t) R_0i(t_s)^T ) R_vir(t_s)
//   i.e. the frame turns with the mean rotation of the fingertips since the switching instant t_s
//   (closed form: no integration drift). It starts either as option A (kFingertipAttitudes) or
//   as the last measured object attitude (kFingertipAttitudesFromObject):
//   then eq. 20 gives R_d,vir = R_d and the attitude torque does not jump at the switch.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/enum_names.h"
#include "model/kinematics.h"

namespace vfg::control {

enum class VirtualFrameKind {
  kFingertipPositions,            ///< option A
  kFingertipAttitudes,            ///< option B, starting as option A
  kFingertipAttitudesFromObject,  ///< option B, starting as the last measured attitude
};

/// "positions" (A) | "attitudes" (B) | "attitudes_from_object" (B anchored at the measurement).
inline constexpr EnumTable<VirtualFrameKind, 3> kVirtualFrameKindNames = {
    {{VirtualFrameKind::kFingertipPositions, "positions"},
     {VirtualFrameKind::kFingertipAttitudes, "attitudes"},
     {VirtualFrameKind::kFingertipAttitudesFromObject, "attitudes_from_object"}}};
constexpr const auto& NamesOf(VirtualFrameKind) { return kVirtualFrameKindNames; }

/// Option A attitude from the first three fingertip centres (thumb, finger 2, finger 3).
Eigen::Matrix3d VirtualAttitudeFromPositions(const model::KinematicsData& kin);

/// What option B remembers from the switching instant.
struct VirtualFrameAnchor {
  Eigen::Matrix3d R_vir = Eigen::Matrix3d::Identity();  ///< R_vir at t_s (option A)
  std::vector<Eigen::Matrix3d> R_tip;                   ///< fingertip attitudes R_0i at t_s
};

/// Anchor for option B taken now.
VirtualFrameAnchor AnchorVirtualFrame(const model::KinematicsData& kin);
/// The anchor taken at the loss of the pose: as above, starting at the last measured attitude
/// R_last for kFingertipAttitudesFromObject.
VirtualFrameAnchor AnchorAtLoss(VirtualFrameKind kind, const model::KinematicsData& kin,
                                const Eigen::Matrix3d& R_last);

/// The virtual frame's attitude now.
Eigen::Matrix3d VirtualAttitude(VirtualFrameKind kind, const model::KinematicsData& kin,
                                const VirtualFrameAnchor& anchor);

/// The fingertip frames at one instant (what pose propagation remembers).
struct FingertipSnapshot {
  std::vector<Eigen::Isometry3d> X_WT;
};

/// How the virtual frame moved from `then` to `now`: its origin's displacement and its rotation
/// (option A: the change of the position-only frame; option B: the mean fingertip rotation).
/// Used to carry a camera measurement from its capture time to the present.
void VirtualFrameMotion(VirtualFrameKind kind, const FingertipSnapshot& then,
                        const std::vector<Eigen::Isometry3d>& now, Eigen::Vector3d* displacement,
                        Eigen::Matrix3d* rotation);

}  // namespace vfg::control
