#pragma once

#include "rheology/friction_law.h"
#include "rheology/material.h"
#include "rheology/shear_viscosity.h"
#include "rheology/volume_fraction.h"

#include <memory>
#include <string>

namespace dealii
{
class ParameterHandler;
}

namespace granflow::rheology
{
/**
 * @brief The `subsection Rheology` block of a parameter file: material, friction law and its
 * switches, volume-fraction model, regularization. The only place of rheology/ that touches
 * deal.II (ParameterHandler binding); `granflow calibrate` writes a block of this shape.
 */
struct RheologyParameters
{
  /** @brief How the volume fraction entering the lithostatic pressure is obtained. */
  enum class VolumeFractionModel
  {
    constant, ///< phi = Constant volume fraction
    closure   ///< phi(I, p*, Bo) of Eq. 3.4
  };

  std::string                model = "generalized";
  Material                   material;
  FrictionCoefficients       friction;
  FactorSwitches             switches;
  VolumeFractionModel        volume_fraction_model    = VolumeFractionModel::constant;
  double                     constant_volume_fraction = 0.6;
  VolumeFractionCoefficients volume_fraction_coefficients;
  Regularization             regularization;

  /** @brief Declare `subsection Rheology` (entered and left here). */
  static void declare_parameters(dealii::ParameterHandler &prm);

  /** @brief Read `subsection Rheology`; cross-checks throw granflow::InputError. */
  void parse_parameters(dealii::ParameterHandler &prm);

  /** @brief The friction law selected by `Model`. */
  std::shared_ptr<const FrictionLaw> create_friction_law() const;

  /** @brief eta_s(gdot, p) with this material, law and regularization. */
  ShearViscosity create_shear_viscosity() const;

  /** @brief phi at @p numbers: the constant or the Eq. 3.4 closure (per the model). */
  double volume_fraction(const DimensionlessNumbers &numbers) const;
};
} // namespace granflow::rheology
