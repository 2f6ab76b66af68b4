#pragma once

#include "dem_calibration/ptv/tracking.h"

#include <cstddef>
#include <string>
#include <vector>

namespace granflow::ptv
{
/**
 * @brief Eq. 7.6: omega(r) = (f / f_e) [(1 + s)/2 + (1 - s)/2 erf((r - R_c) / W)], with
 * omega = v_theta / (2 pi r f) the angular velocity normalised by that of the rotating part.
 * s = 0 is Eq. 7.3 (no slip at the static inner wall).
 */
struct SurfaceBandModel
{
  double amplitude = 1.0;  ///< f / f_e [-]: plateau of the rotating side
  double R_c       = 0.0;  ///< band centre [m]
  double W         = 0.01; ///< band width [m]
  double slip      = 0.0;  ///< s [-]: static side moves at s f / f_e

  /** @brief omega(r) [-]. */
  double operator()(double r) const;
};



/**
 * @brief A binned azimuthal profile omega(r).
 */
struct OmegaProfile
{
  std::vector<double>      r;         ///< mean radius of the samples in the bin [m]
  std::vector<double>      omega;     ///< mean normalised angular velocity [-]
  std::vector<double>      error;     ///< standard error of the mean [-]
  std::vector<std::size_t> n_samples; ///< samples (tracer samples or grid nodes) in the bin
};



/**
 * @brief Tracer (or grid-node) values of omega with their radius about the centre.
 */
struct RadialSamples
{
  std::vector<double> r;      ///< radius [m]
  std::vector<double> omega;  ///< v_theta / (2 pi r f) [-]
  std::vector<double> weight; ///< statistical weight (1 per tracer sample; CG density per node)
  /** @brief Track of each sample (samples of one track are correlated); empty = independent. */
  std::vector<std::size_t> cluster;
};



/**
 * @brief omega of each velocity sample about @p centre; @p sense = +1 when the cell rotates
 * counterclockwise in the physical frame of ImageScale, -1 clockwise.
 */
RadialSamples radial_samples(const std::vector<VelocitySample> &samples,
                             const Vec2                        &centre,
                             double                             rotation_frequency,
                             double                             sense);



/**
 * @brief Rotation sense from the data: the sign of the sum of v_theta (counterclockwise
 * positive) over the samples. @throws ComputationError if that sum is zero.
 */
double detect_rotation_sense(const std::vector<VelocitySample> &samples, const Vec2 &centre);



/**
 * @brief Bin @p samples in r: bins of @p bin_width from @p r_min to @p r_max; bins with fewer
 * than @p min_samples samples (or fewer than 2 clusters) are dropped. Each bin reports the
 * weighted mean radius and mean omega; the standard error of the mean is cluster-robust:
 * var = C/(C-1) sum_c [sum_{i in c} w_i e_i]^2 / (sum w)^2 over the C clusters (tracks) in the
 * bin, so correlations along a track (telescoping finite differences, slow velocity
 * fluctuations) neither shrink nor inflate it. The residuals e_i = omega_i - mean -
 * b (r_i - r_mean) remove the part of the spread a local slope b (weighted least squares in the
 * bin) explains by the radius, which is no noise of the mean at r_mean.
 */
OmegaProfile bin_profile(const RadialSamples &samples,
                         double               r_min,
                         double               r_max,
                         double               bin_width,
                         std::size_t          min_samples);



/**
 * @brief Gaussian coarse-graining of tracer velocities onto a regular grid (thesis Sec. 7.3.2,
 * after MercuryCG): at node X, V(X) = sum_i v_i phi(X - r_i) / sum_i phi(X - r_i),
 * phi(x) = exp(-|x|^2 / w^2) cut off at @p cutoff w. Nodes with no sample within the cut-off
 * carry density 0 and are ignored downstream (the thesis ignores nodes of exactly zero
 * velocity). The kernel smooths the profile radially: an erf of width W becomes one of width
 * sqrt(W^2 + w^2).
 */
struct VelocityGrid
{
  std::size_t         nx = 0, ny = 0; ///< nodes per direction
  Vec2                lower{0, 0};    ///< lower-left node [m]
  Vec2                spacing{0, 0};  ///< node spacing [m]
  std::vector<double> density;        ///< sum_i phi [-], row-major (j * nx + i)
  std::vector<Vec2>   velocity;       ///< coarse-grained velocity [m/s]

  /** @brief Position of node (i, j) [m]. */
  Vec2 node(std::size_t i, std::size_t j) const
  {
    return {lower[0] + spacing[0] * i, lower[1] + spacing[1] * j};
  }
};

/** @brief Coarse-grain @p samples onto an @p n x @p n grid over their bounding box. */
VelocityGrid coarse_grain(const std::vector<VelocitySample> &samples,
                          std::size_t                        n,
                          double                             kernel_width,
                          double                             cutoff);

/**
 * @brief omega at the grid nodes with density >= @p min_density (weight = density), about
 * @p centre, for binning into an azimuthal profile.
 */
RadialSamples radial_samples(const VelocityGrid &grid,
                             const Vec2         &centre,
                             double              rotation_frequency,
                             double              sense,
                             double              min_density);



/**
 * @brief Result of fitting Eq. 7.3 / 7.6 to an omega(r) profile, with standard errors.
 */
struct SurfaceBandFit
{
  SurfaceBandModel model; ///< fitted parameters
  double           amplitude_error = 0.0, R_c_error = 0.0, W_error = 0.0, slip_error = 0.0;
  bool             slip_fitted  = false; ///< Eq. 7.6 (true) or Eq. 7.3 (slip fixed to 0)
  double           reduced_chi2 = 0.0;   ///< chi^2 / (n - p) with the bin errors as sigma
  double           rms          = 0.0;   ///< rms residual of omega [-]
  std::size_t      n_points     = 0;     ///< profile points used
  int              iterations   = 0;     ///< trust-region iterations
};



/**
 * @brief Weighted nonlinear least squares (GSL gsl_multifit_nlinear, Levenberg-Marquardt) of
 * Eq. 7.6 (@p fit_slip) or Eq. 7.3 to @p profile, with weights 1 / error^2.
 *
 * Standard errors are the square roots of the diagonal of (J^T W J)^-1, scaled by
 * max(1, reduced chi^2) so a model that misfits (chi^2 / dof > 1) reports wider errors, never
 * narrower ones. Start values come from the data (plateaus, mid crossing, steepest slope).
 *
 * @throws ComputationError if the fit does not converge or gives W <= 0, or with fewer points
 * than 2 + number of parameters.
 */
SurfaceBandFit fit_surface_band(const OmegaProfile &profile, bool fit_slip, int max_iterations);
} // namespace granflow::ptv
