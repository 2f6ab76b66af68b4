#include "rheology/friction_laws/constant.h"

namespace granflow::rheology
{
ConstantFriction::ConstantFriction(const double mu_o_)
    : mu_o(mu_o_)
{
}



FrictionResult ConstantFriction::evaluate(const DimensionlessNumbers &) const
{
  FrictionResult r;
  r.mu   = mu_o;
  r.mu_I = mu_o;
  return r;
}



FrictionLawEntry friction_laws::constant_entry()
{
  return {"constant",
          "mu = mu_o, rate independent",
          [](const FrictionCoefficients &c, const FactorSwitches &)
          { return std::make_unique<ConstantFriction>(c.mu_o); }};
}
} // namespace granflow::rheology
