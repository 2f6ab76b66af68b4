#pragma once

#include <vector>

namespace granflow::migration
{
/**
 * @brief The liquid front on one side of the band at one height and time.
 */
struct FrontSide
{
  double centroid = 0.0; ///< x_c of Eq. 6.2: distance from the band centre [m] (NaN: no Q > Q_0)
  double peak     = 0.0; ///< distance of the largest Q from the band centre [m] (NaN: none)
};



/** @brief Front on both sides, and the extremes of Q at one height. */
struct FrontRow
{
  FrontSide left, right; ///< x < centre (r < R_c) and x > centre (r > R_c)
  double    Q_max = 0.0;
  double    Q_min = 0.0;
};



/**
 * @brief Eq. 6.2 on both sides of the band: x_c = int s Qt ds / int Qt ds with s the distance from
 * the band centre and Qt = max(Q - Q_0, 0), integrated (trapezoidal rule) from the centre to the
 * wall; plus the position of the largest Q on each side (parabola through the largest sample and
 * its neighbours), which is the quantity of Sec. 6.4's x_c(t -> 0) = sqrt(1.5) W.
 * In the ring cell s = |r - R_c| and the integral is not r-weighted (as Eq. 6.2).
 *
 * @param x samples, increasing; @param Q the values there; @param centre band centre.
 */
FrontRow
liquid_front(const std::vector<double> &x, const std::vector<double> &Q, double centre, double Q_0);
} // namespace granflow::migration
