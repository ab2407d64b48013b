#pragma once
// The shape the built-in controllers share: eqs. 11-15 on the measurement while the pose is
// available, u_s alone before the first measurement, and a strategy of their own while the pose
// is unavailable (WhileUnavailable). A new fallback strategy overrides that one function.

#include "control/controller.h"

namespace vfg::control {

class FallbackController : public Controller {
 public:
  explicit FallbackController(const ControllerContext& context) : context_(context) {}
  ControlOutput Compute(const ControlInput& in, ControllerState* state) const final;

 protected:
  /// Sets state->mode and `target` (goals preset to x_d, R_d) while the pose is unavailable and a
  /// valid measurement has been seen (state->last). state->mode still holds the previous mode.
  virtual void WhileUnavailable(const ControlInput& in, const Eigen::Vector3d& x_c,
                                ControllerState* state, ControlTarget* target) const = 0;
  const ControllerContext& context() const { return context_; }

 private:
  ControllerContext context_;
};

/// Drives nothing but the grasp: mode grasp_only, target = goal.
void GraspOnlyTarget(const ControllerContext& context, ControllerState* state,
                     ControlTarget* target);

}  // namespace vfg::control
