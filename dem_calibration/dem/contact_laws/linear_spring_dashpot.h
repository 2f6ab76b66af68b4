#pragma once

#include "dem_calibration/dem/contact_laws/contact_law.h"

namespace granflow::dem
{
/** @brief Normal law: linear spring and dashpot, f_n = k delta + gamma_o d(delta)/dt (Eq. 4.8). */
class LinearSpringDashpot
{
public:
  static constexpr const char *name = "linear spring dashpot";
  static bool                  selected_by(const ContactParameters &) { return true; }

  LinearSpringDashpot(const ContactParameters &c, double /*time_step*/)
      : stiffness(c.normal_stiffness)
      , damping(c.normal_damping)
  {
  }
  double force(const double delta, const double overlap_rate) const
  {
    return stiffness * delta + damping * overlap_rate;
  }
  double energy(const double delta) const { return 0.5 * stiffness * delta * delta; }

private:
  double stiffness; ///< k (N/m)
  double damping;   ///< gamma_o (kg/s)
};
} // namespace granflow::dem
