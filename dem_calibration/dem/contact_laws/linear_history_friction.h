#pragma once

#include "dem_calibration/dem/contact_laws/contact_law.h"

#include <algorithm>

namespace granflow::dem
{
/**
 * @brief Tangential law: linear history spring xi with stiffness k_t and damping gamma_t,
 * f_t = -k_t xi - gamma_t v_t, limited by Coulomb sliding |f_t| <= mu_p max(f_n, 0); on sliding
 * the spring is reset to the length that gives the limit force (as LAMMPS gran/hooke/history).
 * Selected when k_t > 0.
 */
class LinearHistoryFriction
{
public:
  static constexpr const char *name   = "linear history friction";
  static constexpr bool        active = true;
  static bool selected_by(const ContactParameters &c) { return c.tangential_stiffness > 0; }

  LinearHistoryFriction(const ContactParameters &c, const double time_step)
      : stiffness(c.tangential_stiffness)
      , damping(c.tangential_damping)
      , friction(c.sliding_friction)
      , inverse_stiffness(c.tangential_stiffness > 0 ? 1 / c.tangential_stiffness : 0)
      , dt(time_step)
  {
  }
  V3 force(V3 &spring, const V3 &n, const V3 &vt, const double fn) const
  {
    V3 xi = spring;
    xi -= dot(xi, n) * n; // keep the spring in the tangent plane
    xi += dt * vt;
    const V3     ft    = (-stiffness) * xi - damping * vt;
    const double limit = friction * std::max(fn, 0.0);
    const double ft2   = dot(ft, ft);
    // Coulomb sliding, written as selects so that a loop over pairs vectorises (ft2 > 0 when
    // sliding; the scale 1 of a sticking contact is exact)
    const bool   sliding = ft2 > limit * limit;
    const double scale   = sliding ? limit / std::sqrt(ft2) : 1.0;
    const V3     f       = scale * ft;
    const V3     slipped = (-inverse_stiffness) * (f + damping * vt);
    spring = {sliding ? slipped.x : xi.x, sliding ? slipped.y : xi.y, sliding ? slipped.z : xi.z};
    return f;
  }
  double energy(const V3 &spring) const { return 0.5 * stiffness * dot(spring, spring); }

private:
  double stiffness, damping, friction, inverse_stiffness, dt;
};
} // namespace granflow::dem
