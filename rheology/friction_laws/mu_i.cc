#include "rheology/friction_laws/mu_i.h"

namespace granflow::rheology
{
MuIFriction::MuIFriction(const FrictionCoefficients &coefficients)
    : c(coefficients)
{
}



FrictionResult MuIFriction::evaluate(const DimensionlessNumbers &n) const
{
  FrictionResult r;
  const double   denominator = n.I + c.I_o;
  // Eq. 2.14 written as mu_o + (mu_inf - mu_o) I / (I + I_o): finite at I = 0
  r.mu_I   = c.mu_o + (c.mu_inf - c.mu_o) * n.I / denominator;
  r.mu     = r.mu_I;
  r.dmu_dI = (c.mu_inf - c.mu_o) * c.I_o / (denominator * denominator);
  return r;
}



FrictionLawEntry friction_laws::mu_i_entry()
{
  return {"mu(I)",
          "Eq. 2.14 only, Jop et al.",
          [](const FrictionCoefficients &c, const FactorSwitches &)
          { return std::make_unique<MuIFriction>(c); }};
}
} // namespace granflow::rheology
