#pragma once

#include "rheology/material.h"

#include <memory>
#include <string>
#include <vector>

namespace granflow::rheology
{
/**
 * @brief Coefficients of the generalized local rheology (Eq. 2.22). Defaults are the thesis
 * values (Ch. 2, dry; mu_o = 0.15 for the wet fit of Eq. 2.21).
 */
struct FrictionCoefficients
{
  double mu_o      = 0.16;    ///< quasi-static friction                 (Eq. 2.12/2.14)
  double mu_inf    = 0.40;    ///< dynamic friction limit                (Eq. 2.14)
  double I_o       = 0.07;    ///< inertial-number scale                 (Eq. 2.14)
  double I_star    = 4.85e-5; ///< creep inertial number                 (Eq. 2.17)
  double alpha1    = 0.48;    ///< creep exponent                        (Eq. 2.17)
  double p_o_star  = 0.90;    ///< softness limit                        (Eq. 2.12)
  double beta      = 0.50;    ///< softness exponent                     (Eq. 2.12)
  double a_prime   = 0.71;    ///< relative friction drop at p_g* = 0    (Eq. 2.16)
  double p_go_star = 1.19;    ///< surface pressure scale                (Eq. 2.16)
  double a         = 1.47;    ///< Bond-number slope                     (Eq. 2.21)
};



/**
 * @brief Which correction factors of Eq. 2.22 are active; an inactive factor is exactly 1.
 */
struct FactorSwitches
{
  bool inertial = true; ///< mu_I(I); off: mu_I = mu_o
  bool creep    = true; ///< f_q(I)
  bool softness = true; ///< f_p(p*)
  bool surface  = true; ///< f_g(p_g*)
  bool cohesion = true; ///< f_c(Bo)
};



/**
 * @brief Friction coefficient, its five factors and its partial derivatives with respect to
 * the four dimensionless numbers.
 */
struct FrictionResult
{
  double mu   = 0.0;
  double mu_I = 0.0; ///< inertial part (Eq. 2.14), carries the mu_o scale
  double f_q  = 1.0; ///< creep factor (Eq. 2.17)
  double f_p  = 1.0; ///< softness factor (Eq. 2.12)
  double f_g  = 1.0; ///< free-surface factor (Eq. 2.16)
  double f_c  = 1.0; ///< cohesion factor (Eq. 2.21)

  double dmu_dI       = 0.0;
  double dmu_dp_star  = 0.0;
  double dmu_dpg_star = 0.0;
  double dmu_dBo      = 0.0;
};



/**
 * @brief A local friction law mu(I, p*, p_g*, Bo). Implementations live in
 * rheology/friction_laws/ and are selected by name through the registry
 * (rheology/friction_law_registry.h).
 */
class FrictionLaw
{
public:
  virtual ~FrictionLaw() = default;

  /** @brief mu, the factors and the partial derivatives at @p numbers (all >= 0). */
  virtual FrictionResult evaluate(const DimensionlessNumbers &numbers) const = 0;

  /** @brief The name this law is selected by in the parameter file. */
  virtual std::string name() const = 0;

  /**
   * @brief Mohr–Coulomb cohesion that the cohesion factor implies: with f_c = 1 + a Bo,
   * tau = mu p = mu_dry p + c with c = mu_dry a f_max / d^2 (mu_dry = mu / f_c, the product of
   * the other factors). Zero for laws without f_c.
   */
  double cohesion(const DimensionlessNumbers &numbers, const Material &material) const;

  /** @brief Names accepted by create_friction_law(), in registration order. */
  static std::vector<std::string> available_names();

protected:
  /** @brief Bond-number slope a used by cohesion(); zero when f_c is off. */
  virtual double cohesion_slope() const { return 0.0; }
};
} // namespace granflow::rheology
