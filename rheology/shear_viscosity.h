#pragma once

#include "rheology/friction_law.h"
#include "rheology/material.h"

#include <memory>

namespace granflow::rheology
{
/**
 * @brief Explicit regularization of the shear viscosity (DESIGN 3.2). All values are parameters
 * of the run; none is hidden in the code.
 *
 * - gdot_reg = sqrt(gdot^2 + strain_rate_floor^2): keeps eta finite where the material is static;
 * - p_eff = max(p, pressure_floor): keeps I and Bo finite at the free surface (p -> 0);
 * - eta_s is clipped to [viscosity_min, viscosity_max] (derivative zero where clipped).
 */
struct Regularization
{
  double strain_rate_floor = 1e-4; ///< gdot_0 [1/s]
  double pressure_floor    = 1e-2; ///< p_min [Pa]
  double viscosity_min     = 1e-3; ///< eta_min [Pa s]
  double viscosity_max     = 1e8;  ///< eta_max [Pa s]
};



/**
 * @brief Everything the rheology knows at one point: eta_s and its derivatives, the numbers,
 * the friction factors.
 */
struct ViscosityResult
{
  double               eta        = 0.0;   ///< eta_s [Pa s]
  double               deta_dgdot = 0.0;   ///< d eta_s / d gdot (through gdot_reg and I)
  double               deta_dp    = 0.0;   ///< d eta_s / d p (through I, p*, p_g*, Bo and p)
  double               gdot_reg   = 0.0;   ///< regularized strain rate used
  double               p_eff      = 0.0;   ///< pressure used (after the floor)
  bool                 clipped    = false; ///< eta hit a bound
  DimensionlessNumbers numbers;
  FrictionResult       friction;
};



/**
 * @brief The shear viscosity of the generalized rheology in the DESIGN 2 tensor convention:
 * s = 2 eta_s D with eta_s = mu p / (2 gdot), so that tau = sqrt(s:s/2) = mu p exactly.
 * (The thesis' eta = mu p / gdot of Eq. 2.5/A.5 is the same law; the 2 is only the convention.)
 *
 * Limits: as gdot -> 0 eta_s -> mu(I(gdot_0)) p / (2 gdot_0), bounded by viscosity_max; as p -> 0
 * a dry material has eta_s -> 0 (bounded below by viscosity_min) while a wet one keeps
 * mu p -> c = mu_dry a f_max / d^2 (the Mohr–Coulomb cohesion, FrictionLaw::cohesion()).
 */
class ShearViscosity
{
public:
  ShearViscosity(const Material                    &material,
                 std::shared_ptr<const FrictionLaw> friction_law,
                 const Regularization              &regularization);

  /**
   * @brief eta_s and its derivatives at strain rate @p gdot >= 0 [1/s] and pressure @p p [Pa].
   * @throws std::invalid_argument for negative or non-finite input.
   */
  ViscosityResult evaluate(double gdot, double p) const;

  const Material       &material() const { return mat; }
  const FrictionLaw    &friction_law() const { return *law; }
  const Regularization &regularization() const { return reg; }

private:
  Material                           mat;
  std::shared_ptr<const FrictionLaw> law;
  Regularization                     reg;
};
} // namespace granflow::rheology
