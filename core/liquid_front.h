#pragma once

#include <vector>

namespace granflow
{
/**
 * @brief The liquid front on one side of the band at one height and time (distances from the
 * band centre, m).
 */
struct LiquidFrontSide
{
  double centroid = 0.0; ///< x_c of Eq. 6.2 (NaN: no Q > Q_0 on this side)
  double peak     = 0.0; ///< distance of the largest Q from the band centre (NaN: none above Q_0)
};



/** @brief Front on both sides, and the extremes of Q at one height and time. */
struct LiquidFrontRow
{
  LiquidFrontSide left, right; ///< x < centre (r < R_c) and x > centre (r > R_c)
  double          Q_max = 0.0;
  double          Q_min = 0.0;
};



/**
 * @brief Eq. 6.2 on both sides of the band: x_c = int s Qt ds / int Qt ds with s the distance from
 * the band centre and Qt = max(Q - Q_0, 0), integrated (trapezoidal rule) from the centre (Q there
 * interpolated from the samples) to the last sample; plus the position of the largest Q on each
 * side (vertex of the parabola through the largest sample and its neighbours), which is the
 * quantity of Sec. 6.4's x_c(t -> 0) = sqrt(1.5) W. In the ring cell s = |r - R_c| and the
 * integral is not r-weighted (as Eq. 6.2).
 *
 * The one definition of the front: the continuum liquid migration (`granflow migrate`) and the
 * coarse-grained DEM liquid content (`granflow cg`) both report it, so their liquid_front.csv
 * tables compare directly.
 *
 * @param x samples, increasing; @param Q the values there; @param centre band centre;
 * @param Q_0 the background value (initial liquid content).
 */
LiquidFrontRow
liquid_front(const std::vector<double> &x, const std::vector<double> &Q, double centre, double Q_0);
} // namespace granflow
