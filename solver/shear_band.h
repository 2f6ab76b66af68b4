#pragma once

#include "solver/linear_algebra.h"
#include "solver/solver_parameters.h"

#include "core/erf_profile_fit.h"
#include "rheology/shear_viscosity.h"

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>

#include <functional>
#include <string>
#include <vector>

namespace granflow::solver
{
/**
 * @brief One row of shear_band.csv (DESIGN 5): the erf fit of omega(r) at height z (Eq. 2.28)
 * and the band's strain rate, pressure and inertial number. SI units.
 */
struct ShearBandRow
{
  double z             = 0.0;   ///< height [m]
  double R_c           = 0.0;   ///< band centre [m]
  double W             = 0.0;   ///< band width [m]
  double A             = 0.0;   ///< fit offset [-]
  double B             = 0.0;   ///< fit amplitude [-]
  double gdot_max      = 0.0;   ///< largest strain rate at this height [1/s]
  double p             = 0.0;   ///< rheology pressure [Pa]
  double I_centre      = 0.0;   ///< inertial number at r = R_c (with the regularization) [-]
  double fit_rms       = 0.0;   ///< rms residual of the fit [-]
  bool   fit_ok        = false; ///< a band at this height (the band-fit sanity rule holds)
  bool   fit_converged = false; ///< the trust-region solver reported convergence
  /// why there is no band at this height (band_fit_rejection()); "" when fit_ok. Without a band,
  /// R_c, W, A, B and I_centre are NaN.
  std::string reason;
};



/**
 * @brief The rows as CSV: a `# units:` line, then the header
 * `z,R_c,W,A,B,gdot_max,p,I_centre,fit_rms,reason` (heights without a band: NaN cells and the
 * reason). @p centre_name names R_c in the units line (`x_c` for the planar cell).
 */
std::string shear_bands_csv(const std::vector<ShearBandRow> &rows,
                            const std::string               &centre_name = "band centre R_c");



/**
 * @brief Fill @p row from the erf fit @p fit of the samples (@p x, @p y) and apply the band-fit
 * sanity rule (band_fit_rejection()) in the cell [lo, hi]: without a band the row keeps z,
 * gdot_max, p and fit_rms, gets the reason, and NaN for R_c, W, A, B, I_centre.
 * @return whether the row is a band.
 */
bool apply_band_rule(ShearBandRow              &row,
                     const ErfProfileFit       &fit,
                     const std::vector<double> &x,
                     const std::vector<double> &y,
                     double                     lo,
                     double                     hi);



/** @brief Heights of omega_field.csv: @p n + 1 uniform in [0, H]. */
std::vector<double> field_heights(double H, unsigned int n = 40);



/** @brief Number of rows without a band. */
unsigned int heights_without_band(const std::vector<ShearBandRow> &rows);



/** @brief A band length for the terminal: `0.0712 m`, or `no band` for NaN. */
std::string band_length_text(double value);



/**
 * @brief omega(r) = u_theta / r [rad/s] on @p n_radial uniform radii in [R_i, R_o] at each of
 * @p heights (clamped a hair inside [0, H], so z = 0 samples the bottom boundary values) as CSV
 * with the header `z,r,omega` (comment line with the units first). The rotating outer bottom
 * gives omega = 2 pi f there. Collective like Cell::shear_bands().
 */
std::string omega_profiles_csv(const dealii::DoFHandler<2> &dof_handler,
                               const dealii::Mapping<2>    &mapping,
                               const LA::MPI::Vector       &u_theta,
                               const CellGeometry          &geometry,
                               const std::vector<double>   &heights,
                               unsigned int                 n_radial);



/**
 * @brief R_c and W at height @p z, linearly interpolated between rows; NaN (and the reason)
 * when a neighbouring row has no band.
 */
ShearBandRow interpolate_band(const std::vector<ShearBandRow> &rows, double z);
} // namespace granflow::solver
