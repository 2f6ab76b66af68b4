#pragma once

#include "dem_calibration/dem/contact_laws/contact_law.h"

namespace granflow::dem
{
/** @brief Tangential law of frictionless contacts (k_t = 0): no tangential force, no torque. */
class Frictionless
{
public:
  static constexpr const char *name   = "frictionless";
  static constexpr bool        active = false;
  static bool selected_by(const ContactParameters &c) { return !(c.tangential_stiffness > 0); }

  Frictionless(const ContactParameters &, double) {}
  V3     force(V3 &, const V3 &, const V3 &, double) const { return {}; }
  double energy(const V3 &) const { return 0; }
};
} // namespace granflow::dem
