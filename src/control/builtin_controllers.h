#pragma once
// The built-in controllers, one file each, registered in controller_registry.cc.
//
// While the object's pose is unavailable:
//   paper       latch x_d,vir = x_c + (x_d - x), R_d,vir = R_vir R^T R_d from the last valid
//               measurement (eqs. 18, 20) and drive the virtual frame (eqs. 16, 17, 19)
//   hold_last   keep using the last valid measurement in eqs. 14-15
//   grasp_only  u_s alone
//   oracle      never unavailable: the simulation's true pose (hold_last should it ever lapse)
// Before the first measurement arrives, every one of them applies u_s alone.

#include "control/controller_entry.h"

namespace vfg::control {

ControllerEntry PaperControllerEntry();
ControllerEntry HoldLastControllerEntry();
ControllerEntry GraspOnlyControllerEntry();
ControllerEntry OracleControllerEntry();

}  // namespace vfg::control
