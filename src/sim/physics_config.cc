#include "sim/physics_config.h"

#include "core/time.h"

namespace vfg::sim {

void PhysicsConfig::Check(FieldChecker& c) const {
  c.Require(IsWholeMicroseconds(dt_s), "dt_s", "must be a whole number of microseconds");
}

}  // namespace vfg::sim
