#include "rheology/friction_law_interface.h"

namespace granflow::rheology
{
double FrictionLaw::cohesion(const DimensionlessNumbers &numbers, const Material &material) const
{
  const double slope = cohesion_slope();
  if (slope == 0.0)
    return 0.0;
  const FrictionResult r      = evaluate(numbers);
  const double         mu_dry = r.mu / r.f_c;
  const double         d      = material.particle_diameter;
  // tau = mu_dry (1 + a Bo) p = mu_dry p + mu_dry a f_max / d^2   (Eq. 2.21 with Eq. 2.18)
  return mu_dry * slope * material.max_capillary_force() / (d * d);
}

} // namespace granflow::rheology
