#include "sim/soft_contact.h"

#include <algorithm>
#include <cmath>

namespace vfg::sim {

double ContactDamping(const ContactParams& p, double radius, double dr) {
  if (dr <= 0.0) return 0.0;
  switch (p.damping_law) {
    case ContactDampingLaw::kArea:
      return p.damping_c * M_PI * std::max(0.0, 2.0 * radius * dr - dr * dr);
    case ContactDampingLaw::kPrinted:
      return p.damping_c * M_PI * std::max(0.0, radius * radius - dr * dr);
    case ContactDampingLaw::kNone:
      return 0.0;
  }
  return 0.0;
}

double ContactNormalForce(const ContactParams& p, double radius, double dr, double dr_dot) {
  if (dr <= 0.0) return 0.0;
  return std::max(0.0, p.stiffness_k * dr * dr + ContactDamping(p, radius, dr) * dr_dot);
}

double ContactElasticEnergy(const ContactParams& p, double dr) {
  return dr > 0.0 ? p.stiffness_k * dr * dr * dr / 3.0 : 0.0;
}

double ContactPatchRadius(double radius, double dr) {
  return dr > 0.0 ? std::sqrt(std::max(0.0, 2.0 * radius * dr - dr * dr)) : 0.0;
}

}  // namespace vfg::sim
