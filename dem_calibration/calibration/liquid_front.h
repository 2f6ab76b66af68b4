#pragma once

#include <vector>

namespace granflow::calibration
{
/** @brief The liquid front on one side of the band (distances from the band centre, m). */
struct LiquidFrontSide
{
  double centroid = 0.0; ///< x_c of Eq. 6.2 (NaN: no Q > Q_0 on this side)
  double peak     = 0.0; ///< distance of the largest Q (NaN: none above Q_0)
};

/** @brief Front on both sides and the extremes of Q at one height and time. */
struct LiquidFrontRow
{
  LiquidFrontSide left, right; ///< x < centre and x > centre
  double          Q_max = 0.0, Q_min = 0.0;
};

/**
 * @brief Eq. 6.2 for coarse-grained DEM profiles, with the same definition as the continuum
 * `liquid_front.csv` of `granflow migrate` (the two are compared in a test):
 * x_c = int s Qt ds / int Qt ds, s the distance from the band centre, Qt = max(Q - Q_0, 0),
 * trapezoidal rule from the centre (Q there interpolated) to the last sample; the peak is the
 * vertex of the parabola through the largest sample and its neighbours.
 * @param x increasing sample positions (m); @param Q the liquid content there.
 */
LiquidFrontRow liquid_front_eq62(const std::vector<double> &x,
                                 const std::vector<double> &Q,
                                 double                     centre,
                                 double                     Q_0);
} // namespace granflow::calibration
