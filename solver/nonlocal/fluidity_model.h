#pragma once

#include "rheology/friction_law.h"
#include "rheology/material.h"
#include "rheology/rheology_parameters.h"

#include <memory>

namespace granflow::solver::nonlocal
{
/**
 * @brief Floors that keep the pointwise NGF relations finite (parameters of the run).
 */
struct FluidityFloors
{
  double fluidity         = 1e-9;  ///< g_min [1/s]: flow rule uses smooth max(g, g_min)
  double friction         = 1e-5;  ///< delta_0 [-]: |mu - mu_s| -> sqrt((mu - mu_s)^2 + delta_0^2)
  double strain_rate      = 1e-12; ///< gdot_0 [1/s]: gdot -> sqrt(gdot^2 + gdot_0^2) in mu
  double pressure         = 1e-2;  ///< p_min [Pa]: p -> max(p, p_min)
  double minimum_friction = 1e-3;  ///< mu_min [-]: mu = sqrt((gdot/g)^2 + mu_min^2 + ...)
};



/**
 * @brief The local part of NGF at one pressure: static friction mu_s and slope b = d mu / d I at
 * I = 0 of the local law (for Local law = mu(I): mu_s and (mu_2 - mu_s)/I_0; for the generalized
 * law without creep: mu_o f_p f_g f_c and (mu_inf - mu_o)/I_o f_p f_g f_c at the local p*,
 * p_g*, Bo).
 */
struct LocalPart
{
  double mu_s = 0.0; ///< I -> 0 limit of the local friction [-]
  double b    = 0.0; ///< slope d mu / d I at I = 0 [-]
};



/**
 * @brief Everything the NGF equations need at one point, with the derivatives of the coupled
 * Newton iteration. Notation: u the swirl velocity, G(u) the strain-rate vector with
 * gdot = |G|/2 (Eq. 2.4), g the fluidity.
 */
struct FluidityPoint
{
  double p_eff      = 0.0; ///< pressure used [Pa]
  double g_eff      = 0.0; ///< smooth max(g, g_min) [1/s]
  double dgeff_dg   = 0.0; ///< d g_eff / d g [-]
  double gdot_reg   = 0.0; ///< sqrt(gdot^2 + gdot_0^2) [1/s]
  double eta        = 0.0; ///< effective viscosity p / (2 g_eff) [Pa s] (s = 2 eta D)
  double mu         = 0.0; ///< gdot / g_eff (flow rule gdot = g mu) [-]
  double mu_s       = 0.0; ///< static friction at this pressure [-]
  double b          = 0.0; ///< local slope [-]
  double delta      = 0.0; ///< regularized |mu - mu_s| [-]
  double xi         = 0.0; ///< cooperativity length A d / sqrt(delta) [m]
  double g_loc      = 0.0; ///< local fluidity [1/s]
  double reaction   = 0.0; ///< F = (g - g_loc) / xi^2 [1/(s m^2)]
  double dF_dg      = 0.0; ///< partial dF/dg at fixed mu [1/m^2 /s per 1/s]
  double dF_dmu     = 0.0; ///< partial dF/dmu [1/(s m^2)]
  double dF_dmu_loc = 0.0; ///< its part through g_loc only (xi held fixed) [1/(s m^2)]
  double dmu_dg     = 0.0; ///< d mu / d g (through g_eff) [s]
  double dmu_dgdot2 = 0.0; ///< d mu / d (gdot^2): d mu/du = dmu_dgdot2 * (G . G(du)) / 2
};



/**
 * @brief Pointwise NGF (Kamrin & Koval 2012, Henann & Kamrin 2013) in the DESIGN 2 convention:
 * flow rule gdot = g mu, i.e. s = 2 eta D with eta = p / (2 g) (tau = 2 eta gdot = mu p);
 * xi = A d / sqrt|mu - mu_s|; g_loc = sqrt(p / (rho_p d^2)) (mu - mu_s) / (b mu) for mu > mu_s,
 * else 0. I, b and mu_s use the thesis' gdot (Eq. 2.4).
 */
class FluidityModel
{
public:
  /**
   * @brief The model of @p rheology (which must select Model = nonlocal) with @p floors.
   * @throws InputError if the rheology is not nonlocal or its local law has no slope at I = 0.
   */
  FluidityModel(const rheology::RheologyParameters &rheology, const FluidityFloors &floors);

  /** @brief mu_s and b at pressure @p p [Pa]. */
  LocalPart local_part(double p) const;

  /** @brief All pointwise values at strain rate @p gdot, fluidity @p g and pressure @p p. */
  FluidityPoint evaluate(double gdot, double g, double p) const;

  /** @brief The local fluidity of the local law at (gdot, p): gdot / mu_loc(I) (start value). */
  double local_fluidity_of_rate(double gdot, double p) const;

  /** @brief The floors in use; the friction floor can change (continuation). */
  const FluidityFloors &floors() const { return fl; }
  void                  set_friction_floor(double delta_0) { fl.friction = delta_0; }
  /** @brief Change the nonlocal amplitude A (continuation from the local limit). */
  void set_amplitude(double amplitude) { A = amplitude; }

  const rheology::Material &material() const { return mat; }
  double                    amplitude() const { return A; }

private:
  rheology::Material                           mat;
  std::shared_ptr<const rheology::FrictionLaw> law;
  double                                       A;
  FluidityFloors                               fl;
  bool                                         constant_local_part;
  LocalPart                                    constant_part;
};
} // namespace granflow::solver::nonlocal
