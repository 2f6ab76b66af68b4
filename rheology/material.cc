#include "rheology/material.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace granflow::rheology
{
double Material::max_capillary_force() const
{
  // Eq. 4.12: f_max = pi d sigma cos(theta) (= 2 pi r_eff sigma cos(theta) for equal spheres)
  return M_PI * particle_diameter * surface_tension * std::cos(contact_angle);
}



DimensionlessNumbersWithDerivatives
dimensionless_numbers(const Material &material, const double gdot, const double pressure)
{
  if (!std::isfinite(gdot) || gdot < 0.0)
  {
    std::ostringstream msg;
    msg << "strain rate gdot = " << gdot << " 1/s is invalid: it must be finite and >= 0.";
    throw std::invalid_argument(msg.str());
  }
  if (!std::isfinite(pressure) || pressure <= 0.0)
  {
    std::ostringstream msg;
    msg << "pressure p = " << pressure
        << " Pa is invalid for the dimensionless numbers: it must be finite and > 0.";
    throw std::invalid_argument(msg.str());
  }
  const double d     = material.particle_diameter;
  const double rho   = material.particle_density;
  const double f_max = material.max_capillary_force();

  DimensionlessNumbersWithDerivatives n;
  const double inv_time = d * std::sqrt(rho / pressure); // d / sqrt(p / rho): t_p (Eq. 2.10)
  n.value.I             = gdot * inv_time;               // Eq. 2.13
  n.dI_dgdot            = inv_time;
  n.dI_dp               = -0.5 * n.value.I / pressure;
  n.value.p_star        = pressure * d / material.contact_stiffness; // Eq. 2.11
  n.dpstar_dp           = d / material.contact_stiffness;
  n.value.pg_star       = pressure / (rho * d * material.gravity); // Eq. 2.15
  n.dpgstar_dp          = 1.0 / (rho * d * material.gravity);
  n.value.Bo            = f_max / (pressure * d * d); // Eq. 2.18
  n.dBo_dp              = -n.value.Bo / pressure;
  return n;
}
} // namespace granflow::rheology
