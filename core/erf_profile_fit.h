#pragma once

#include <string>
#include <vector>

namespace granflow
{
/**
 * @brief Result of fitting omega(r) = A + B erf((r - R_c) / W) (Eq. 2.28) to a profile.
 */
struct ErfProfileFit
{
  double A          = 0.0; ///< offset [-]
  double B          = 0.0; ///< amplitude [-]
  double R_c        = 0.0; ///< band centre [m]
  double W          = 0.0; ///< band width [m]
  double rms        = 0.0; ///< root-mean-square residual of the fit [-]
  int    iterations = 0;   ///< trust-region iterations used
  bool   converged  = false;
};



/**
 * @brief Nonlinear least-squares fit (GSL gsl_multifit_nlinear, Levenberg–Marquardt trust
 * region) of omega = A + B erf((r - R_c)/W) to the samples (@p r, @p omega).
 *
 * The start values come from the data: A = B = (max + min)/2 resp. (max - min)/2, R_c where the
 * profile crosses its mid value, W from the steepest slope (slope at the centre = 2B/(sqrt(pi) W)).
 * W is fitted as log W so it stays positive. Used for continuum and coarse-grained DEM profiles
 * alike, so it knows nothing of the solver.
 *
 * @param[in] r       radii [m], at least 5, strictly increasing
 * @param[in] omega   normalized angular velocity at @p r
 * @param[in] max_iterations iteration cap of the trust-region solver
 * @throws std::invalid_argument for fewer than 5 points or sizes that do not match
 */
ErfProfileFit fit_erf_profile(const std::vector<double> &r,
                              const std::vector<double> &omega,
                              int                        max_iterations = 200);



/**
 * @brief The band-fit sanity rule: is @p fit of the samples (@p x, @p y) a shear band inside the
 * cell [@p lo, @p hi]? Returns "" when it is, else why not (one token, the `reason` column of
 * shear_band.csv and dem_shear_band.csv):
 * - `no_fit`: the fit gave non-finite values (or W = 0);
 * - `centre_outside_cell`: R_c < lo or R_c > hi;
 * - `no_step`: the step between the plateaus, 2|B|, is below @p min_step (the profiles are
 *   normalized so that the walls differ by 1);
 * - `no_static_plateau` / `no_rotating_plateau`: fewer than @p min_plateau_samples samples lie
 *   beyond R_c - W on the slow side (resp. R_c + W on the fast side) within a quarter of the
 *   step of the fitted level A -+ |B| there: the band leans on a wall or the fit spans a
 *   boundary layer, not a band between a static and a rotating plateau.
 */
std::string band_fit_rejection(const ErfProfileFit       &fit,
                               const std::vector<double> &x,
                               const std::vector<double> &y,
                               double                     lo,
                               double                     hi,
                               double                     min_step            = 0.25,
                               unsigned int               min_plateau_samples = 2);
} // namespace granflow
