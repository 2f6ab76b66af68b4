#include "rheology/friction_laws/generalized.h"

#include <cmath>
#include <limits>

namespace granflow::rheology
{
namespace
{
// x^e / x with the limit at x = 0 made explicit; d/dx of x^e is e * power_over_x(x, e).
double power_over_x(const double x, const double e)
{
  if (x > 0.0)
    return std::pow(x, e) / x;
  if (e > 1.0)
    return 0.0;
  if (e == 1.0)
    return 1.0;
  return std::numeric_limits<double>::infinity();
}
} // namespace



GeneralizedFriction::GeneralizedFriction(const FrictionCoefficients &coefficients,
                                         const FactorSwitches       &switches)
    : c(coefficients)
    , on(switches)
{
}



FrictionResult GeneralizedFriction::evaluate(const DimensionlessNumbers &n) const
{
  FrictionResult r;

  double dmuI_dI = 0.0;
  if (on.inertial)
  {
    const double denominator = n.I + c.I_o;
    r.mu_I                   = c.mu_o + (c.mu_inf - c.mu_o) * n.I / denominator; // Eq. 2.14
    dmuI_dI                  = (c.mu_inf - c.mu_o) * c.I_o / (denominator * denominator);
  }
  else
    r.mu_I = c.mu_o;

  double dfq_dI = 0.0;
  if (on.creep)
  {
    const double x = std::pow(n.I / c.I_star, c.alpha1);
    r.f_q          = -std::expm1(-x); // Eq. 2.17; expm1 keeps precision for I << I*
    dfq_dI         = std::exp(-x) * c.alpha1 * power_over_x(n.I / c.I_star, c.alpha1) / c.I_star;
  }

  double dfp_dpstar = 0.0;
  if (on.softness)
  {
    const double x = n.p_star / c.p_o_star;
    r.f_p          = 1.0 - std::pow(x, c.beta); // Eq. 2.12
    dfp_dpstar     = -c.beta * power_over_x(x, c.beta) / c.p_o_star;
  }

  double dfg_dpgstar = 0.0;
  if (on.surface)
  {
    const double e = std::exp(-n.pg_star / c.p_go_star);
    r.f_g          = 1.0 - c.a_prime * e; // Eq. 2.16
    dfg_dpgstar    = c.a_prime * e / c.p_go_star;
  }

  double dfc_dBo = 0.0;
  if (on.cohesion)
  {
    r.f_c   = 1.0 + c.a * n.Bo; // Eq. 2.21
    dfc_dBo = c.a;
  }

  // Eq. 2.22: mu = mu_I f_g f_q f_c f_p
  r.mu                = r.mu_I * r.f_q * r.f_p * r.f_g * r.f_c;
  const double rest_I = r.f_p * r.f_g * r.f_c;
  r.dmu_dI            = (dmuI_dI * r.f_q + r.mu_I * dfq_dI) * rest_I;
  r.dmu_dp_star       = r.mu_I * r.f_q * dfp_dpstar * r.f_g * r.f_c;
  r.dmu_dpg_star      = r.mu_I * r.f_q * r.f_p * dfg_dpgstar * r.f_c;
  r.dmu_dBo           = r.mu_I * r.f_q * r.f_p * r.f_g * dfc_dBo;
  return r;
}



FrictionLawEntry friction_laws::generalized_entry()
{
  return {"generalized",
          "Eq. 2.22: mu_I f_q f_p f_g f_c, each factor switchable in 'Friction'",
          [](const FrictionCoefficients &c, const FactorSwitches &s)
          { return std::make_unique<GeneralizedFriction>(c, s); }};
}
} // namespace granflow::rheology
