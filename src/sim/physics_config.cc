#include "sim/physics_config.h"

#include "core/time.h"

namespace vfg::sim {

void PhysicsConfig::Check(FieldChecker& c) const {
  c.Require(IsWholeMicroseconds(dt_s), "dt_s", "must be a whole number of microseconds");
}

PhysicsConfig ParsePhysicsConfig(const vfg::ConfigNode* physics, const vfg::ConfigNode* contact) {
  PhysicsConfig c;
  if (physics) ReadFields(*physics, c);
  if (contact) ReadFields(*contact, c.contact);
  return c;
}

}  // namespace vfg::sim
