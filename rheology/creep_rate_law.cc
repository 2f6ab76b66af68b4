#include "rheology/creep_rate_law.h"

#include "core/input_error.h"

#include <cmath>
#include <sstream>

namespace granflow::rheology
{
double CreepRateLaw::effective_I_star(const double I_star, const double imposed_rate) const
{
  if (!active())
    return I_star;
  if (!(std::isfinite(reference_rate) && reference_rate > 0.0))
  {
    std::ostringstream m;
    m << "Parameter 'Rheology/Friction/Creep reference rate' = " << reference_rate
      << " is out of range: it must be a finite number > 0 [rad/s].";
    throw InputError(m.str());
  }
  if (!(std::isfinite(imposed_rate) && imposed_rate > 0.0))
  {
    std::ostringstream m;
    m << "the creep rate law (Rheology/Friction/Creep rate exponent = " << exponent
      << ") needs the imposed rotation rate Omega of the run, but "
      << (std::isnan(imposed_rate) ? std::string("none was set")
                                   : "it is " + std::to_string(imposed_rate) + " rad/s")
      << ": give a ring cell's rotation frequency (granflow solve: Operating "
         "conditions/Rotation frequency; granflow rheology: --rotation-frequency F), or set the "
         "exponent to 0 for a constant I_star.";
    throw InputError(m.str());
  }
  return I_star * std::pow(imposed_rate / reference_rate, exponent); // Sec. 2.4: I* ~ Omega^n
}



FrictionCoefficients CreepRateLaw::apply(const FrictionCoefficients &coefficients,
                                         const double                imposed_rate) const
{
  FrictionCoefficients c = coefficients;
  c.I_star               = effective_I_star(coefficients.I_star, imposed_rate);
  return c;
}
} // namespace granflow::rheology
