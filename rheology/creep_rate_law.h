#pragma once

#include "rheology/friction_law_interface.h"

namespace granflow::rheology
{
/**
 * @brief Rate dependence of the creep inertial number (thesis Sec. 2.4, after Eq. 2.17: I*
 * scales with the external shear rate): I*_eff = I_star (Omega / Omega_ref)^n, with Omega the
 * imposed rotation rate of the cell (the ring's 2 pi f, rad/s). n = 0 is the constant I* of
 * Eq. 2.17 (the default; then nothing changes, bit for bit).
 */
struct CreepRateLaw
{
  double exponent       = 0.0;                 ///< n [-]; 0: constant I*
  double reference_rate = 0.06283185307179587; ///< Omega_ref [rad/s] (2 pi x 0.01 rev/s)

  /** @brief True if I* depends on the imposed rate (n != 0). */
  bool active() const { return exponent != 0.0; }

  /**
   * @brief I*_eff = @p I_star (@p imposed_rate / reference_rate)^exponent; @p I_star itself for
   * exponent = 0 (any imposed rate, also none).
   * @throws granflow::InputError for exponent != 0 with an imposed rate that is not a finite
   * number > 0 (never silently the constant I*), or a reference rate that is not > 0.
   */
  double effective_I_star(double I_star, double imposed_rate) const;

  /** @brief @p coefficients with I_star replaced by effective_I_star(). */
  FrictionCoefficients apply(const FrictionCoefficients &coefficients, double imposed_rate) const;
};
} // namespace granflow::rheology
