#pragma once

#include "rheology/creep_rate_law.h"
#include "rheology/friction_law.h"
#include "rheology/material.h"
#include "rheology/shear_viscosity.h"
#include "rheology/volume_fraction.h"

#include <limits>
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

  std::string          model = "generalized";
  Material             material;
  FrictionCoefficients friction;
  FactorSwitches       switches;
  /** @brief I*_eff = I_star (Omega / Omega_ref)^n (Friction/Creep rate exponent, reference). */
  CreepRateLaw creep_rate_law;
  /**
   * @brief Imposed rotation rate Omega of the run [rad/s] (the ring's 2 pi f), used by the
   * creep rate law only; NaN: not set (an error if the law is active). Not a parameter of the
   * block: the solver sets it from its operating conditions, `granflow rheology` from
   * --rotation-frequency.
   */
  double                     imposed_rotation_rate    = std::numeric_limits<double>::quiet_NaN();
  VolumeFractionModel        volume_fraction_model    = VolumeFractionModel::constant;
  double                     constant_volume_fraction = 0.6;
  VolumeFractionCoefficients volume_fraction_coefficients;
  Regularization             regularization;

  /**
   * @brief Nonlocal granular fluidity (Kamrin & Koval 2012, Henann & Kamrin 2013): used when
   * Model = nonlocal. The local part is either the glass-bead mu(I) of Henann & Kamrin or the
   * generalized law of Eq. 2.22 without the creep factor (whose role the nonlocal term takes).
   */
  struct Nonlocal
  {
    std::string local_law = "mu(I)"; ///< "mu(I)" (mu_s, mu_2, I_0) or "generalized"
    double      mu_s      = 0.3819;  ///< static friction
    double      mu_2      = 0.6435;  ///< limiting friction
    double      I_0       = 0.278;   ///< inertial-number scale; b = (mu_2 - mu_s) / I_0
    double      A         = 0.48;    ///< nonlocal amplitude: xi = A d / sqrt|mu - mu_s|
  } nonlocal;

  /** @brief True if Model selects the nonlocal fluidity model (solved by its own solver). */
  bool is_nonlocal() const { return model == "nonlocal"; }

  /** @brief Declare `subsection Rheology` (entered and left here). */
  static void declare_parameters(dealii::ParameterHandler &prm);

  /** @brief Read `subsection Rheology`; cross-checks throw granflow::InputError. */
  void parse_parameters(dealii::ParameterHandler &prm);

  /**
   * @brief Set imposed_rotation_rate to @p omega [rad/s]. @throws granflow::InputError unless
   * @p omega is a finite number > 0.
   */
  void set_imposed_rotation_rate(double omega);

  /**
   * @brief The friction coefficients the law is built with: `friction` with I_star replaced by
   * I*_eff of the creep rate law at imposed_rotation_rate (exactly `friction` for exponent 0).
   * @throws granflow::InputError for an active law without an imposed rate.
   */
  FrictionCoefficients effective_friction() const;

  /** @brief The local friction law selected by `Model` (for Model = nonlocal: its local part,
   *  the generalized law without creep or mu(I) with mu_s, mu_2, I_0), built from
   *  effective_friction(). */
  std::shared_ptr<const FrictionLaw> create_friction_law() const;

  /** @brief eta_s(gdot, p) with this material, law and regularization. */
  ShearViscosity create_shear_viscosity() const;

  /** @brief phi at @p numbers: the constant or the Eq. 3.4 closure (per the model). */
  double volume_fraction(const DimensionlessNumbers &numbers) const;
};
} // namespace granflow::rheology
