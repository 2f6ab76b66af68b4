#pragma once

#include "dem_calibration/dem/contact_laws/contact_law.h"

namespace granflow::dem
{
/**
 * @brief Adhesion law of linear irreversible adhesion (Eqs. 4.15-4.16): f_a^max while the
 * pair touches, f_a^max - k_c S across a gap S, rupture at S_c = f_a^max / k_c; the pair is wet
 * from its first contact until rupture.
 */
class LinearAdhesion
{
public:
  static constexpr const char   *name  = "linear";
  static constexpr AdhesionModel model = AdhesionModel::linear;
  static bool                    selected_by(const ContactParameters &c)
  {
    return c.adhesion == AdhesionModel::linear;
  }

  LinearAdhesion(const ContactParameters &c, double /*time_step*/)
      : max_force(c.linear_max_force)
      , stiffness(c.linear_adhesive_stiffness)
      , rupture_gap(
            c.linear_adhesive_stiffness > 0 ? c.linear_max_force / c.linear_adhesive_stiffness : 0)
  {
  }
  double touching(PairContact &p, std::uint32_t, double, double, double, BridgeEvents &) const
  {
    p.state |= PairContact::wet;
    return max_force; // Eq. 4.9
  }
  double separated(
      PairContact &p, std::uint32_t, const double S, double, double, double, BridgeEvents &) const
  {
    if (S >= rupture_gap) // Eq. 4.16
    {
      p.state &= ~PairContact::wet;
      return 0;
    }
    return max_force - stiffness * S; // Eq. 4.15 with delta = -S
  }

private:
  double max_force;   ///< (f_a^max)_lin (N)
  double stiffness;   ///< k_c (N/m)
  double rupture_gap; ///< S_c (m)
};
} // namespace granflow::dem
