#pragma once

#include "rheology/friction_law_registry.h"

namespace granflow::rheology
{
/**
 * @brief The generalized local rheology mu = mu_I f_q f_p f_g f_c (Eq. 2.22), each factor
 * switchable.
 */
class GeneralizedFriction : public FrictionLaw
{
public:
  GeneralizedFriction(const FrictionCoefficients &coefficients, const FactorSwitches &switches);
  FrictionResult evaluate(const DimensionlessNumbers &numbers) const override;
  std::string    name() const override { return "generalized"; }

protected:
  double cohesion_slope() const override { return on.cohesion ? c.a : 0.0; }

private:
  FrictionCoefficients c;
  FactorSwitches       on;
};



namespace friction_laws
{
/** @brief Registry entry of GeneralizedFriction ("generalized"). */
FrictionLawEntry generalized_entry();
} // namespace friction_laws
} // namespace granflow::rheology
