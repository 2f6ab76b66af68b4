#pragma once

namespace granflow::rheology
{
/**
 * @brief Particle and interstitial-liquid properties that turn dimensional fields (strain rate,
 * pressure) into the dimensionless numbers of the rheology. SI units.
 */
struct Material
{
  double particle_diameter = 2.2e-3;             ///< d [m]
  double particle_density  = 2000.0;             ///< rho_p [kg/m^3]
  double contact_stiffness = 120.0;              ///< k [N/m]
  double gravity           = 9.81;               ///< g [m/s^2]
  double surface_tension   = 0.0;                ///< sigma [N/m]; 0 = dry
  double contact_angle     = 0.3490658503988659; ///< theta [rad] (20 deg)

  /** @brief Maximum capillary force of one liquid bridge f_max = pi d sigma cos(theta) (Eq. 4.12).
   */
  double max_capillary_force() const;
};



/**
 * @brief The four dimensionless numbers of the generalized rheology (Table 3.1, A.1).
 */
struct DimensionlessNumbers
{
  double I       = 0.0; ///< inertial number gdot d / sqrt(p / rho_p)   (Eq. 2.13)
  double p_star  = 0.0; ///< softness p d / k                           (Eq. 2.11)
  double pg_star = 0.0; ///< gravity-scaled pressure p / (rho_p d g)    (Eq. 2.15)
  double Bo      = 0.0; ///< local Bond number f_max / (p d^2)          (Eq. 2.18)
};



/**
 * @brief The dimensionless numbers and their derivatives with respect to the dimensional
 * strain rate gdot (DESIGN 2: gdot = sqrt(D:D / 2)) and pressure p.
 */
struct DimensionlessNumbersWithDerivatives
{
  DimensionlessNumbers value;
  double               dI_dgdot   = 0.0;
  double               dI_dp      = 0.0;
  double               dpstar_dp  = 0.0;
  double               dpgstar_dp = 0.0;
  double               dBo_dp     = 0.0;
};



/**
 * @brief I, p*, p_g*, Bo from gdot [1/s] and p [Pa] (p > 0, gdot >= 0).
 * @throws std::invalid_argument for p <= 0, gdot < 0 or non-finite input.
 */
DimensionlessNumbersWithDerivatives
dimensionless_numbers(const Material &material, double gdot, double pressure);
} // namespace granflow::rheology
