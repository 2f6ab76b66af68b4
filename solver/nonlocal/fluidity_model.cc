#include "solver/nonlocal/fluidity_model.h"

#include "core/input_error.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace granflow::solver::nonlocal
{
FluidityModel::FluidityModel(const rheology::RheologyParameters &rheology,
                             const FluidityFloors               &floors)
    : mat(rheology.material)
    , law(rheology.create_friction_law())
    , A(rheology.nonlocal.A)
    , fl(floors)
    , constant_local_part(rheology.nonlocal.local_law != "generalized")
{
  if (!rheology.is_nonlocal())
    throw InputError("The nonlocal fluidity solver needs 'Rheology/Model' = nonlocal (got '" +
                     rheology.model + "').");
  if (!(A > 0.0))
    throw InputError("Parameter 'Rheology/Nonlocal/A' must be > 0.");
  if (constant_local_part)
  {
    const auto &n = rheology.nonlocal;
    constant_part = {n.mu_s, (n.mu_2 - n.mu_s) / n.I_0};
  }
  else
  {
    // The slope at I = 0 is (mu_inf - mu_o)/I_o f_p f_g f_c; without the inertial factor there
    // is none and g_loc would be undefined.
    if (!rheology.switches.inertial || !(rheology.friction.mu_inf > rheology.friction.mu_o))
      throw InputError("The nonlocal model with 'Local law' = generalized needs the inertial "
                       "correction ('Rheology/Friction/Inertial correction' = true) and mu_inf > "
                       "mu_o: b = (mu_inf - mu_o)/I_o must be > 0.");
  }
}



LocalPart FluidityModel::local_part(const double p) const
{
  if (constant_local_part)
    return constant_part;
  // I -> 0 limit of mu_I f_p f_g f_c at the local p*, p_g*, Bo, and its slope in I there.
  auto numbers = rheology::dimensionless_numbers(mat, 0.0, std::max(p, fl.pressure)).value;
  numbers.I    = 0.0;
  const auto r = law->evaluate(numbers);
  return {r.mu, r.dmu_dI};
}



FluidityPoint FluidityModel::evaluate(const double gdot, const double g, const double p) const
{
  FluidityPoint x;
  x.p_eff = std::max(p, fl.pressure);
  // Smooth max(g, g_min): (g + sqrt(g^2 + 4 g_min^2)) / 2, equal to g_min at g = 0.
  const double root = std::sqrt(g * g + 4.0 * fl.fluidity * fl.fluidity);
  // (for g < 0 in the cancellation-free form 2 g_min^2 / (root - g))
  x.g_eff    = g >= 0.0 ? 0.5 * (g + root) : 2.0 * fl.fluidity * fl.fluidity / (root - g);
  x.dgeff_dg = 0.5 * (1.0 + g / root);
  // Flow rule gdot = g mu, i.e. mu = gdot / g, with |.| smoothed: gdot_reg = sqrt(gdot^2 +
  // (mu_min g)^2 + gdot_0^2), so mu >= mu_min. The kink of |G| at G = 0 would otherwise sit
  // in the creeping static zone (where gdot ~ g mu is tiny) and stall Newton.
  const double mm = fl.minimum_friction * x.g_eff;
  x.gdot_reg      = std::sqrt(gdot * gdot + mm * mm + fl.strain_rate * fl.strain_rate);
  x.eta           = x.p_eff / (2.0 * x.g_eff); // s = 2 eta D with gdot = g mu: tau = mu p
  x.mu            = x.gdot_reg / x.g_eff;
  // d mu / d g_eff = (mm^2 / g_eff - gdot_reg^2 / g_eff) / (gdot_reg g_eff)
  x.dmu_dg = (mm * mm - x.gdot_reg * x.gdot_reg) / (x.gdot_reg * x.g_eff * x.g_eff) * x.dgeff_dg;
  x.dmu_dgdot2 = 0.5 / (x.gdot_reg * x.g_eff); // d gdot_reg / d (gdot^2) = 1/(2 gdot_reg)

  const LocalPart lp = local_part(x.p_eff);
  x.mu_s             = lp.mu_s;
  x.b                = lp.b;
  const double diff  = x.mu - x.mu_s;
  x.delta            = std::sqrt(diff * diff + fl.friction * fl.friction);
  const double d     = mat.particle_diameter;
  const double k     = 1.0 / (A * A * d * d); // 1/xi^2 = delta k
  x.xi               = A * d / std::sqrt(x.delta);

  // g_loc = c (mu - mu_s)_+ / (b mu), the positive part smoothed with the same floor,
  // (diff + delta)/2, so that the Newton iteration sees no kink at mu = mu_s.
  const double c        = std::sqrt(x.p_eff / (mat.particle_density * d * d));
  const double positive = 0.5 * (diff + x.delta);
  const double dpos_dmu = 0.5 * (1.0 + diff / x.delta);
  x.g_loc               = c * positive / (x.b * x.mu);
  const double dgl_dmu  = c * (dpos_dmu / x.mu - positive / (x.mu * x.mu)) / x.b;
  // xi^2 lap g = g - g_loc  <=>  lap g = F with F = (g - g_loc) delta / (A d)^2.
  x.reaction   = (g - x.g_loc) * x.delta * k;
  x.dF_dg      = x.delta * k;
  x.dF_dmu_loc = -k * dgl_dmu * x.delta;
  x.dF_dmu     = x.dF_dmu_loc + k * (g - x.g_loc) * diff / x.delta;
  return x;
}



double FluidityModel::local_fluidity_of_rate(const double gdot, const double p) const
{
  const double    p_eff = std::max(p, fl.pressure);
  const LocalPart lp    = local_part(p_eff);
  const double    I     = rheology::dimensionless_numbers(mat, gdot, p_eff).value.I;
  // Inverse of g_loc at the linearized local law mu = mu_s + b I: g = gdot / mu.
  return std::max(gdot / (lp.mu_s + lp.b * I), fl.fluidity);
}
} // namespace granflow::solver::nonlocal
