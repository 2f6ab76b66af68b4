#pragma once

#include "rheology/friction_law_registry.h"

namespace granflow::rheology
{
/**
 * @brief The mu(I) law of Jop, Forterre & Pouliquen: mu = mu_I(I) (Eq. 2.14), no corrections.
 */
class MuIFriction : public FrictionLaw
{
public:
  explicit MuIFriction(const FrictionCoefficients &coefficients);
  FrictionResult evaluate(const DimensionlessNumbers &numbers) const override;
  std::string    name() const override { return "mu(I)"; }

private:
  FrictionCoefficients c;
};



namespace friction_laws
{
/** @brief Registry entry of MuIFriction ("mu(I)"). */
FrictionLawEntry mu_i_entry();
} // namespace friction_laws
} // namespace granflow::rheology
