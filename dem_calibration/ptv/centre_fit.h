#pragma once

#include "dem_calibration/ptv/tracking.h"

#include <cstddef>
#include <vector>

namespace granflow::ptv
{
/**
 * @brief Centre of rotation from Eq. 7.2 with its standard errors.
 */
struct RotationCentre
{
  Vec2        centre{0.0, 0.0};         ///< r_c [m]
  Vec2        standard_error{0.0, 0.0}; ///< standard errors of r_c [m]
  double      rms_residual = 0.0;       ///< rms of (r_i - r_c) . v_i over the samples [m^2/s]
  std::size_t n_samples    = 0;         ///< samples used
};



/**
 * @brief Least squares of Eq. 7.2, S = sum_i [(r_i - r_c) . v_i]^2, over r_c.
 *
 * S is quadratic in r_c, so this is the linear least-squares problem V r_c = b with rows
 * V_i = v_i^T and b_i = r_i . v_i (solved by GSL gsl_multifit_linear; covariance
 * s^2 (V^T V)^-1 with s^2 = S_min / (n - 2)).
 *
 * Samples are chords of tracks: each track is cut into segments of at most @p segment_frames
 * frames, and the chord from the first to the last position of a segment, divided by its
 * duration, is the velocity v_i attached to the chord midpoint r_i. For a circular path the
 * chord is perpendicular to the line from its midpoint to the centre, exactly (any length),
 * and its position noise does not grow with its length; per-frame velocities would bias r_c
 * towards the mean tracer position by (noise / speed)^2 (errors in the variables of V).
 *
 * @throws ComputationError if fewer than 3 chords or if they are all parallel.
 */
RotationCentre fit_rotation_centre(const std::vector<Track> &tracks,
                                   const ImageScale         &scale,
                                   double                    frame_rate,
                                   std::size_t               segment_frames);



/**
 * @brief The same fit (Eq. 7.2) for given samples (r_i, v_i), as in the thesis.
 */
RotationCentre fit_rotation_centre(const std::vector<Vec2> &positions,
                                   const std::vector<Vec2> &velocities);
} // namespace granflow::ptv
