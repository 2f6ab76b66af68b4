#pragma once

#include "core/liquid_front.h"

#include <vector>

namespace granflow::calibration
{
/** @brief The front of Eq. 6.2 for coarse-grained DEM profiles: the core definition, the same
 *  one the continuum `granflow migrate` uses (core/liquid_front.h). */
using LiquidFrontSide = granflow::LiquidFrontSide;
using LiquidFrontRow  = granflow::LiquidFrontRow;

/** @brief granflow::liquid_front() under the name the calibration code uses. */
inline LiquidFrontRow liquid_front_eq62(const std::vector<double> &x,
                                        const std::vector<double> &Q,
                                        const double               centre,
                                        const double               Q_0)
{
  return granflow::liquid_front(x, Q, centre, Q_0);
}
} // namespace granflow::calibration
