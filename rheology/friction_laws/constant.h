#pragma once

#include "rheology/friction_law_registry.h"

namespace granflow::rheology
{
/**
 * @brief Rate-independent friction mu = mu_o (all corrections off).
 */
class ConstantFriction : public FrictionLaw
{
public:
  explicit ConstantFriction(double mu_o);
  FrictionResult evaluate(const DimensionlessNumbers &numbers) const override;
  std::string    name() const override { return "constant"; }

private:
  double mu_o;
};



namespace friction_laws
{
/** @brief Registry entry of ConstantFriction ("constant"). */
FrictionLawEntry constant_entry();
} // namespace friction_laws
} // namespace granflow::rheology
