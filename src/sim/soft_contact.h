#pragma once
// The soft hemispherical fingertip's contact law (Arimoto type; src/model/README.md, "Contact"):
//
//   f = k dr^2 + xi(dr) dr',  f >= 0,   dr = maximum deformation of the tip (> 0 in contact)
//   xi(dr) = c pi (2 r dr - dr^2)     "area" law: c times the contact-disc area (default)
//   xi(dr) = c pi (r^2 - dr^2)        "printed" law: Table 1 as extracted
//
// The tangential behaviour (rolling without slip, resistance to spin) is enforced by constraints
// in the simulation; its limits come from the normal force computed here.

#include <string>

#include "core/enum_names.h"
#include "core/field_list.h"

namespace vfg::sim {

/// How the damping coefficient depends on the deformation.
enum class ContactDampingLaw { kArea, kPrinted, kNone };

/// Parameters of the fingertip-object contact.
struct ContactParams {
  double stiffness_k = 1.0e5;  ///< k [N/m^2]
  ContactDampingLaw damping_law = ContactDampingLaw::kArea;
  double damping_c = 1.0;  ///< c [N s/m^4]
  /// Coulomb bound on the tangential (rolling, no-slip) force: each of the two tangential rows is
  /// limited to mu f / sqrt(2) (the box inside the cone |f_t| <= mu f). The paper assumes no slip;
  /// summary.json's slip_steps counts the steps in which a bound was reached.
  double friction_mu = 2.0;
  /// Torsional capacity per newton of normal force [m]: |tau_n| <= spin_mu f (area contact).
  double spin_mu_m = 0.05;
  /// Rolling resistance per newton [m]: |tau_t| <= rolling_mu f. 0 = free rolling (the paper).
  double rolling_mu_m = 0.0;

  /// The field list (core/field_list.h): the scenario's `contact:` keys.
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("stiffness_k", s.stiffness_k, Above(0, "N/m^2"));
    v("damping_law", s.damping_law);
    v("damping_c", s.damping_c, AtLeast(0));
    v("friction_mu", s.friction_mu, Above(0).Note("rolling needs friction"));
    v("spin_mu_m", s.spin_mu_m, AtLeast(0, "m"));
    v("rolling_mu_m", s.rolling_mu_m, AtLeast(0, "m"));
  }
};

/// Damping coefficient xi(dr) [N s/m] for a tip of radius r [m] and deformation dr [m].
double ContactDamping(const ContactParams& p, double radius, double dr);

/// Normal force [N] for deformation dr [m] and deformation rate dr_dot [m/s]; 0 out of contact.
double ContactNormalForce(const ContactParams& p, double radius, double dr, double dr_dot);

/// Elastic potential k dr^3 / 3 [J] (0 out of contact).
double ContactElasticEnergy(const ContactParams& p, double dr);

/// Radius of the contact disc sqrt(2 r dr - dr^2) [m].
double ContactPatchRadius(double radius, double dr);

/// "area" | "printed" | "none".
inline constexpr EnumTable<ContactDampingLaw, 3> kContactDampingLawNames = {
    {{ContactDampingLaw::kArea, "area"},
     {ContactDampingLaw::kPrinted, "printed"},
     {ContactDampingLaw::kNone, "none"}}};
constexpr const auto& NamesOf(ContactDampingLaw) { return kContactDampingLawNames; }

}  // namespace vfg::sim
