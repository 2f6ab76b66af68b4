#pragma once

#include "dem_calibration/calibration/least_squares.h"
#include "dem_calibration/calibration/rheology_fits.h"

#include <string>
#include <vector>

namespace granflow::calibration
{
/** @brief One row of dem_shear_band.csv: the erf fit of omega(r) at height z (Eq. 2.28). */
struct DemBandRow
{
  double z = 0, R_c = 0, W = 0, A = 0, B = 0, gdot_max = 0, p = 0, I_centre = 0, fit_rms = 0;
  /** @brief Standard errors of R_c and W: sqrt(diag((J^T J)^-1) chi^2/(n - 4)) of the erf fit. */
  double R_c_error = 0, W_error = 0;
  /** @brief Why there is no band at this height (core band_fit_rejection()); "" for a band. */
  std::string reason;
};

/**
 * @brief Per height of the coarse-grained table: fit omega(r) = A + B erf((r - R_c)/W) over the
 * nodes with r in [r_min, r_max] and phi >= min_volume_fraction (core fit_erf_profile); gdot_max
 * is the largest strain rate of the row, p and I_centre are interpolated at R_c. Heights with
 * fewer than 5 nodes are skipped. A fit that fails the band-fit sanity rule (core
 * band_fit_rejection(): centre outside [r_min, r_max], no step, no static or rotating
 * plateau) or has W > r_max - r_min (`width_exceeds_cell`) is no band: such heights are left
 * out of the result and, when @p without_band is given, appended there with the reason and NaN
 * for R_c, W, A, B, p, I_centre and the errors.
 */
std::vector<DemBandRow> extract_dem_shear_bands(const CGTable           &table,
                                                double                   r_min,
                                                double                   r_max,
                                                double                   min_volume_fraction,
                                                std::vector<DemBandRow> *without_band = nullptr);

/**
 * @brief CSV with a `# units:` line and the header
 * `z,R_c,W,A,B,gdot_max,p,I_centre,fit_rms,R_c_error,W_error,reason` (the columns of
 * shear_band.csv plus the standard errors of the erf fit), rows sorted by z.
 */
std::string dem_shear_band_csv(const std::vector<DemBandRow> &rows);

/**
 * @brief omega(r) = u_theta / r [rad/s] of the coarse-grained table (its omega column is
 * u_theta / (2 pi r f)) at three grid heights: those of the band rows nearest to H/4 and H/2,
 * and the highest band row (the surface band); all radii of those heights with phi >=
 * @p min_volume_fraction. CSV with the header `z,r,omega` as the solver's omega_profiles.csv.
 * Empty table body when @p bands is empty.
 */
std::string dem_omega_profiles_csv(const CGTable                 &table,
                                   const std::vector<DemBandRow> &bands,
                                   double                         H,
                                   double                         rotation_frequency,
                                   double                         min_volume_fraction);

/**
 * @brief Fit W(z) = W_top [1 - (1 - z/H)^2]^beta (Eq. 2.34) to the rows with z_min <= z <= z_max.
 */
FitReport fit_width_profile(const std::vector<DemBandRow> &rows,
                            double                         H,
                            double                         z_min,
                            double                         z_max,
                            const FitOptions              &options = {});
} // namespace granflow::calibration
